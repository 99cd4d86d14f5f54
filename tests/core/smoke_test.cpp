// The smallest behavior: two states in a chain, each ending at once.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(Smoke, ChainOfTwoStatesFinishesWithItsOutcome) {
  auto log = std::make_shared<CallLog>();
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("a", Scripted::implementation("A", {"done"}, log, {"done"}), {}, {.transitions = {{"done", "b"}}})
          .add("b", Scripted::implementation("B", {"done"}, log, {"", "done"}), {},
               {.transitions = {{"done", "finished"}}})
          .build();
  Behavior b(std::move(root), {.name = "smoke"});
  Recorder rec;
  b.add_observer(rec);
  SimulatedClock clock;
  EXPECT_EQ(run_sim(b, clock), BehaviorStatus::finished);
  EXPECT_EQ(b.outcome(), "finished");
  const std::vector<std::string> expected{"entered /",  "entered /a",     "exited /a done",
                                          "entered /b", "exited /b done", "exited / finished"};
  EXPECT_EQ(rec.trace(), expected);
  // b waits one period (10 Hz) after its first execute returned nothing.
  EXPECT_EQ(clock.now(), std::chrono::milliseconds(100));
}
