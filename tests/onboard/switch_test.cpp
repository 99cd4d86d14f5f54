// Runtime modification over the link (DESIGN.md section 3, "switch"): B' arrives as a JSON Patch
// against the running version while a lock is held; the locked state moves into B' with its work
// in flight; every condition the robot checks refuses with the reason and leaves B running.
#include "onboard/support.hpp"

namespace tandem::onboard::testing {
namespace {

using link::StatusKind;

/// B' of "Counting": the Counter goes on to a new state "report"; a new key "note" with a default.
Value counting_with_report() {
  Value json = json_of(kCounting);
  json["root"]["states"][0]["transitions"]["done"] = "report";
  json["root"]["states"].push_back({{"name", "report"},
                                    {"implementation", "Log"},
                                    {"parameters", {{"text", "counted to the end"}}},
                                    {"transitions", {{"done", "finished"}}},
                                    {"rate", 50}});
  json["userdata"]["note"] = "from B'";
  return json;
}

class SwitchTest : public OnboardTest {
protected:
  /// Starts `name`, lets the Counter at `counter` count a little, and locks `lock` (when given).
  void run_and_lock(const std::string& name, const std::string& counter, const std::string& lock) {
    robot();
    op = connect(kSupervisorToken);
    ASSERT_NO_FATAL_FAILURE(start_running(*op, name));
    ASSERT_TRUE(link::testing::eventually([&] { return counter_log.executions >= 3; }, kPatience));
    if (!lock.empty()) {
      const auto f = op->command(link::Lock{0, {lock}});
      ASSERT_TRUE(f.accepted) << f.reason;
      ASSERT_TRUE(op->wait_for<link::Locked>([&](const link::Locked& l) { return l.state == state_id_of(lock); }));
    }
    const auto snap = op->attach();
    ASSERT_TRUE(snap);
    running = *snap;
    structure = op->structure()->document;
    counter_path = counter;
  }
  /// A switch to `next` as tandem op sends it: a patch against the running version, its base and hash.
  [[nodiscard]] link::Switch switch_to(const Value& next) const {
    return link::Switch{0, running.behavior, link::Patch{Value::diff(structure, next)}, hash_of(next)};
  }
  /// Sends `request`, expects it refused with `code` and every one of `reasons` in the feedback, and B running
  /// as before: the same version, the Counter active, counting on with the same object.
  void expect_refused(link::Switch request, link::FeedbackCode code, const std::vector<std::string>& reasons) {
    const auto from = op->mark();
    const auto f = op->command(std::move(request));
    EXPECT_FALSE(f.accepted);
    EXPECT_EQ(f.code, code) << link::to_string(f.code) << ": " << f.reason;
    for (const auto& r : reasons) EXPECT_NE(f.reason.find(r), std::string::npos) << "'" << r << "' in: " << f.reason;
    EXPECT_TRUE(
        op->all<link::Status>([](const link::Status& s) { return s.kind == StatusKind::switched; }, from).empty());
    const int executions = counter_log.executions;
    const auto snap = op->attach();
    ASSERT_TRUE(snap);
    EXPECT_EQ(snap->behavior, running.behavior) << "B runs";
    EXPECT_EQ(snap->hash, running.hash);
    EXPECT_TRUE(is_active(*snap, counter_path));
    EXPECT_EQ(snap->locked, running.locked) << "the lock stays as it was";
    EXPECT_TRUE(link::testing::eventually([&] { return counter_log.executions > executions + 2; }, kPatience))
        << "the Counter keeps counting";
    EXPECT_EQ(counter_log.enters, 1) << "and was never entered again";
    EXPECT_EQ(counter_log.exits, 0);
    const auto structure_now = op->structure();
    ASSERT_TRUE(structure_now);
    EXPECT_EQ(structure_now->document, structure) << "the robot still serves B's document";
  }

  std::unique_ptr<Operator> op;
  link::Snapshot running;
  Value structure;
  std::string counter_path;
};

TEST_F(SwitchTest, LockedStateMovesIntoTheNewVersionWithItsWorkInFlight) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  const auto count_before = op->userdata("count");
  ASSERT_TRUE(count_before);
  ASSERT_GE(count_before->get<int>(), 3);

  const Value next = counting_with_report();
  const auto from = op->mark();
  const auto f = op->command(switch_to(next));
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto switching = op->status(StatusKind::switching, from);
  ASSERT_TRUE(switching);
  EXPECT_EQ(switching->command, f.command);
  const auto switched = op->status(StatusKind::switched, from);
  ASSERT_TRUE(switched);
  EXPECT_EQ(switched->behavior, model::behavior_id_of(hash_of(next))) << "the switch reports the new id";
  EXPECT_EQ(switched->command, f.command);

