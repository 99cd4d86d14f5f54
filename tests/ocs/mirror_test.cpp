// The mirror against the real core: a behavior runs in-process, every event it emits goes through
// the link's messages (as the robot sends them) into the mirror, and after every tick the mirror's
// active states must be the behavior's. Then: what a lost event does to the heartbeat check.

#include <gtest/gtest.h>

#include <set>

#include "ocs/support/station.hpp"
#include "tandem/model/build.hpp"
#include "tandem/ocs/mirror.hpp"

namespace tandem::ocs::testing {
namespace {

/// A behavior of a document, run on simulated time, its events fed to a mirror as link messages.
class Driven final : public Observer {
public:
  Driven(std::shared_ptr<const model::Document> document, const model::BehaviorSet& library, Mirror& mirror)
      : mirror_(mirror), registry_(test_registry()) {
    const std::string hash = model::document_hash(*document);
    id_ = model::behavior_id_of(hash);
    auto structure = std::make_shared<const Structure>(Structure::of(document, registry_.get(), library.resolver()));
    behavior_ = model::build_behavior(*document, *registry_, library.resolver(), {.autonomy = Autonomy::full});
    behavior_->add_observer(*this);
    behavior_->start(clock_.now());
    mirror_.set_structure(structure);
  }

  void on_event(const Event& e) override {
    if (const auto m = link::message_of(e, id_, behavior_ ? behavior_->name() : "")) {
      if (drop_next_ && std::holds_alternative<link::Transition>(*m)) {
        drop_next_ = false;
        return;
      }
      messages.push_back(*m);
      (void)mirror_.apply(*m);
    }
  }

  /// One tick at the next time something is due (or now, for a command).
  void tick() {
    const Time due = behavior_->next_due();
    if (due != Time::max() && due > clock_.now()) clock_.advance(due - clock_.now());
    behavior_->tick(clock_.now());
  }
  template <class Action>
  void command(Action action) {
    behavior_->submit(Command{++commands_, std::move(action)});
  }

  [[nodiscard]] std::set<StateId> active() const {
    std::set<StateId> out;
    if (!behavior_->running()) return out;
    for (const Node* n : behavior_->active_nodes()) out.insert(n->id());
    return out;
  }
  [[nodiscard]] link::Heartbeat heartbeat() const {
    const std::set<StateId> set = active();
    const std::vector<StateId> ids(set.begin(), set.end());
    return {behavior_->running() ? id_ : 0, link::checksum_of(ids), behavior_->autonomy()};
  }
  [[nodiscard]] Behavior& behavior() noexcept { return *behavior_; }
  void drop_next_transition() noexcept { drop_next_ = true; }

