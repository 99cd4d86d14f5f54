// A state publishes telemetry through its context: observers get an event with the topic, the
// value and the state that published it. The core does no I/O: what reaches a link is the
// observers' business.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

class Reporter final : public State {
public:
  static StateSpec spec() { return {.description = "Publishes where it is, twice.", .outcomes = {"done"}}; }
  Outcome execute(Context& ctx) override {
    ctx.publish("robot/pose", Value{{"x", ++x_}});
    return x_ == 2 ? ctx.outcome("done") : Outcome::none();
  }

private:
  int x_ = 0;
};

}  // namespace

TEST(Telemetry, APublishedValueIsAnEventWithTopicValueAndState) {
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("report", implementation_of<Reporter>("Reporter"), {}, {.transitions = {{"done", "finished"}}})
                  .build();
  Behavior b(std::move(root));
  Recorder rec;
  b.add_observer(rec);
  SimulatedClock clock;
  EXPECT_EQ(run(b, clock), BehaviorStatus::finished);
  const auto t = rec.of(EventKind::telemetry);
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].message, "robot/pose");
  EXPECT_EQ(t[0].path, "/report");
  EXPECT_EQ(t[0].state, state_id_of("/report"));
  EXPECT_EQ(t[1].data, (Value{{"x", 2}}));
  EXPECT_EQ(t[1].time, std::chrono::milliseconds(100));
  EXPECT_EQ(describe(t[0]), "telemetry robot/pose {\"x\":1}");
}
