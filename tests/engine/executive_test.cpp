// The onboard executive: starts, commands, switches prepared on the worker thread, heartbeat and
// the link-loss policy, driven deterministically with spin_once() on a simulated clock.
#include "tandem/engine/executive.hpp"

#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <mutex>
#include <thread>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::engine;
using namespace tandem::testing;
using namespace std::chrono_literals;

namespace {

/// Runs until `needed` executions; records the simulated time of every execution.
class Work final : public State {
public:
  explicit Work(const Parameters& p) : needed_(p.get<int>("needed")) {}
  static StateSpec spec() {
    return {.description = "works",
            .outcomes = {"done"},
            .parameters = {{.name = "needed", .type = ParamType::integer, .default_value = 1000000}}};
  }
  Outcome execute(Context& ctx) override {
    times.push_back(ctx.now());
    return static_cast<int>(times.size()) >= needed_ ? ctx.outcome("done") : Outcome::none();
  }
  static inline std::vector<Time> times;

private:
  int needed_;
};

/// Records the thread that destroys it.
class Freed final : public State {
public:
  static StateSpec spec() { return {.description = "remembers where it is freed", .outcomes = {"done"}}; }
  ~Freed() override {
    const std::lock_guard lock(mutex);
    freed_on.push_back(std::this_thread::get_id());
  }
  Outcome execute(Context& ctx) override { return ctx.outcome("done"); }
  static inline std::mutex mutex;
  static inline std::vector<std::thread::id> freed_on;
};

class Throws final : public State {
public:
  static StateSpec spec() { return {.description = "throws", .outcomes = {"done"}}; }
  Outcome execute(Context&) override { throw std::runtime_error("sensor unplugged"); }
};

struct Collector final : Listener {
  void on_event(const Event& e) override { events.on_event(e); }
  void on_status(const StatusReport& r) override { statuses.push_back(r); }
  void on_heartbeat(const Heartbeat& h) override { beats.push_back(h); }
  [[nodiscard]] std::vector<Status> kinds() const {
    std::vector<Status> out;
    for (const auto& s : statuses) out.push_back(s.status);
    return out;
  }
  Recorder events;
  std::vector<StatusReport> statuses;
  std::vector<Heartbeat> beats;
};

Preparation version(int extra_states, std::uint32_t id, std::shared_ptr<std::latch> hold = nullptr) {
  return [=] {
    if (hold) hold->wait();
    StateMachineBuilder sm;
    sm.outcomes({"finished"});
    sm.add<Work>("work", {}, {.transitions = {{"done", extra_states > 0 ? "x0" : "finished"}}});
    auto log = std::make_shared<CallLog>();
    for (int i = 0; i < extra_states; ++i) {
      const std::string next = i + 1 < extra_states ? "x" + std::to_string(i + 1) : "finished";
      sm.add("x" + std::to_string(i), Scripted::implementation("X", {"done"}, log, {"done"}), {},
             {.transitions = {{"done", next}}});
    }
    return Prepared{std::make_unique<Behavior>(sm.build(), BehaviorOptions{.name = "patrol"}), "patrol", id};
  };
}

struct ExecutiveTest : ::testing::Test {
  SimulatedClock clock;
  Collector out;
  std::unique_ptr<Executive> exec;

  void SetUp() override {
    Work::times.clear();
    exec = std::make_unique<Executive>(clock, engine::Options{.heartbeat_period = 1s, .link_loss = {.timeout = 5s}});
    exec->add_listener(out);
  }
  /// Spins until `done` holds (the worker thread prepares asynchronously), ticking 100 ms each time.
  template <typename Pred>
  void spin_until(Pred done, int max_spins = 1000) {
    for (int i = 0; i < max_spins && !done(); ++i) {
      exec->spin_once();
      if (!done()) {
        std::this_thread::sleep_for(1ms);
        clock.advance(100ms);
      }
    }
    ASSERT_TRUE(done());
  }
  bool has(Status s) const {
    const auto k = out.kinds();
    return std::find(k.begin(), k.end(), s) != k.end();
  }
};

}  // namespace

