// Runtime modification B -> B': the running locked state moves into B' and keeps its work.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;
using namespace std::chrono_literals;

namespace {

/// Counts its executions (its "work in flight") and ends after `needed` of them.
class Work final : public State {
public:
  explicit Work(const Parameters& p) : needed_(p.get<int>("needed")) {}
  static StateSpec spec() {
    return {.description = "works for a number of ticks",
            .outcomes = {"done"},
            .output_keys = {{"progress", ""}},
            .parameters = {{.name = "needed", .type = ParamType::integer, .default_value = 5}}};
  }
  void on_start(Context& ctx) override { ctx.log(Severity::debug, "start"); }
  void on_enter(Context& ctx) override { ctx.log(Severity::debug, "enter"); }
  Outcome execute(Context& ctx) override {
    ctx.set("progress", ++count_);
    return count_ >= needed_ ? ctx.outcome("done") : Outcome::none();
  }
  void on_exit(Context& ctx) override { ctx.log(Severity::debug, "exit"); }
  void on_stop(Context& ctx) override { ctx.log(Severity::debug, "stop"); }

private:
  int needed_;
  int count_ = 0;
};

class Fails final : public State {
public:
  static StateSpec spec() { return {.description = "fails to start", .outcomes = {"done"}}; }
  void on_start(Context&) override { throw std::runtime_error("no hardware"); }
  Outcome execute(Context& ctx) override { return ctx.outcome("done"); }
};

struct Version {
  bool extra = false;        // B' adds "report" after "work"
  int needed = 5;            // parameter of the running state
  bool rename_work = false;  // B' drops the active state
  bool new_key_without_default = false;
  bool failing_new_state = false;
};

std::unique_ptr<Behavior> make(const Version& v, std::shared_ptr<CallLog> log) {
  StateMachineBuilder sm;
  sm.outcomes({"finished"}).userdata("progress", 0);
  if (v.new_key_without_default) sm.input_keys({"fresh"});
  const std::string work = v.rename_work ? "work2" : "work";
  sm.add<Work>(work, {{"needed", v.needed}}, {.transitions = {{"done", v.extra ? "report" : "finished"}}});
  if (v.extra) {
    sm.add("report", Scripted::implementation("Report", {"done"}, log, {"done"}), {},
           {.transitions = {{"done", "finished"}}});
  }
  if (v.failing_new_state) sm.add<Fails>("broken", {}, {.transitions = {{"done", "finished"}}});
  return std::make_unique<Behavior>(sm.build(), BehaviorOptions{.name = "b"});
}

struct SwitchTest : ::testing::Test {
  std::shared_ptr<CallLog> log = std::make_shared<CallLog>();
  SimulatedClock clock;
  Recorder rec;
  std::unique_ptr<Behavior> b = make({}, log);

  void SetUp() override {
    b->add_observer(rec);
    b->start(clock.now());
    for (int i = 0; i < 3; ++i) {  // enter + three executions
      b->tick(clock.now());
      clock.advance(100ms);
    }
  }
  void lock() {
    b->submit({.id = 1, .action = command::Lock{"/work"}});
    b->tick(clock.now());
  }
  std::vector<std::string> logs() const {
    std::vector<std::string> out;
    for (const auto& e : rec.of(EventKind::log)) out.push_back(e.path + " " + e.message);
    return out;
  }
};

}  // namespace

TEST_F(SwitchTest, LockedStateMovesIntoNewVersionAndKeepsItsWork) {
  lock();
  ASSERT_EQ(*b->userdata_of("/", "progress"), 4);
  auto next = make({.extra = true}, log);
  ASSERT_EQ(check_switch(*b, *next), std::nullopt);
  const auto before = logs();
  ASSERT_EQ(switch_behavior(*b, *next), std::nullopt);
  EXPECT_EQ(b->status(), BehaviorStatus::switched);
  EXPECT_TRUE(next->running());
  EXPECT_TRUE(next->find("/work")->locked());
  // The running state got neither on_exit nor on_enter nor on_stop; the new state got on_start.
  EXPECT_EQ(logs(), before);
  EXPECT_EQ(*log, (CallLog{"on_start Report"}));
  EXPECT_EQ(*next->userdata_of("/", "progress"), 4);  // userdata carried over

  // The counter goes on from 4 in B': one more execution reaches 5 and is held by the lock.
  next->tick(clock.now() + 100ms);
  EXPECT_EQ(*next->userdata_of("/", "progress"), 5);
  EXPECT_TRUE(next->find("/work")->held());
  next->submit({.id = 2, .action = command::Unlock{}});
  EXPECT_EQ(run(*next, clock), BehaviorStatus::finished);
  // ...and the transition now leads to the state added by the switch.
  EXPECT_EQ(*log,
            (CallLog{"on_start Report", "on_enter Report", "execute Report", "on_exit Report", "on_stop Report"}));
  EXPECT_EQ(logs().back(), "/work stop");
}

TEST_F(SwitchTest, RefusedWithoutLock) {
  auto next = make({.extra = true}, log);
  const auto r = switch_behavior(*b, *next);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->condition, "lock");
  EXPECT_TRUE(b->running());
  EXPECT_EQ(next->status(), BehaviorStatus::idle);
}

TEST_F(SwitchTest, RefusedWhenActiveStateIsMissing) {
  lock();
  auto next = make({.rename_work = true}, log);
  const auto r = switch_behavior(*b, *next);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->condition, "active_path");
  EXPECT_EQ(r->path, "/work");
  EXPECT_TRUE(b->running());
}

TEST_F(SwitchTest, RefusedWhenRunningParametersChange) {
  lock();
  auto next = make({.needed = 9}, log);
  const auto r = switch_behavior(*b, *next);
  ASSERT_TRUE(r);
  EXPECT_NE(r->message.find("parameters"), std::string::npos);
}

TEST_F(SwitchTest, RefusedWhenNewKeyHasNoDefault) {
  lock();
  auto next = make({.new_key_without_default = true}, log);
  const auto r = switch_behavior(*b, *next);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->condition, "defaults");
  EXPECT_NE(r->message.find("'fresh'"), std::string::npos);
}

TEST_F(SwitchTest, FailingStartOfNewStateLeavesOldVersionRunning) {
  lock();
  auto next = make({.failing_new_state = true}, log);
  const auto r = switch_behavior(*b, *next);
  ASSERT_TRUE(r);
  EXPECT_EQ(r->condition, "start");
  EXPECT_EQ(r->path, "/broken");
  EXPECT_NE(r->message.find("no hardware"), std::string::npos);
  EXPECT_TRUE(b->running());
  // B goes on as if nothing happened: unlock and it finishes.
  b->submit({.id = 2, .action = command::Unlock{}});
  EXPECT_EQ(run(*b, clock), BehaviorStatus::finished);
}