  std::vector<link::Message> messages;

private:
  Mirror& mirror_;
  std::shared_ptr<const StateRegistry> registry_;
  SimulatedClock clock_;
  std::unique_ptr<Behavior> behavior_;
  link::BehaviorId id_ = 0;
  CommandId commands_ = 0;
  bool drop_next_ = false;
};

[[nodiscard]] std::shared_ptr<const model::Document> parse(const std::string& text) {
  auto parsed = model::parse_document(text, "test");
  EXPECT_TRUE(parsed.ok()) << (parsed.diagnostics.empty() ? "" : model::format(parsed.diagnostics.front()));
  return std::make_shared<const model::Document>(std::move(parsed.document));
}

[[nodiscard]] std::set<StateId> as_set(const std::vector<StateId>& ids) {
  return {ids.begin(), ids.end()};
}

[[nodiscard]] std::vector<std::string> paths(const Mirror& m) {
  std::vector<std::string> out;
  for (const StateId id : m.active()) out.push_back(m.path_of(id));
  return out;
}

/// Ticks until nothing is due, checking the mirror after every tick.
void tick_and_compare(Driven& run, Mirror& mirror, int ticks = 50) {
  for (int i = 0; i < ticks && run.behavior().running(); ++i) {
    run.tick();
    ASSERT_EQ(as_set(mirror.active()), run.active()) << "after tick " << i;
    ASSERT_EQ(mirror.checksum(), run.heartbeat().checksum);
    if (run.behavior().next_due() == Time::max()) break;
  }
}

TEST(Mirror, FollowsEveryTransitionThroughContainersAndConcurrency) {
  Mirror mirror;
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/first"}));
  for (const char* path : {"/first", "/inner/a", "/inner/b", "/both/left", "/both/right"}) {
    run.command(command::Force{"next", path});
    tick_and_compare(run, mirror);
  }
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/last"}));
  EXPECT_TRUE(mirror.running());
  run.command(command::Force{"next", "/last"});
  tick_and_compare(run, mirror);
  EXPECT_FALSE(run.behavior().running());
  EXPECT_FALSE(mirror.running());
  EXPECT_TRUE(mirror.active().empty());
}

TEST(Mirror, ConcurrencyBranchesEndOneByOne) {
  Mirror mirror;
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  for (const char* path : {"/first", "/inner/a", "/inner/b"}) {
    run.command(command::Force{"next", path});
    tick_and_compare(run, mirror);
  }
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/both", "/both/left", "/both/right"}));
  run.command(command::Force{"next", "/both/right"});
  tick_and_compare(run, mirror);
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/both", "/both/left"}));
}

TEST(Mirror, RepeatOfAContainerStartsItAgain) {
  Mirror mirror;
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  run.command(command::Force{"next", "/first"});
  tick_and_compare(run, mirror);
  run.command(command::Force{"next", "/inner/a"});
  tick_and_compare(run, mirror);
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/inner", "/inner/b"}));
  run.command(command::Repeat{"/inner"});
  // The robot leaves the container's states without a word (an exit that is no transition) and
  // enters the container again on its next tick: the entered puts the mirror right.
  run.tick();
  tick_and_compare(run, mirror);
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/inner", "/inner/a"}));
}

TEST(Mirror, FollowsEmbeddedBehaviorsOnTheirOwnTime) {
  model::BehaviorSet library;
  ASSERT_FALSE(
      model::has_errors(library.load_directory(std::filesystem::path(TANDEM_SOURCE_DIR) / "examples/behaviors")));
  Mirror mirror;
  Driven run(library.find("Inspect Site"), library, mirror);
  tick_and_compare(run, mirror, 2000);
  EXPECT_GT(run.messages.size(), 10u);
  run.command(command::Preempt{});
  tick_and_compare(run, mirror);
  EXPECT_TRUE(mirror.active().empty());
}

TEST(Mirror, RequestsHeldOutcomesAndLocksAreKept) {
  Mirror mirror;
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  run.command(command::Lock{"/first"});
  run.command(command::Force{"next", "/first"});
  tick_and_compare(run, mirror);
  EXPECT_EQ(mirror.locked(), (std::vector<StateId>{state_id_of("/first")}));
  const auto pending = mirror.pending();
  ASSERT_EQ(pending.size(), 1u);
  const auto* held = std::get_if<link::OutcomeHeld>(&pending[0]);
  ASSERT_NE(held, nullptr);
  EXPECT_EQ(held->outcome, 0);
  const Value j = mirror.to_json();
  EXPECT_EQ(j["active"][1]["path"], "/first");
  EXPECT_EQ(j["active"][1]["locked"], true);
  EXPECT_EQ(j["active"][1]["held"]["outcome_name"], "next");
  run.command(command::Unlock{"/first"});
  tick_and_compare(run, mirror);
  EXPECT_TRUE(mirror.locked().empty());
  EXPECT_TRUE(mirror.pending().empty());
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/inner", "/inner/a"}));
}

TEST(Mirror, ALostTransitionInAStateMachineHealsWithTheNextEntered) {
  Mirror mirror(2);
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  run.drop_next_transition();  // /first -> /inner is lost; the entered of /inner is not
  run.command(command::Force{"next", "/first"});
  run.tick();
  run.tick();
  EXPECT_EQ(as_set(mirror.active()), run.active());
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);
}

TEST(Mirror, ALostEventIsNoticedOnTheSecondHeartbeatThatDisagrees) {
  Mirror mirror(2);
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  for (const char* path : {"/first", "/inner/a", "/inner/b"}) {
    run.command(command::Force{"next", path});
    tick_and_compare(run, mirror);
  }
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);
  EXPECT_TRUE(mirror.in_sync());