TEST_F(ExecutiveTest, StartsPreparedBehaviorAndReportsItsLife) {
  exec->start(version(0, 42), 7);
  spin_until([&] { return has(Status::running); });
  EXPECT_EQ(out.statuses.front().status, Status::started);
  EXPECT_EQ(out.statuses.front().command, 7u);
  EXPECT_EQ(out.statuses.front().behavior_id, 42u);
  exec->submit({.id = 8, .action = command::Force{"done", "/work"}});
  spin_until([&] { return has(Status::finished); });
  EXPECT_EQ(out.statuses.back().detail, "finished");
}

TEST_F(ExecutiveTest, CommandWithoutBehaviorIsRefusedWithFeedback) {
  exec->submit({.id = 3, .action = command::Pause{}});
  exec->spin_once();
  const auto* fb = out.events.last_feedback();
  ASSERT_NE(fb, nullptr);
  EXPECT_EQ(fb->command, 3u);
  EXPECT_FALSE(fb->accepted);
  EXPECT_EQ(fb->message, "no behavior is running");
}

TEST_F(ExecutiveTest, SecondStartWhileRunningIsRefused) {
  exec->start(version(0, 1), 1);
  spin_until([&] { return has(Status::running); });
  exec->start(version(0, 2), 2);
  spin_until([&] { return has(Status::error); });
  EXPECT_EQ(out.statuses.back().command, 2u);
  EXPECT_NE(out.statuses.back().detail.find("preempt it first"), std::string::npos);
}

TEST_F(ExecutiveTest, FailingPreparationIsReported) {
  exec->start([]() -> Prepared { throw LogicError("document broken at line 3"); }, 5);
  spin_until([&] { return has(Status::error); });
  EXPECT_NE(out.statuses.back().detail.find("line 3"), std::string::npos);
}

TEST_F(ExecutiveTest, ThrowingStateFailsBehaviorAndNextStartWorks) {
  exec->start(
      [] {
        auto root = StateMachineBuilder()
                        .outcomes({"finished"})
                        .add<Throws>("probe", {}, {.transitions = {{"done", "finished"}}})
                        .build();
        return Prepared{std::make_unique<Behavior>(std::move(root)), "probe", 9};
      },
      1);
  spin_until([&] { return has(Status::failed); });
  EXPECT_NE(out.statuses.back().detail.find("/probe"), std::string::npos);
  EXPECT_NE(out.statuses.back().detail.find("sensor unplugged"), std::string::npos);
  exec->start(version(0, 10), 2);
  spin_until([&] { return has(Status::running) && out.statuses.back().behavior_id == 10u; });
}

TEST_F(ExecutiveTest, SwitchPreparedOnWorkerWhileLockedStateKeepsTicking) {
  exec->start(version(0, 1), 1);
  spin_until([&] { return has(Status::running); });
  exec->submit({.id = 2, .action = command::Lock{"/work"}});
  spin_until([&] { return out.events.of(EventKind::locked).size() == 1; });

  auto hold = std::make_shared<std::latch>(1);
  exec->switch_to(version(1000, 2, hold), 3);
  // The worker is blocked preparing B'; B keeps ticking meanwhile.
  const std::size_t before = Work::times.size();
  for (int i = 0; i < 5; ++i) {
    exec->spin_once();
    clock.advance(100ms);
  }
  EXPECT_TRUE(has(Status::switching));
  EXPECT_FALSE(has(Status::switched));
  EXPECT_GE(Work::times.size(), before + 4);
  hold->count_down();
  spin_until([&] { return has(Status::switched); });
  EXPECT_EQ(out.statuses.back().behavior_id, 2u);
  for (int i = 0; i < 5; ++i) {
    clock.advance(100ms);
    exec->spin_once();
  }
  // No gap: the locked state executed once per period (10 Hz) before, during and after the switch.
  for (std::size_t i = 1; i < Work::times.size(); ++i) {
    EXPECT_EQ(Work::times[i] - Work::times[i - 1], 100ms) << "execution " << i;
  }
  auto snap = exec->snapshot();
  exec->spin_once();
  const Snapshot s = snap.get();
  EXPECT_EQ(s.behavior_id, 2u);
  ASSERT_EQ(s.active.size(), 2u);
  EXPECT_EQ(s.active[1].path, "/work");
  EXPECT_TRUE(s.active[1].locked);
}