  // B' runs, with the Counter still active, still locked, and the very same object counting on.
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->behavior, model::behavior_id_of(hash_of(next)));
  EXPECT_EQ(snap->hash, hash_of(next));
  EXPECT_TRUE(is_active(*snap, "/count"));
  EXPECT_NE(std::find(snap->locked.begin(), snap->locked.end(), state_id_of("/count")), snap->locked.end());
  const auto count_after = op->userdata("count");
  ASSERT_TRUE(count_after);
  EXPECT_GE(count_after->get<int>(), count_before->get<int>()) << "userdata carried over, the count goes on";
  const auto note = op->userdata("note", "/");
  ASSERT_TRUE(note) << "the key new in B' has its default";
  EXPECT_EQ(*note, "from B'");
  const auto structure_now = op->structure();
  ASSERT_TRUE(structure_now);
  EXPECT_EQ(structure_now->behavior, snap->behavior);
  EXPECT_EQ(structure_now->document, next);
  EXPECT_TRUE(op->all<link::Entered>(entered("/count"), from).empty()) << "no on_enter in B'";

  // Unlock, end the Counter: the new state runs.
  ASSERT_TRUE(op->command(link::Unlock{}).accepted);
  ASSERT_TRUE(op->command(link::Force{0, {"done", "/count"}}).accepted);
  ASSERT_TRUE(op->wait_for<link::Transition>(left("/count"), from));
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/report"), from)) << "the state new in B' runs";
  const auto log = op->wait_for<link::LogLine>(
      [](const link::LogLine& l) { return l.text.find("counted to the end") != std::string::npos; }, from);
  ASSERT_TRUE(log);
  EXPECT_EQ(log->state, state_id_of("/report"));
  const auto finished = op->status(StatusKind::finished, from);
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->detail, "finished");
  EXPECT_EQ(finished->behavior, snap->behavior);

  EXPECT_EQ(counter_log.enters, 1) << "the Counter was entered once, in B";
  EXPECT_EQ(counter_log.exits, 1);
  EXPECT_EQ(counter_log.count_at_exit, counter_log.executions) << "one object did every execution: no restart";
}

TEST_F(SwitchTest, WaitKeepsItsDeadlineAcrossTheSwitch) {
  // The generic Wait computes its deadline on entering: it must not be entered again in B'.
  robot();
  op = connect();
  link::Start start;
  start.behavior = "Hello World";
  start.parameters = {{"pause", 10}};  // greet, wait 10 s, goodbye
  const auto mark = op->mark();
  ASSERT_TRUE(op->command(start).accepted);
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/wait"), mark));
  ASSERT_TRUE(op->command(link::Lock{0, {"/wait"}}).accepted);
  const auto structure_b = op->structure();
  ASSERT_TRUE(structure_b);
  Value next = structure_b->document;
  next["root"]["states"][2]["parameters"]["text"] = "Goodbye from B'.";
  const auto f = op->command(
      link::Switch{0, structure_b->behavior, link::Patch{Value::diff(structure_b->document, next)}, hash_of(next)});
  ASSERT_TRUE(f.accepted) << f.reason;
  ASSERT_TRUE(op->status(StatusKind::switched, mark));
  ASSERT_TRUE(op->command(link::Unlock{}).accepted);
  ASSERT_TRUE(op->command(link::Force{0, {"done", "/wait"}}).accepted);
  ASSERT_TRUE(op->wait_for<link::LogLine>(
      [](const link::LogLine& l) { return l.text.find("Goodbye from B'.") != std::string::npos; }, mark));
  ASSERT_TRUE(op->status(StatusKind::finished, mark));
  EXPECT_EQ(op->all<link::Entered>(entered("/wait"), mark).size(), 1u) << "entered once, in B";
}

TEST_F(SwitchTest, LockedContainerMovesWhenOnlyItsOutsideChanged) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Nested", "/outer/count", "/outer"));
  Value next = structure;
  next["root"]["states"][0]["transitions"]["done"] = "report";
  next["root"]["states"].push_back({{"name", "report"},
                                    {"implementation", "Log"},
                                    {"parameters", {{"text", "outer done"}}},
                                    {"transitions", {{"done", "finished"}}}});
  const auto from = op->mark();
  const auto f = op->command(switch_to(next));
  ASSERT_TRUE(f.accepted) << f.reason;
  ASSERT_TRUE(op->status(StatusKind::switched, from));
  ASSERT_TRUE(op->command(link::Unlock{}).accepted);
  ASSERT_TRUE(op->command(link::Force{0, {"done", "/outer/count"}}).accepted);
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/report"), from));
  ASSERT_TRUE(op->status(StatusKind::finished, from));
  EXPECT_EQ(counter_log.enters, 1);
  EXPECT_EQ(counter_log.count_at_exit, counter_log.executions);
}

// ---- every refusal leaves B running and says why ----

TEST_F(SwitchTest, RefusedWithoutLock) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", ""));
  expect_refused(switch_to(counting_with_report()), link::FeedbackCode::switch_condition,
                 {"[lock]", "no state is locked"});
}

TEST_F(SwitchTest, RefusedWhenTheLockedStateIsMissingInTheNewVersion) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value next = structure;
  next["root"]["initial"] = "counter";
  next["root"]["states"][0]["name"] = "counter";
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition,
                 {"[active_path]", "/count", "does not exist in the new version"});
}

