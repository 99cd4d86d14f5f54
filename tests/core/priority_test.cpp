// Priority (DESIGN.md section 3): while a priority container is active, the other branches of
// every enclosing concurrency container are paused (on_pause / on_resume, not ticked).
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

using Lines = std::vector<std::string>;

std::unique_ptr<StateMachine> priority_of(Harness& h, std::string label, std::vector<std::string> script) {
  return StateMachineBuilder()
      .priority()
      .outcomes({"out"})
      .add("crit", h.scripted(std::move(label), {"done"}, std::move(script)), {}, {.transitions = {{"done", "out"}}})
      .build();
}

/// root: c = concurrency(watch, branch = s1 -> urgent(priority: crit) -> s2 -> done)
std::unique_ptr<StateMachine> watched(Harness& h) {
  auto branch = StateMachineBuilder()
                    .outcomes({"done"})
                    .add("s1", h.scripted("S1", {"go"}, {"", "go"}), {}, {.transitions = {{"go", "urgent"}}})
                    .add("urgent", priority_of(h, "K", {"", "", "done"}), {.transitions = {{"out", "s2"}}})
                    .add("s2", h.scripted("S2", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "done"}}})
                    .build();
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("watch", h.scripted("W", {"ok"}, {""}))
               .add("branch", std::move(branch))
               .condition("done", {{"branch", "done"}})
               .build();
  return StateMachineBuilder()
      .outcomes({"finished"})
      .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
      .build();
}

}  // namespace

TEST(Priority, PausesTheOtherBranchesOfTheEnclosingConcurrencyWhileActive) {
  Harness h;
  h.start(watched(h));
  EXPECT_EQ(h.ticks(7), BehaviorStatus::finished);
  EXPECT_EQ(*h.log, (CallLog{
                        "on_start W", "on_start S1", "on_start K",  "on_start S2",  // start
                        "on_enter W", "execute W",   "on_enter S1", "execute S1",   // tick 1
                        "execute W",  "execute S1",  "on_exit S1",                  // tick 2
                        "execute W",  "on_pause W",  "on_enter K",  "execute K",    // tick 3: urgent entered
                        "execute K",                                                // tick 4: watch not ticked
                        "execute K",  "on_exit K",   "on_resume W",                 // tick 5: urgent left
                        "execute W",  "on_enter S2", "execute S2",                  // tick 6
                        "execute W",  "execute S2",  "on_exit S2",  "on_exit W",    // tick 7
                        "on_stop W",  "on_stop S1",  "on_stop K",   "on_stop S2",
                    }));
}

TEST(Priority, ThePausedBranchIsReportedPausedAndNothingIsDueForIt) {
  Harness h;
  h.start(watched(h));
  h.ticks(3);
  EXPECT_TRUE(h.node("/c/watch").paused());
  EXPECT_FALSE(h.node("/c/branch").paused());
  EXPECT_FALSE(h.node("/c/branch/urgent/crit").paused());
  EXPECT_FALSE(h.behavior->paused());  // the behavior itself is not paused
  EXPECT_EQ(h.node("/c/branch/urgent").kind(), NodeKind::priority);
  EXPECT_EQ(to_string(NodeKind::priority), "priority");
  h.ticks(2);
  EXPECT_FALSE(h.node("/c/watch").paused());
}

TEST(Priority, ABranchNotYetEnteredWaitsWithoutPauseOrResume) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("urgent", priority_of(h, "K", {"", "done"}))
               .add("later", h.scripted("L", {"ok"}, {"", "ok"}))
               .condition("done", {{"urgent", "out"}, {"later", "ok"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.ticks(3), BehaviorStatus::finished);
  EXPECT_EQ(*h.log, (CallLog{"on_start K", "on_start L", "on_enter K", "execute K", "execute K", "on_exit K",
                             "on_enter L", "execute L", "execute L", "on_exit L", "on_stop K", "on_stop L"}));
}

TEST(Priority, PausesTheBranchesOfEveryEnclosingConcurrency) {
  Harness h;
  auto inner = ConcurrencyBuilder()
                   .outcomes({"in_done"})
                   .add("b", h.scripted("B", {"ok"}, {""}))
                   .add("urgent", priority_of(h, "K", {"", "done"}))
                   .condition("in_done", {{"urgent", "out"}})
                   .build();
  auto outer = ConcurrencyBuilder()
                   .outcomes({"done"})
                   .add("a", h.scripted("A", {"ok"}, {""}))
                   .add("inner", std::move(inner))
                   .condition("done", {{"inner", "in_done"}})
                   .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(outer), {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  EXPECT_TRUE(h.node("/c/a").paused());
  EXPECT_TRUE(h.node("/c/inner/b").paused());
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(*h.log, (CallLog{"on_start A", "on_start B", "on_start K",                  // start
                             "on_enter A", "execute A",  "on_enter B",  "execute B",    // tick 1
                             "on_pause B", "on_pause A", "on_enter K",  "execute K",    // urgent entered
                             "execute K",  "on_exit K",  "on_resume B", "on_resume A",  // tick 2
                             "on_exit B",  "on_exit A",  "on_stop A",   "on_stop B",   "on_stop K"}));
}

TEST(Priority, OutsideAnyConcurrencyItIsAPlainStateMachine) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("urgent", priority_of(h, "K", {"", "done"}), {.transitions = {{"out", "finished"}}})
              .build());
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(*h.log, (CallLog{"on_start K", "on_enter K", "execute K", "execute K", "on_exit K", "on_stop K"}));
}

TEST(Priority, ABehaviorPauseOverlappingAPriorityPausesAndResumesEachStateOnce) {
  Harness h;
  h.start(watched(h));
  h.ticks(3);  // urgent is active, watch is paused by it
  const std::size_t c = h.log->size();
  h.send(command::Pause{});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_pause K"}));  // watch is paused already
  h.send(command::Resume{});
  h.tick();
  // K resumes and goes on; watch stays paused while urgent is active.
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_pause K", "on_resume K", "execute K"}));
  EXPECT_TRUE(h.node("/c/watch").paused());
  h.tick();
  EXPECT_EQ(since(*h.log, c),
            (CallLog{"on_pause K", "on_resume K", "execute K", "execute K", "on_exit K", "on_resume W"}));
}

TEST(Priority, APreemptEndsEverythingWhileABranchIsPaused) {
  Harness h;
  h.start(watched(h));
  h.ticks(3);
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop W", "on_stop S1", "on_stop K", "on_stop S2"}));
}
