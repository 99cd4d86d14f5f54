// Per-state tick rate (default 10 Hz) and the run loop, which sleeps until the next state is due
// on an injected clock. Simulated time only: a ten-minute mission runs in milliseconds.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;
using namespace std::chrono_literals;

namespace {

/// A clock that records every sleep of the run loop.
class CountingClock final : public Clock {
public:
  [[nodiscard]] Time now() const override { return now_; }
  void sleep_until(Time t) override {
    sleeps.push_back(t);
    if (t > now_) now_ = t;
  }
  std::vector<Time> sleeps;

private:
  Time now_{};
};

/// Logs the simulated time of each of its executions; ends when `until` has passed.
Hooks timed(std::shared_ptr<std::vector<Time>> times, Time until = Time::max()) {
  return {.execute = [times, until](Context& ctx) {
    times->push_back(ctx.now());
    return ctx.now() >= until ? ctx.outcome("done") : Outcome::none();
  }};
}

std::unique_ptr<StateMachine> one(Harness& h, Hooks hooks, double rate_hz) {
  Options o{.transitions = {{"done", "finished"}}};
  o.rate_hz = rate_hz;
  return StateMachineBuilder()
      .outcomes({"finished"})
      .add("s", h.probe("S", Scripted::spec_with({"done"}), std::move(hooks)), {}, o)
      .build();
}

}  // namespace

TEST(TickRate, PeriodsFromRates) {
  EXPECT_EQ(period_of(10.0), 100ms);
  EXPECT_EQ(period_of(1.0), 1s);
  EXPECT_EQ(period_of(0.5), 2s);
  EXPECT_EQ(period_of(0.0), Duration::zero());
  EXPECT_EQ(period_of(-3.0), Duration::zero());
}

TEST(TickRate, TheDefaultRateIsTenHertz) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("s", h.probe("S", Scripted::spec_with({"done"}), timed(times)), {},
                   {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.node("/s").period(), 100ms);
  EXPECT_EQ(run(*h.behavior, h.clock, 1s), BehaviorStatus::running);
  EXPECT_EQ(times->size(), 11u);  // 0, 100 ms, ..., 1 s
  for (std::size_t i = 0; i < times->size(); ++i) EXPECT_EQ((*times)[i], static_cast<int>(i) * 100ms);
}

TEST(TickRate, AOneHertzStateIsExecutedOncePerSimulatedSecond) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(one(h, timed(times), 1.0));
  EXPECT_EQ(run(*h.behavior, h.clock, 10s), BehaviorStatus::running);
  EXPECT_EQ(*times, (std::vector<Time>{0s, 1s, 2s, 3s, 4s, 5s, 6s, 7s, 8s, 9s, 10s}));
  EXPECT_EQ(h.clock.now(), 10s);
}

TEST(TickRate, TheRunLoopSleepsExactlyUntilTheNextStateIsDue) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(one(h, timed(times, 3s), 1.0));
  CountingClock clock;
  EXPECT_EQ(run(*h.behavior, clock), BehaviorStatus::finished);
  EXPECT_EQ(clock.sleeps, (std::vector<Time>{1s, 2s, 3s}));
  EXPECT_EQ(*times, (std::vector<Time>{0s, 1s, 2s, 3s}));
}

TEST(TickRate, ATenMinuteSimulatedRunFinishesAtOnce) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(one(h, timed(times, 600s), 10.0));
  EXPECT_EQ(run(*h.behavior, h.clock), BehaviorStatus::finished);
  EXPECT_EQ(h.clock.now(), 600s);
  EXPECT_EQ(times->size(), 6001u);
  EXPECT_EQ(times->back(), 600s);
}

TEST(TickRate, AStateTickedLateDoesNotBurstToCatchUp) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(one(h, timed(times), 10.0));
  h.behavior->tick(0ms);
  h.behavior->tick(1000ms);  // the executor fell behind by nine periods
  h.behavior->tick(1050ms);  // not due yet
  h.behavior->tick(1100ms);
  EXPECT_EQ(*times, (std::vector<Time>{0ms, 1000ms, 1100ms}));
  EXPECT_EQ(h.behavior->next_due(), 1200ms);
}