TEST_F(SwitchTest, RefusedWhenAnActiveContainerIsMissingInTheNewVersion) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Nested", "/outer/count", "/outer/count"));
  Value next = structure;
  next["root"]["initial"] = "inner";
  next["root"]["states"][0]["name"] = "inner";
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition,
                 {"[active_path]", "/outer", "does not exist in the new version"});
}

TEST_F(SwitchTest, RefusedWhenTheImplementationChanged) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value next = structure;
  next["root"]["states"][0]["implementation"] = "Wait";
  next["root"]["states"][0]["parameters"] = {{"seconds", 1}};
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition,
                 {"[active_path]", "/count", "'Counter'", "'Wait'"});
}

TEST_F(SwitchTest, RefusedWhenTheActiveStateChangedItsParameters) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value next = structure;
  next["root"]["states"][0]["parameters"] = {{"needed", 5}};
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition, {"[active_path]", "/count", "parameters"});
}

TEST_F(SwitchTest, RefusedWhenTheLockedContainerChangedInside) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Nested", "/outer/count", "/outer"));
  Value next = structure;
  auto& inner = next["root"]["states"][0]["states"];
  inner[0]["transitions"]["done"] = "report";
  inner.push_back({{"name", "report"},
                   {"implementation", "Log"},
                   {"parameters", {{"text", "inside"}}},
                   {"transitions", {{"done", "done"}}}});
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition, {"[locked_unchanged]", "/outer"});
}

TEST_F(SwitchTest, RefusedWhenTheNewVersionFailsTheConsistencyCheck) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value next = counting_with_report();
  next["root"]["states"][1]["transitions"]["done"] = "nowhere";
  expect_refused(switch_to(next), link::FeedbackCode::invalid, {"fails the consistency check", "nowhere"});
}

TEST_F(SwitchTest, RefusedWhenANewKeyHasNoDefault) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value next = structure;
  next["interface"]["input_keys"] = Value::array({"target"});  // a root key nothing gives a value
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition, {"[defaults]", "'target'", "no default"});
}

TEST_F(SwitchTest, RefusedWhenANewStateCannotStart) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value next = structure;
  next["root"]["states"][0]["transitions"]["done"] = "grip";
  next["root"]["states"].push_back(
      {{"name", "grip"}, {"implementation", "Fragile"}, {"transitions", {{"done", "finished"}}}});
  expect_refused(switch_to(next), link::FeedbackCode::switch_condition, {"[start]", "/grip", "no gripper attached"});
}

TEST_F(SwitchTest, RefusedWhenMadeAgainstAnotherVersion) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  auto request = switch_to(counting_with_report());
  request.base = running.behavior + 1;
  expect_refused(
      request, link::FeedbackCode::version,
      {"made against behavior " + std::to_string(running.behavior + 1), std::to_string(running.behavior) + " runs"});
}

TEST_F(SwitchTest, RefusedWhenThePatchDoesNotApply) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  auto request = switch_to(counting_with_report());
  request.revision = link::Patch{Value::array({{{"op", "test"}, {"path", "/root/initial"}, {"value", "elsewhere"}},
                                               {{"op", "replace"}, {"path", "/root/initial"}, {"value", "count"}}})};
  expect_refused(request, link::FeedbackCode::patch, {"the patch does not apply"});
}

TEST_F(SwitchTest, RefusedWhenTheResultIsNotTheVersionTheSenderMeant) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  auto request = switch_to(counting_with_report());
  request.hash = "0123456789abcdef";
  expect_refused(request, link::FeedbackCode::version, {"0123456789abcdef"});
}

TEST_F(SwitchTest, RefusedWhenNothingRuns) {
  robot();
  op = connect();
  const auto f = op->command(link::Switch{0, 0, link::Document{counting_with_report()}, ""});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("no behavior"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::not_running);
}

TEST_F(SwitchTest, AfterRefusalsAValidSwitchStillWorks) {
  ASSERT_NO_FATAL_FAILURE(run_and_lock("Counting", "/count", "/count"));
  Value broken = structure;
  broken["root"]["states"][0]["implementation"] = "Log";
  broken["root"]["states"][0]["parameters"] = {{"text", "x"}};
  expect_refused(switch_to(broken), link::FeedbackCode::switch_condition, {"[active_path]"});
  auto stale = switch_to(counting_with_report());
  stale.base += 1;
  expect_refused(stale, link::FeedbackCode::version, {"made against behavior"});

  const auto from = op->mark();
  const auto f = op->command(switch_to(counting_with_report()));
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto switched = op->status(StatusKind::switched, from);
  ASSERT_TRUE(switched);
  EXPECT_EQ(switched->behavior, model::behavior_id_of(hash_of(counting_with_report())));
  EXPECT_EQ(counter_log.enters, 1);
}

}  // namespace
}  // namespace tandem::onboard::testing
