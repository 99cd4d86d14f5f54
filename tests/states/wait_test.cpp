// Wait: time on the behavior's clock, pause not counted.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;
using namespace std::chrono_literals;

TEST(Wait, FinishesOnTheFirstTickAfterItsTime) {
  Single s("Wait", {{"seconds", 2.5}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "done");
  EXPECT_EQ(s.clock.now(), 2500ms);  // ticks at 10 Hz from 0: 2.5 s is a tick
}

TEST(Wait, IsNotDoneBeforeItsTime) {
  Single s("Wait", {{"seconds", 3}});
  EXPECT_EQ(s.run_for(2900ms), BehaviorStatus::running);
  EXPECT_EQ(s.run_for(200ms), BehaviorStatus::finished);
  EXPECT_EQ(s.clock.now(), 3000ms);
}

TEST(Wait, RateSetsThePrecision) {
  Single s("Wait", {{"seconds", 0.25}}, {}, {.rate_hz = 2});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.clock.now(), 500ms);
}

TEST(Wait, ZeroSecondsFinishesAtOnce) {
  Single s("Wait", {{"seconds", 0}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.clock.now(), 0ms);
}

TEST(Wait, DefaultIsOneSecond) {
  Single s("Wait", {});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.clock.now(), 1000ms);
}

TEST(Wait, TimePausedDoesNotCount) {
  Single s("Wait", {{"seconds", 2}});
  EXPECT_EQ(s.run_for(1000ms), BehaviorStatus::running);  // waited 1 s (entered at 0)
  s.submit(command::Pause{});
  (void)s.behavior->tick(s.clock.now());
  s.clock.advance(5s);  // paused for 5 s
  s.submit(command::Resume{});
  EXPECT_EQ(s.run_for(900ms), BehaviorStatus::running);
  EXPECT_EQ(s.run_for(200ms), BehaviorStatus::finished);
  EXPECT_EQ(s.clock.now(), 7000ms);  // 2 s of waiting plus the 5 s pause
}

TEST(Wait, NegativeTimeIsRefused) {
  EXPECT_THROW(Single("Wait", {{"seconds", -1}}), LogicError);
}