TEST(TickRate, AStateIsNotExecutedBeforeItIsDue) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(one(h, timed(times), 2.0));
  for (int ms = 0; ms <= 1000; ms += 50) h.behavior->tick(Time(std::chrono::milliseconds(ms)));
  EXPECT_EQ(*times, (std::vector<Time>{0ms, 500ms, 1000ms}));
}

TEST(TickRate, NextDueIsTheEarliestActiveStateAndMaxWhenNothingIsScheduled) {
  Harness h;
  auto slow = std::make_shared<std::vector<Time>>();
  auto fast = std::make_shared<std::vector<Time>>();
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("slow", h.probe("Slow", Scripted::spec_with({"done"}), timed(slow)), {}, {.rate_hz = 1})
               .add("fast", h.probe("Fast", Scripted::spec_with({"done"}), timed(fast, 300ms)), {}, {.rate_hz = 4})
               .condition("done", {{"slow", "done"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.behavior->next_due(), 0ms);  // the root wants its first tick at start
  h.behavior->tick(0ms);
  EXPECT_EQ(h.behavior->next_due(), 250ms);
  h.behavior->tick(250ms);
  h.behavior->tick(500ms);  // fast finishes at 500 ms: only slow is left
  EXPECT_EQ(h.behavior->next_due(), 1s);
  EXPECT_EQ(*fast, (std::vector<Time>{0ms, 250ms, 500ms}));
}

TEST(TickRate, WhileWaitingForTheOperatorTheRunLoopEndsAtItsLimitAndAnotherRunGoesOn) {
  Harness h;
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", h.scripted("A", {"done"}, {"done"}), {},
                       {.transitions = {{"done", "finished"}}, .autonomy = {{"done", Autonomy::full}}})
                  .build();
  h.start(std::move(root));
  CountingClock clock;
  // A blocked state is still polled at its rate, so only a limit ends this run.
  EXPECT_EQ(run(*h.behavior, clock, 1s), BehaviorStatus::running);
  EXPECT_EQ(clock.now(), 1s);
  EXPECT_EQ(count(*h.log, "execute A"), 11u);
  h.behavior->submit({1, command::Confirm{}});
  EXPECT_EQ(run(*h.behavior, clock, 5s), BehaviorStatus::finished);
  EXPECT_EQ(clock.now(), 1s);  // the confirmation is applied at once
}

TEST(TickRate, TheLimitStopsTheRunLoop) {
  Harness h;
  auto times = std::make_shared<std::vector<Time>>();
  h.start(one(h, timed(times), 1.0));
  CountingClock clock;
  EXPECT_EQ(run(*h.behavior, clock, 2500ms), BehaviorStatus::running);
  EXPECT_EQ(clock.sleeps, (std::vector<Time>{1s, 2s, 2500ms}));  // the next tick (3 s) is past the limit
  EXPECT_EQ(run(*h.behavior, clock, 3s), BehaviorStatus::running);
  EXPECT_EQ(*times, (std::vector<Time>{0s, 1s, 2s, 3s}));
}

TEST(TickRate, TheRunLoopStartsABehaviorThatIsNotStarted) {
  auto log = std::make_shared<CallLog>();
  Behavior b(StateMachineBuilder()
                 .outcomes({"finished"})
                 .add("a", Scripted::implementation("A", {"done"}, log, {"", "", "done"}), {},
                      {.transitions = {{"done", "finished"}}})
                 .build());
  SimulatedClock clock(5s);
  EXPECT_EQ(run(b, clock), BehaviorStatus::finished);
  EXPECT_EQ(clock.now(), 5s + 200ms);
  EXPECT_EQ(log->front(), "on_start A");
}

TEST(TickRate, SimulatedTimeOnlyMovesWhenSomeoneSleepsOrAdvancesIt) {
  SimulatedClock clock(1s);
  EXPECT_EQ(clock.now(), 1s);
  clock.sleep_until(500ms);  // the past: returns at once
  EXPECT_EQ(clock.now(), 1s);
  clock.sleep_until(3s);
  EXPECT_EQ(clock.now(), 3s);
  clock.advance(250ms);
  EXPECT_EQ(clock.now(), 3250ms);
}