  run.drop_next_transition();  // /both/right ends, and the mirror does not hear of it
  run.command(command::Force{"next", "/both/right"});
  run.tick();
  EXPECT_NE(mirror.checksum(), run.heartbeat().checksum);
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);  // once may be a heartbeat between two events
  EXPECT_FALSE(mirror.in_sync());
  EXPECT_TRUE(mirror.apply(run.heartbeat()).resync);   // twice: resync
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);  // asked once, until the snapshot comes
  EXPECT_EQ(mirror.resyncs(), 1);

  // The robot's answer puts it right.
  link::Snapshot snapshot;
  snapshot.behavior = run.heartbeat().behavior;
  snapshot.name = "Patrol";
  for (const Node* n : run.behavior().active_nodes()) snapshot.active.push_back(n->id());
  (void)mirror.apply(snapshot);
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);
  EXPECT_TRUE(mirror.in_sync());
  EXPECT_EQ(as_set(mirror.active()), run.active());
  // And it follows on from there.
  run.command(command::Force{"next", "/both/left"});
  tick_and_compare(run, mirror);
  EXPECT_EQ(paths(mirror), (std::vector<std::string>{"/", "/last"}));
}

TEST(Mirror, OneDisagreementBetweenAgreementsIsNoResync) {
  Mirror mirror(2);
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  link::Heartbeat wrong = run.heartbeat();
  wrong.checksum ^= 1;
  EXPECT_FALSE(mirror.apply(wrong).resync);
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);
  EXPECT_FALSE(mirror.apply(wrong).resync);
  EXPECT_FALSE(mirror.apply(run.heartbeat()).resync);
  EXPECT_EQ(mirror.resyncs(), 0);
}

TEST(Mirror, AnnotatesMessagesWithPathsAndNames) {
  Mirror mirror;
  const model::BehaviorSet none;
  Driven run(parse(kPatrol), none, mirror);
  tick_and_compare(run, mirror);
  const Value t = mirror.annotate(link::Transition{state_id_of("/first"), 0});
  EXPECT_EQ(t["type"], "transition");
  EXPECT_EQ(t["path"], "/first");
  EXPECT_EQ(t["outcome_name"], "next");
  EXPECT_EQ(t["target"], "/inner");
  const Value abort = mirror.annotate(link::Transition{state_id_of("/first"), 1});
  EXPECT_EQ(abort["container_outcome"], "failed");
  const Value r = mirror.annotate(link::OutcomeRequest{state_id_of("/inner/b"), 0, Autonomy::high});
  EXPECT_EQ(r["path"], "/inner/b");
  EXPECT_EQ(r["outcome_name"], "next");
  const Value s = mirror.annotate(mirror.snapshot(7));
  EXPECT_EQ(s["command"], 7);
  EXPECT_EQ(s["active_paths"], Value({"/", "/first"}));
  EXPECT_EQ(mirror.annotate(link::Entered{4242})["path"], "#4242");
}

TEST(Mirror, ANewStartForgetsTheOldRunAndAskForItsStructure) {
  Mirror mirror;
  link::Status started{link::StatusKind::started, 99, "Other", {}, 0};
  const auto effect = mirror.apply(started);
  EXPECT_TRUE(effect.behavior_changed);
  EXPECT_TRUE(effect.structure_wanted);
  EXPECT_EQ(mirror.active(), (std::vector<StateId>{state_id_of("/")}));
  (void)mirror.apply(link::Status{link::StatusKind::finished, 99, "Other", "done", 0});
  EXPECT_FALSE(mirror.running());
  EXPECT_TRUE(mirror.active().empty());
  EXPECT_EQ(mirror.snapshot(1).behavior, 0u);
}

}  // namespace
}  // namespace tandem::ocs::testing
