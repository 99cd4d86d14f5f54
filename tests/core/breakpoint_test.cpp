// Breakpoints (DESIGN.md section 3): a state with a breakpoint has every outcome wait for the
// operator's confirmation, whatever the autonomy level; forced outcomes pass.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

using Lines = std::vector<std::string>;
const std::vector<EventKind> flow{EventKind::outcome_requested, EventKind::request_withdrawn, EventKind::exited};

std::unique_ptr<StateMachine> chain(Harness& h, std::vector<std::string> script_a) {
  return StateMachineBuilder()
      .outcomes({"finished", "failed"})
      .add("a", h.scripted("A", {"done", "fail"}, std::move(script_a)), {},
           {.transitions = {{"done", "b"}, {"fail", "failed"}}})
      .add("b", h.scripted("B", {"done"}, {"done"}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

}  // namespace

TEST(Breakpoint, EveryOutcomeOfTheStateWaitsEvenAtFullAutonomy) {
  for (const std::string outcome : {"done", "fail"}) {
    Harness h;
    h.start(chain(h, {outcome}), {.autonomy = Autonomy::full, .breakpoints = {"/a"}});
    EXPECT_TRUE(h.node("/a").breakpoint());
    EXPECT_FALSE(h.node("/b").breakpoint());
    h.ticks(3);
    EXPECT_TRUE(h.behavior->running());
    EXPECT_EQ(h.rec.lines_of(flow), (Lines{"requested /a " + outcome}));
    h.send(command::Confirm{});
    h.tick();
    const Lines lines = h.rec.lines_of(flow);
    ASSERT_GE(lines.size(), 2u);
    EXPECT_EQ(Lines(lines.begin(), lines.begin() + 2), (Lines{"requested /a " + outcome, "exited /a " + outcome}));
  }
}

TEST(Breakpoint, AForcedOutcomePassesABreakpoint) {
  Harness h;
  h.start(chain(h, {""}), {.breakpoints = {"/a"}});
  h.tick();
  h.send(command::Force{.outcome = "done", .path = "/a"});
  h.ticks(2);
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::finished);
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
}

TEST(Breakpoint, CanBeSetAndClearedWhileTheBehaviorRuns) {
  Harness h;
  h.start(chain(h, {"", "done"}));
  h.tick();
  const CommandId set = h.send(command::SetBreakpoint{.path = "/a", .enabled = true});
  h.ticks(2);
  EXPECT_EQ(h.feedback(set), "accepted");
  EXPECT_EQ(h.rec.feedback_of(set)[0].message, "/a");
  EXPECT_EQ(h.rec.lines_of(flow), (Lines{"requested /a done"}));
  const CommandId clear = h.send(command::SetBreakpoint{.path = "/a", .enabled = false});
  h.tick();  // cleared: the next result passes the gate on its own
  EXPECT_EQ(h.feedback(clear), "accepted");
  EXPECT_FALSE(h.node("/a").breakpoint());
  EXPECT_EQ(h.rec.lines_of(flow), (Lines{"requested /a done", "exited /a done"}));
}

TEST(Breakpoint, AStateNotActiveYetMayGetABreakpoint) {
  Harness h;
  h.start(chain(h, {"done"}));
  h.send(command::SetBreakpoint{.path = "/b", .enabled = true});
  h.ticks(3);
  EXPECT_EQ(h.rec.lines_of(flow), (Lines{"exited /a done", "requested /b done"}));
}

TEST(Breakpoint, OnAContainerItsOutcomeWaits) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {"done"}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build(),
          {.breakpoints = {"/sub"}});
  h.ticks(2);
  EXPECT_EQ(h.rec.lines_of(flow), (Lines{"exited /sub/x done", "requested /sub out"}));
  h.send(command::Confirm{.path = "/sub", .outcome = "out"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
}