TEST_F(ExecutiveTest, TheVersionSwitchedAwayFromIsFreedOnTheWorkerThread) {
  Freed::freed_on.clear();
  auto worker = std::make_shared<std::thread::id>();
  exec->start(
      [worker] {
        *worker = std::this_thread::get_id();  // preparations run on the worker thread
        auto root = StateMachineBuilder()
                        .outcomes({"finished"})
                        .add<Work>("work", {}, {.transitions = {{"done", "later"}}})
                        .add<Freed>("later", {}, {.transitions = {{"done", "finished"}}})
                        .build();
        return Prepared{std::make_unique<Behavior>(std::move(root)), "patrol", 1};
      },
      1);
  spin_until([&] { return has(Status::running); });
  exec->submit({.id = 2, .action = command::Lock{"/work"}});
  spin_until([&] { return out.events.of(EventKind::locked).size() == 1; });
  exec->switch_to(version(0, 2), 3);
  spin_until([&] { return has(Status::switched); });
  const auto freed = [&] {
    const std::lock_guard lock(Freed::mutex);
    return Freed::freed_on.size();
  };
  spin_until([&] { return freed() == 1; });
  // This thread is the tick thread (it calls spin_once): B's states are freed elsewhere.
  const std::lock_guard lock(Freed::mutex);
  EXPECT_NE(Freed::freed_on[0], std::this_thread::get_id());
  EXPECT_EQ(Freed::freed_on[0], *worker);
}

TEST_F(ExecutiveTest, SwitchWithoutLockIsRefusedAndBehaviorGoesOn) {
  exec->start(version(0, 1), 1);
  spin_until([&] { return has(Status::running); });
  exec->switch_to(version(3, 2), 4);
  spin_until([&] { return has(Status::error); });
  EXPECT_EQ(out.statuses.back().command, 4u);
  EXPECT_NE(out.statuses.back().detail.find("[lock]"), std::string::npos);
  const std::size_t before = Work::times.size();
  clock.advance(100ms);
  exec->spin_once();
  EXPECT_EQ(Work::times.size(), before + 1);
  EXPECT_EQ(out.statuses.back().behavior_id, 1u);
}

TEST_F(ExecutiveTest, HeartbeatOncePerSecondWithActiveStates) {
  exec->start(version(0, 77), 1);
  spin_until([&] { return has(Status::running); });
  out.beats.clear();
  for (int i = 0; i < 30; ++i) {
    clock.advance(100ms);
    exec->spin_once();
  }
  ASSERT_EQ(out.beats.size(), 3u);
  EXPECT_EQ(out.beats[0].behavior_id, 77u);
  EXPECT_TRUE(out.beats[0].running);
  EXPECT_EQ(out.beats[0].active, (std::vector<StateId>{state_id_of("/"), state_id_of("/work")}));
}

TEST_F(ExecutiveTest, LinkLossDropsAutonomyWhenConfigured) {
  exec = std::make_unique<Executive>(clock, engine::Options{.link_loss = {.timeout = 2s, .drop_to = Autonomy::low}});
  exec->add_listener(out);
  exec->start(version(0, 1), 1, Autonomy::full);
  spin_until([&] { return has(Status::running); });
  for (int i = 0; i < 25; ++i) {
    clock.advance(100ms);
    exec->spin_once();
  }
  const auto changes = out.events.of(EventKind::autonomy_changed);
  ASSERT_EQ(changes.size(), 1u);
  bool logged = false;
  for (const auto& e : out.events.of(EventKind::log)) logged |= e.message.find("dropped to 'low'") != std::string::npos;
  EXPECT_TRUE(logged);
}

TEST_F(ExecutiveTest, LinkLossKeepsLevelByDefault) {
  exec->start(version(0, 1), 1, Autonomy::high);
  spin_until([&] { return has(Status::running); });
  for (int i = 0; i < 60; ++i) {
    clock.advance(100ms);
    exec->spin_once();
  }
  EXPECT_TRUE(out.events.of(EventKind::autonomy_changed).empty());
  bool logged = false;
  for (const auto& e : out.events.of(EventKind::log))
    logged |= e.message.find("keeping autonomy 'high'") != std::string::npos;
  EXPECT_TRUE(logged);
}
