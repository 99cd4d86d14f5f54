// The station against a real onboard over loopback sockets: attach to what runs, follow
// transitions, resynchronise after lost events, survive its own restart and the robot's, and
// serve several clients at once, each within its own role.

#include <gtest/gtest.h>

#include <atomic>

#include "ocs/support/station.hpp"

namespace tandem::ocs::testing {
namespace {

/// A robot whose library holds Patrol, and a place for the station's library.
struct Site {
  TempDir dir;
  std::unique_ptr<Robot> robot;

  explicit Site(std::uint16_t port = 0) {
    write_text(dir / "robot/patrol.yaml", kPatrol);
    std::filesystem::create_directories(dir / "station");
    robot = std::make_unique<Robot>(dir / "robot", port);
  }
  [[nodiscard]] StationOptions options() const { return station_options(robot->port(), dir / "station"); }
  /// Forces `next` of `path` on the robot directly, as another operator would.
  void force_on_robot(const std::string& path) const {
    Client op(robot->port(), kOperatorToken);
    ASSERT_TRUE(op.accepted(link::Force{0, {"next", path}}));
  }
  [[nodiscard]] bool robot_has(const std::string& path) const { return contains(robot->active_paths(), path); }
};

/// Waits until the station's mirror shows what the robot runs.
[[nodiscard]] bool mirrors(StationUnderTest& station, Robot& robot) {
  return eventually([&] { return station.active_paths() == robot.active_paths() && station->in_sync(); });
}

TEST(Station, AttachesToABehaviorThatRunsAlready) {
  Site site;
  start_on_robot(site.robot->port(), "Patrol");
  site.force_on_robot("/first");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/inner/a"); }));

  StationUnderTest station(site.options());  // its library is empty: it asks for the structure
  ASSERT_TRUE(mirrors(station, *site.robot)) << station->mirror().dump(2);
  EXPECT_EQ(station.active_paths(), (std::vector<std::string>{"/", "/inner", "/inner/a"}));
  const Value status = station->status();
  EXPECT_EQ(status["robot"]["connected"], true);
  EXPECT_EQ(status["robot"]["name"], "rescue-1");
  EXPECT_EQ(status["robot"]["role"], "supervisor");
  EXPECT_EQ(status["mirror"]["name"], "Patrol");
  EXPECT_EQ(status["mirror"]["structure_known"], true);
  EXPECT_EQ(status["mirror"]["resyncs"], 0);
}

TEST(Station, TwoClientsFollowTheSameTransitionsWithPathsAndNames) {
  Site site;
  StationUnderTest station(site.options());
  ASSERT_TRUE(eventually([&] { return station->connected(); }));
  JsonClient browser(station.port(), kObserverToken);
  ASSERT_EQ(browser.welcome()["type"], "welcome") << browser.welcome().dump();
  EXPECT_EQ(browser.welcome()["role"], "observer");
  EXPECT_EQ(browser.welcome()["robot"], "rescue-1");
  Client op(station.port(), kOperatorToken);
  Client observer(station.port(), kObserverToken);
  ASSERT_TRUE(observer.welcomes.pop());

  start_on_robot(site.robot->port(), "Patrol");
  ASSERT_TRUE(mirrors(station, *site.robot));
  ASSERT_TRUE(op.accepted(link::Force{0, {"next", "/first"}}));  // through the station

  // The browser sees the transition with the station's annotations ...
  const auto t = browser.next_where([](const Value& v) { return v["type"] == "transition"; });
  ASSERT_TRUE(t);
  EXPECT_EQ((*t)["path"], "/first");
  EXPECT_EQ((*t)["outcome_name"], "next");
  EXPECT_EQ((*t)["target"], "/inner");
  EXPECT_EQ((*t)["state"], state_id_of("/first"));
  const auto e = browser.next_where([](const Value& v) { return v["type"] == "entered" && v["path"] == "/inner/a"; });
  ASSERT_TRUE(e);
  // ... and the MessagePack client the same events, as the robot sends them.
  const auto same = observer.next<link::Transition>();
  ASSERT_TRUE(same);
  EXPECT_EQ(same->state, state_id_of("/first"));
  EXPECT_EQ(same->outcome, 0);
  ASSERT_TRUE(observer.next_where<link::Entered>([](const auto& x) { return x.state == state_id_of("/inner/a"); }));

  ASSERT_TRUE(mirrors(station, *site.robot));
  EXPECT_EQ(station.active_paths(), (std::vector<std::string>{"/", "/inner", "/inner/a"}));
  // Heartbeats reach the clients too, with the mirror's verdict in JSON.
  const auto beat = browser.next_where([](const Value& v) { return v["type"] == "heartbeat"; });
  ASSERT_TRUE(beat);
  EXPECT_TRUE(beat->contains("in_sync"));
}

TEST(Station, AttachAndStructureAreAnsweredFromTheMirror) {
  Site site;
  start_on_robot(site.robot->port(), "Patrol");
  site.force_on_robot("/first");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/inner/a"); }));
  StationUnderTest station(site.options());
  ASSERT_TRUE(mirrors(station, *site.robot));

  Client op(station.port(), kObserverToken);
  ASSERT_TRUE(op.accepted(link::Attach{}));
  const auto snapshot = op.next<link::Snapshot>();
  ASSERT_TRUE(snapshot);
  EXPECT_EQ(snapshot->name, "Patrol");
  EXPECT_EQ(snapshot->hash, model::document_hash(model::parse_document(kPatrol).document));
  EXPECT_EQ(std::set<StateId>(snapshot->active.begin(), snapshot->active.end()),
            (std::set<StateId>{state_id_of("/"), state_id_of("/inner"), state_id_of("/inner/a")}));
  ASSERT_TRUE(op.accepted(link::StructureRequest{}));
  const auto structure = op.next<link::Structure>();
  ASSERT_TRUE(structure);
  EXPECT_EQ(structure->behavior, snapshot->behavior);
  EXPECT_EQ(structure->document["name"], "Patrol");
  // A command id answered twice: the same feedback, applied once.
  link::UserdataRequest read{0, "/inner/a", "nothing"};
  const auto f = op.command(read);
  ASSERT_TRUE(f);
  EXPECT_TRUE(f->accepted) << f->reason;
  const auto value = op.next<link::UserdataValue>();
  ASSERT_TRUE(value);
  EXPECT_EQ(value->path, "/inner/a");
  EXPECT_FALSE(value->found);
}

TEST(Station, ResynchronisesByItselfAfterALostEvent) {
  Site site;
  StationOptions options = site.options();
  // Lose the transition of /both/right on its way to the station: nothing else says it ended.
  auto lose = std::make_shared<std::atomic<int>>(1);
  options.drop_from_robot = [lose](const link::Message& m) {
    const auto* t = std::get_if<link::Transition>(&m);
    return t && t->state == state_id_of("/both/right") && lose->exchange(0) == 1;
  };
  StationUnderTest station(options);
  JsonClient browser(station.port(), kObserverToken);
  start_on_robot(site.robot->port(), "Patrol");
  for (const char* path : {"/first", "/inner/a", "/inner/b"}) {
    ASSERT_TRUE(mirrors(station, *site.robot));
    site.force_on_robot(path);
  }
  ASSERT_TRUE(eventually([&] { return site.robot_has("/both/right"); }));
  ASSERT_TRUE(mirrors(station, *site.robot));
  EXPECT_EQ(station->status()["mirror"]["resyncs"], 0);

  site.force_on_robot("/both/right");
  ASSERT_TRUE(eventually([&] { return !site.robot_has("/both/right"); }));
  // Two heartbeats later the checksum has disagreed twice: sync, snapshot, and the mirror is right.
  ASSERT_TRUE(mirrors(station, *site.robot)) << station->mirror().dump(2);
  EXPECT_EQ(station.active_paths(), (std::vector<std::string>{"/", "/both", "/both/left"}));
  EXPECT_EQ(station->status()["dropped"], 1);
  EXPECT_EQ(station->status()["mirror"]["resyncs"], 1);
  EXPECT_TRUE(station.log.contains("resynchronises"));
  // The clients were told: a snapshot of the station's, after the heartbeats that disagreed.
  const auto wrong =
      browser.next_where([](const Value& v) { return v["type"] == "heartbeat" && v["in_sync"] == false; });
  ASSERT_TRUE(wrong);
  const auto resynced = browser.next_where([](const Value& v) { return v["type"] == "snapshot"; });
  ASSERT_TRUE(resynced);
  EXPECT_EQ((*resynced)["origin"], "station");
  EXPECT_EQ((*resynced)["event"], "resynced");
  EXPECT_EQ((*resynced)["active_paths"], Value({"/", "/both", "/both/left"}));
  // And it follows on.
  site.force_on_robot("/both/left");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/last"); }));
  ASSERT_TRUE(mirrors(station, *site.robot));
}

TEST(Station, ARestartedStationShowsTheActiveStatesAtOnce) {
  Site site;
  start_on_robot(site.robot->port(), "Patrol");
  auto first = std::make_unique<StationUnderTest>(site.options());
  ASSERT_TRUE(mirrors(*first, *site.robot));
  site.force_on_robot("/first");
  site.force_on_robot("/inner/a");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/inner/b"); }));
  ASSERT_TRUE(mirrors(*first, *site.robot));
  first.reset();  // the station goes down mid-mission; the robot goes on
  site.force_on_robot("/inner/b");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/both/left"); }));

  StationUnderTest second(site.options());
  ASSERT_TRUE(mirrors(second, *site.robot));
  EXPECT_EQ(second.active_paths(), (std::vector<std::string>{"/", "/both", "/both/left", "/both/right"}));
  // From its attach, not from a resync: right from the first snapshot.
  EXPECT_EQ(second->status()["mirror"]["resyncs"], 0);
}

TEST(Station, ARobotRestartIsNoticedAndReported) {
  Site site;
  const std::uint16_t port = site.robot->port();
  start_on_robot(port, "Patrol");
  StationUnderTest station(site.options());
  ASSERT_TRUE(mirrors(station, *site.robot));
  JsonClient browser(station.port(), kObserverToken);
  ASSERT_EQ(browser.welcome()["type"], "welcome");

  site.robot.reset();  // the robot's onboard goes down ...
  const auto down = browser.next_where([](const Value& v) { return v.value("event", "") == "link_down"; });
  ASSERT_TRUE(down);
  EXPECT_EQ((*down)["type"], "log");
  EXPECT_FALSE(station->connected());
  site.robot = std::make_unique<Robot>(site.dir / "robot", port);  // ... and comes back, with nothing running

  const auto restarted = browser.next_where([](const Value& v) { return v.value("event", "") == "robot_restarted"; });
  ASSERT_TRUE(restarted) << station.log.text();
  const auto gone = browser.next_where(
      [](const Value& v) { return v.value("event", "") == "behavior_gone" && v["type"] == "status"; });
  ASSERT_TRUE(gone);
  EXPECT_EQ((*gone)["status"], "ready");
  EXPECT_NE((*gone)["detail"].get<std::string>().find("Patrol"), std::string::npos);
  ASSERT_TRUE(eventually([&] { return station->in_sync(); }));
  const Value status = station->status();
  EXPECT_EQ(status["robot"]["restarts"], 1);
  EXPECT_EQ(status["robot"]["connections"], 2);
  EXPECT_EQ(status["mirror"]["running"], false);
  EXPECT_TRUE(station.active_paths().empty());
}

TEST(Station, NoClientDoesMoreThanItsRole) {
  Site site;
  StationUnderTest station(site.options());  // the station itself is a supervisor on the robot
  start_on_robot(site.robot->port(), "Patrol");
  ASSERT_TRUE(mirrors(station, *site.robot));
  Client observer(station.port(), kObserverToken);
  Client op(station.port(), kOperatorToken);

  auto f = observer.command(link::Force{0, {"next", "/first"}});
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->accepted);
  EXPECT_NE(f->reason.find("operator"), std::string::npos) << f->reason;
  f = op.command(link::Lock{0, {"/first"}});
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->accepted);
  EXPECT_NE(f->reason.find("supervisor"), std::string::npos) << f->reason;
  f = op.command(link::Start{0, "Patrol", "", {}, Value::object(), Value::object(), std::nullopt});
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->accepted);
  EXPECT_TRUE(site.robot_has("/first"));  // nothing reached the robot

  EXPECT_TRUE(op.accepted(link::SetAutonomy{0, {Autonomy::low}}));  // within the operator's role
  ASSERT_TRUE(eventually([&] { return station->mirror()["autonomy"] == "low"; }));

  // Over HTTP the same rule: the token's role.
  EXPECT_EQ(http_json(station.port(), "POST", "/api/command", kObserverToken, {{"type", "pause"}}).status, 403);
  EXPECT_EQ(http_json(station.port(), "POST", "/api/start", kOperatorToken, {{"file", "patrol.yaml"}}).status, 403);
  EXPECT_EQ(http(station.port(), "PUT", "/api/library/x.yaml", kOperatorToken, kPatrol).status, 403);
  EXPECT_EQ(http(station.port(), "GET", "/api/status", "nobody-has-this-token-1234").status, 401);
  EXPECT_EQ(http(station.port(), "GET", "/api/status").status, 401);
}

TEST(Station, AStationWithAnObserversTokenGivesNobodyMore) {
  Site site;
  StationOptions options = site.options();
  options.robot->token = kObserverToken;
  StationUnderTest station(options);
  start_on_robot(site.robot->port(), "Patrol");
  ASSERT_TRUE(mirrors(station, *site.robot));  // observing is enough to mirror
  Client supervisor(station.port(), kSupervisorToken);
  const auto f = supervisor.command(link::Lock{0, {"/first"}});
  ASSERT_TRUE(f);
  EXPECT_FALSE(f->accepted);
  EXPECT_NE(f->reason.find("observer"), std::string::npos) << f->reason;  // the robot's refusal, passed on
  EXPECT_EQ(station->status()["robot"]["role"], "observer");
}

TEST(Station, StartsAndSwitchesFromTheLibrary) {
  Site site;
  StationOptions options = site.options();
  // The station's library has its own, edited Patrol; it has a copy of the robot's library.
  std::string edited = kPatrol;
  edited.replace(edited.find("Goes from checkpoint"), 4, "Walks");
  write_text(site.dir / "station/patrol.yaml", edited);
  options.robot_library.push_back(site.dir / "robot");
  StationUnderTest station(options);
  ASSERT_TRUE(eventually([&] { return station->connected(); }));

  auto r =
      http_json(station.port(), "POST", "/api/start", kSupervisorToken, {{"file", "patrol.yaml"}, {"autonomy", "low"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["accepted"], true);
  EXPECT_EQ(r.json()["sent"], "patch");  // a patch against the robot's version: the description
  EXPECT_EQ(r.json()["operations"], 1);
  const std::string hash = r.json()["hash"];
  EXPECT_EQ(hash, model::document_hash(model::parse_document(edited).document));
  ASSERT_TRUE(mirrors(station, *site.robot));
  EXPECT_EQ(station->mirror()["hash"], hash);
  EXPECT_EQ(station->mirror()["autonomy"], "low");

  // Switch: lock the last state, edit the library, and send the patch from the running version.
  site.force_on_robot("/first");
  site.force_on_robot("/inner/a");
  site.force_on_robot("/inner/b");
  site.force_on_robot("/both/left");
  site.force_on_robot("/both/right");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/last"); }));
  Client supervisor(station.port(), kSupervisorToken);
  ASSERT_TRUE(supervisor.accepted(link::Lock{0, {"/last"}}));
  std::string longer = kPatrolLonger;
  longer.replace(longer.find("Goes from checkpoint"), 4, "Walks");
  const auto file = http(station.port(), "GET", "/api/library/patrol.yaml", kSupervisorToken).json();
  ASSERT_EQ(http_json(station.port(), "PUT", "/api/library/patrol.yaml", kSupervisorToken,
                      {{"text", longer}, {"base", file["version"]}})
                .status,
            200);
  r = http_json(station.port(), "POST", "/api/switch", kSupervisorToken, {{"file", "patrol.yaml"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["accepted"], true) << r.body;
  EXPECT_LE(r.json()["operations"].get<int>(), 3);
  const link::BehaviorId next = r.json()["behavior"];
  ASSERT_TRUE(eventually([&] { return station->mirror()["behavior"] == next; }));
  ASSERT_TRUE(mirrors(station, *site.robot));
  ASSERT_TRUE(supervisor.accepted(link::Unlock{0, {"/last"}}));
  site.force_on_robot("/last");
  ASSERT_TRUE(eventually([&] { return site.robot_has("/extra"); }));
  ASSERT_TRUE(mirrors(station, *site.robot));  // B' is followed like B
  EXPECT_EQ(station.active_paths(), (std::vector<std::string>{"/", "/extra"}));
}

TEST(Station, AStartSendsTheWholeDocumentWhenTheRobotsVersionIsNotKnownOrNotTheOneThought) {
  Site site;
  write_text(site.dir / "station/patrol.yaml", kPatrol);
  {
    StationUnderTest station(site.options());  // no copy of the robot's library
    ASSERT_TRUE(eventually([&] { return station->connected(); }));
    const auto r = http_json(station.port(), "POST", "/api/start", kSupervisorToken, {{"behavior", "Patrol"}});
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json()["sent"], "document");
    ASSERT_TRUE(mirrors(station, *site.robot));
    ASSERT_TRUE(http_json(station.port(), "POST", "/api/command", kOperatorToken, {{"type", "preempt"}}).status == 200);
    ASSERT_TRUE(eventually([&] { return station->mirror()["running"] == false; }));
  }
  // Copies that are not what the robot has. The robot has Patrol as kPatrol; the station's copy
  // of the robot's library says otherwise, so the patch the station makes against the copy builds
  // another version on the robot (its hash differs) or does not apply at all: the robot refuses,
  // the station sends the whole document once, and the robot runs exactly the station's version.
  const auto with = [](std::string text, const std::string& from, const std::string& to) {
    text.replace(text.find(from), from.size(), to);
    return text;
  };
  const std::string described = with(kPatrol, "Goes from checkpoint", "Runs from checkpoint");
  struct Case {
    const char* what;
    std::string copy;     // what the station believes the robot has
    std::string edited;   // the station's library
    const char* refusal;  // how the robot refuses the patch
    const char* code;     // and its code, which the station decides on
  };
  const std::vector<Case> cases = {
      {"another hash", described, with(described, "format: 1\n", "format: 1\nauthor: Station\n"), "version mismatch",
       "(version: "},
      {"a patch that does not apply", kPatrolLonger,
       with(with(kPatrolLonger, "name: extra", "name: spare"), "{next: extra}", "{next: spare}"), "does not apply",
       "(patch: "},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    TempDir copy;
    write_text(copy / "patrol.yaml", c.copy);
    write_text(site.dir / "station/patrol.yaml", c.edited);
    StationOptions options = site.options();
    options.robot_library.push_back(copy.path());
    StationUnderTest station(options);
    ASSERT_TRUE(eventually([&] { return station->connected(); }));
    const auto r = http_json(station.port(), "POST", "/api/start", kSupervisorToken, {{"file", "patrol.yaml"}});
    ASSERT_EQ(r.status, 200) << r.body;
    EXPECT_EQ(r.json()["accepted"], true) << r.body;
    EXPECT_EQ(r.json()["code"], "none");
    EXPECT_EQ(r.json()["retried"], true);
    EXPECT_EQ(r.json()["sent"], "document");
    EXPECT_TRUE(station.log.contains(c.refusal)) << station.log.text();
    EXPECT_TRUE(station.log.contains(c.code)) << "the code it decided on: " << station.log.text();
    EXPECT_TRUE(station.log.contains("sending the whole document")) << station.log.text();
    ASSERT_TRUE(mirrors(station, *site.robot));
    EXPECT_EQ(station->mirror()["hash"], model::document_hash(model::parse_document(c.edited).document));
    ASSERT_EQ(http_json(station.port(), "POST", "/api/command", kOperatorToken, {{"type", "preempt"}}).status, 200);
    ASSERT_TRUE(eventually([&] { return station->mirror()["running"] == false; }));
  }

  // A refusal that has nothing to do with the version is not retried: it would only come again.
  TempDir copy;
  write_text(copy / "patrol.yaml", kPatrol);
  write_text(site.dir / "station/patrol.yaml", described);
  StationOptions options = site.options();
  options.robot_library.push_back(copy.path());
  StationUnderTest station(options);
  ASSERT_TRUE(eventually([&] { return station->connected(); }));
  const auto r = http_json(station.port(), "POST", "/api/start", kSupervisorToken,
                           {{"file", "patrol.yaml"}, {"parameters", {{"speed", 3}}}});
  EXPECT_EQ(r.status, 409) << r.body;
  EXPECT_EQ(r.json()["accepted"], false);
  EXPECT_EQ(r.json()["retried"], false);
  EXPECT_EQ(r.json()["sent"], "patch");
  EXPECT_NE(r.json()["reason"].get<std::string>().find("speed"), std::string::npos) << r.body;
  EXPECT_EQ(r.json()["code"], "parameters");
  EXPECT_FALSE(station.log.contains("sending the whole document"));

  // Nor is one whose words happen to ask for the whole document: the code decides, not the words.
  const auto words = http_json(station.port(), "POST", "/api/start", kSupervisorToken,
                               {{"file", "patrol.yaml"}, {"parameters", {{"send the whole document", 1}}}});
  EXPECT_EQ(words.status, 409) << words.body;
  EXPECT_EQ(words.json()["code"], "parameters");
  EXPECT_NE(words.json()["reason"].get<std::string>().find("the whole document"), std::string::npos) << words.body;
  EXPECT_EQ(words.json()["retried"], false);
  EXPECT_FALSE(station.log.contains("sending the whole document")) << station.log.text();
}

TEST(Station, AStartByAnotherClientShowsItsAutonomyLevelAtOnce) {
  // A heartbeat too slow to matter: only the started status can tell the mirror the level.
  TempDir dir;
  write_text(dir / "robot/patrol.yaml", kPatrol);
  std::filesystem::create_directories(dir / "station");
  Robot robot(dir / "robot", 0, std::chrono::milliseconds(60000));
  StationUnderTest station(station_options(robot.port(), dir / "station"));
  ASSERT_TRUE(station.wait_in_sync());
  JsonClient browser(station.port(), kObserverToken);  // a client of the station
  ASSERT_EQ(browser.welcome()["type"], "welcome");
  Client other(robot.port(), kSupervisorToken);  // another client, on the robot itself

  const auto start = [&](std::optional<Autonomy> level) {
    link::Start s;
    s.behavior = "Patrol";
    s.autonomy = level;
    ASSERT_TRUE(other.accepted(std::move(s)));
  };
  const auto started = [&] {
    return browser.next_where([](const Value& v) { return v["type"] == "status" && v["status"] == "started"; });
  };
  const auto stop = [&] {
    ASSERT_TRUE(other.accepted(link::Preempt{}));
    ASSERT_TRUE(eventually([&] { return station->mirror()["running"] == false; }));
  };
  for (const auto& [level, shown] :
       {std::pair{std::optional<Autonomy>(Autonomy::low), "low"},
        std::pair{std::optional<Autonomy>(Autonomy::full), "full"}, std::pair{std::optional<Autonomy>(), "high"}}) {
    SCOPED_TRACE(shown);
    ASSERT_NO_FATAL_FAILURE(start(level));
    const auto status = started();
    ASSERT_TRUE(status);
    EXPECT_EQ((*status)["autonomy"], shown) << status->dump();
    // The station took it into its mirror before it told its clients.
    EXPECT_EQ(station->mirror()["autonomy"], shown) << station->mirror().dump();
    ASSERT_NO_FATAL_FAILURE(stop());
  }
}

TEST(Station, ABrokenClientMessageGetsAClearErrorAndNothingIsLost) {
  Site site;
  StationUnderTest station(site.options());
  start_on_robot(site.robot->port(), "Patrol");
  ASSERT_TRUE(mirrors(station, *site.robot));
  JsonClient browser(station.port(), kOperatorToken);
  ASSERT_EQ(browser.welcome()["type"], "welcome") << browser.welcome().dump();
  JsonClient watcher(station.port(), kObserverToken);
  ASSERT_EQ(watcher.welcome()["type"], "welcome");
  const auto error_for = [&](const auto& send) {
    send();
    const std::optional<Value> f =
        browser.next_where([](const Value& v) { return v["type"] == "feedback" && v["command"] == 0; });
    return f ? (*f)["reason"].get<std::string>() : std::string("(no feedback)");
  };
  // Each broken message gets a feedback for command 0 that says what and where.
  std::string reason = error_for([&] { browser.send_text(R"({"type": "autonomy", "id": 3, "level": )"); });
  EXPECT_NE(reason.find("malformed message"), std::string::npos) << reason;
  reason = error_for([&] { browser.send(Value{{"type", "warp"}, {"id", 4}}); });
  EXPECT_NE(reason.find("warp"), std::string::npos) << reason;
  reason = error_for([&] { browser.send(Value{{"type", "autonomy"}, {"id", 5}, {"level", "maximum"}}); });
  EXPECT_NE(reason.find("autonomy.level"), std::string::npos) << reason;
  reason = error_for([&] { browser.send(Value{{"type", "pause"}}); });
  EXPECT_NE(reason.find("pause.id"), std::string::npos) << reason;
  reason = error_for([&] { browser.send_binary(std::string("\xc1\x00\xff", 3)); });
  EXPECT_NE(reason.find("malformed message"), std::string::npos) << reason;
  reason = error_for([&] { browser.send(Value{{"type", "transition"}, {"state", 1}, {"outcome", 0}}); });
  EXPECT_NE(reason.find("transition"), std::string::npos) << reason;
  reason = error_for([&] {
    browser.send(Value{
        {"type", "hello"}, {"version", link::protocol_version}, {"token", kSupervisorToken}, {"encoding", "json"}});
  });
  EXPECT_NE(reason.find("hello"), std::string::npos) << reason;  // no second hello: the role stays
  EXPECT_TRUE(station.log.contains("malformed message"));

  // The session goes on, with its own role; nothing reached the robot; the others saw nothing odd.
  browser.send(Value{{"type", "lock"}, {"id", 6}, {"path", "/first"}});
  auto f = browser.next_where([](const Value& v) { return v["type"] == "feedback" && v["command"] == 6; });
  ASSERT_TRUE(f);
  EXPECT_EQ((*f)["accepted"], false);
  EXPECT_NE((*f)["reason"].get<std::string>().find("supervisor"), std::string::npos) << f->dump();
  browser.send(Value{{"type", "force"}, {"id", 7}, {"path", "/first"}, {"outcome", "next"}});
  f = browser.next_where([](const Value& v) { return v["type"] == "feedback" && v["command"] == 7; });
  ASSERT_TRUE(f);
  EXPECT_EQ((*f)["accepted"], true) << f->dump();
  ASSERT_TRUE(watcher.next_where([](const Value& v) { return v["type"] == "transition" && v["path"] == "/first"; }));
  ASSERT_TRUE(mirrors(station, *site.robot));
  // The broken autonomy command did nothing: the robot's default level, as its heartbeat says.
  EXPECT_TRUE(eventually([&] { return station->mirror()["autonomy"] == "high"; })) << station->mirror().dump();
  EXPECT_EQ(station->status()["clients"].size(), 2u);
}

TEST(Station, AWrongTokenOrAWrongFirstMessageIsRefusedAndTheStationGoesOn) {
  Site site;
  StationUnderTest station(site.options());
  ASSERT_TRUE(eventually([&] { return station->connected(); }));
  JsonClient kept(station.port(), kObserverToken);
  ASSERT_EQ(kept.welcome()["type"], "welcome");
  struct Case {
    std::string first;  // the first message
    const char* code;
    const char* says;
  };
  const std::vector<Case> cases = {
      {R"({"type": "hello", "version": 2, "token": "nobody-has-this-token-1234", "encoding": "json"})", "token",
       "unknown token"},
      {R"({"type": "hello", "version": 2, "token": "", "encoding": "json"})", "token", "no token"},
      {R"({"type": "hello", "version": 2, "encoding": "json"})", "malformed", "hello.token: missing"},
      {R"({"type": "hello", "version": 7, "token": ")" + kOperatorToken + R"(", "encoding": "json"})", "version",
       "version 7"},
      {R"({"type": "hello", "version": 1, "token": ")" + kOperatorToken + R"(", "encoding": "json"})", "version",
       "version 1 is not spoken here"},
      {R"({"type": "attach", "id": 1})", "not_hello", "must be hello"},
      {R"({"type": "hello", "version": 2, "tok)", "malformed", "first message is broken"},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.first);
    link::testing::RawWebSocket ws(station.port());
    ASSERT_TRUE(ws.upgraded());
    ASSERT_TRUE(ws.send_text(c.first));
    const auto frame = ws.receive(kPatience);
    ASSERT_TRUE(frame);
    const Value refusal = Value::parse(frame->payload, nullptr, false);
    EXPECT_EQ(refusal["type"], "refusal") << frame->payload;
    EXPECT_EQ(refusal["code"], c.code) << frame->payload;
    EXPECT_NE(refusal.value("reason", "").find(c.says), std::string::npos) << frame->payload;
    const auto close = ws.receive(kPatience);
    ASSERT_TRUE(close);
    EXPECT_EQ(close->close_code(), 1008);
    EXPECT_TRUE(ws.wait_closed(kPatience));
  }
  // Over HTTP: 401 with the way to authenticate; the station is the same afterwards.
  const auto r = http(station.port(), "GET", "/api/mirror", "nobody-has-this-token-1234");
  EXPECT_EQ(r.status, 401);
  EXPECT_EQ(r.json()["error"], "unknown token");
  EXPECT_NE(r.header("www-authenticate").find("Bearer"), std::string::npos);
  EXPECT_EQ(http(station.port(), "GET", "/api/status", kObserverToken).status, 200);
  EXPECT_TRUE(station->connected());
  EXPECT_EQ(station->status()["clients"].size(), 1u);  // only the one that said hello properly
  start_on_robot(site.robot->port(), "Patrol");
  ASSERT_TRUE(kept.next_where([](const Value& v) { return v["type"] == "status" && v["status"] == "started"; }));
}

TEST(Station, CommandsOverHttpGetTheRobotsFeedback) {
  Site site;
  StationUnderTest station(site.options());
  ASSERT_TRUE(eventually([&] { return station->connected(); }));
  auto r = http_json(station.port(), "POST", "/api/command", kOperatorToken, {{"type", "pause"}});
  EXPECT_EQ(r.status, 409) << r.body;  // nothing runs: the robot refuses
  EXPECT_EQ(r.json()["accepted"], false);
  start_on_robot(site.robot->port(), "Patrol");
  ASSERT_TRUE(mirrors(station, *site.robot));
  r = http_json(station.port(), "POST", "/api/command", kOperatorToken,
                {{"type", "force"}, {"path", "/first"}, {"outcome", "next"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["accepted"], true);
  ASSERT_TRUE(eventually([&] { return site.robot_has("/inner/a"); }));
  r = http_json(station.port(), "POST", "/api/command", kObserverToken,
                {{"type", "get_userdata"}, {"path", "/inner/a"}, {"key", "x"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["reply"]["type"], "userdata");
  r = http_json(station.port(), "POST", "/api/command", kObserverToken, {{"type", "attach"}});
  ASSERT_EQ(r.status, 200) << r.body;
  EXPECT_EQ(r.json()["active_paths"], Value({"/", "/inner", "/inner/a"}));
  EXPECT_EQ(http_json(station.port(), "POST", "/api/command", kOperatorToken, {{"type", "nonsense"}}).status, 400);
  const auto structure = http(station.port(), "GET", "/api/structure", kObserverToken);
  ASSERT_EQ(structure.status, 200);
  EXPECT_EQ(structure.json()["nodes"].size(), 9u);
}

}  // namespace
}  // namespace tandem::ocs::testing
