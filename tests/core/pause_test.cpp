// Pause (DESIGN.md section 3): the active states get on_pause once and are not ticked until
// resume (on_resume); commands given meanwhile take effect after resume.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;
using namespace std::chrono_literals;

namespace {

using Lines = std::vector<std::string>;

std::unique_ptr<StateMachine> chain(Harness& h, std::vector<std::string> script_a,
                                    std::vector<std::pair<std::string, Autonomy>> autonomy = {}) {
  return StateMachineBuilder()
      .outcomes({"finished"})
      .add("a", h.scripted("A", {"done"}, std::move(script_a)), {},
           {.transitions = {{"done", "b"}}, .autonomy = std::move(autonomy)})
      .add("b", h.scripted("B", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

}  // namespace

TEST(Pause, ActiveStatesArePausedOnceAndNotTickedUntilResume) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  const CommandId pause = h.send(command::Pause{});
  h.ticks(4);
  EXPECT_TRUE(h.behavior->paused());
  EXPECT_TRUE(h.node("/a").paused());
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_pause A"}));
  const CommandId resume = h.send(command::Resume{});
  h.tick();
  EXPECT_FALSE(h.behavior->paused());
  EXPECT_FALSE(h.node("/a").paused());
  // resume comes first in the tick, then the state is executed again in the same tick
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_pause A", "on_resume A", "execute A"}));
  EXPECT_EQ(h.rec.lines(m), (Lines{"paused", "feedback pause #1 accepted", "resumed", "feedback resume #2 accepted"}));
  EXPECT_EQ(h.feedback(pause), "accepted");
  EXPECT_EQ(h.feedback(resume), "accepted");
}

TEST(Pause, NothingIsScheduledWhilePausedSoTheRunLoopStops) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Pause{});
  h.tick();
  EXPECT_EQ(h.behavior->next_due(), Time::max());
  const std::size_t c = h.log->size();
  EXPECT_EQ(run_sim(*h.behavior, h.clock, 30s), BehaviorStatus::running);
  EXPECT_EQ(h.clock.now(), 200ms + 30s);  // slept to the limit: only the operator can go on
  EXPECT_EQ(since(*h.log, c), CallLog{});
}

TEST(Pause, AStateNotYetEnteredIsNeitherPausedNorResumed) {
  Harness h;
  h.start(chain(h, {"done"}));
  h.tick();  // a leaves; b is active but not entered
  const std::size_t c = h.log->size();
  h.send(command::Pause{});
  h.ticks(2);
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_enter B", "execute B"}));
}

TEST(Pause, EveryRunningChildOfAConcurrencyIsPausedAndResumed) {
  Harness h;
  auto conc = ConcurrencyBuilder()
                  .outcomes({"done"})
                  .add("p", h.scripted("P", {"ok"}, {"ok"}))
                  .add("q", h.scripted("Q", {"ok"}, {""}))
                  .add("r", h.scripted("R", {"ok"}, {""}))
                  .condition("done", {{"p", "ok"}, {"q", "ok"}, {"r", "ok"}})
                  .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(conc), {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();  // p finishes at once
  const std::size_t c = h.log->size();
  h.send(command::Pause{});
  h.ticks(2);
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(since(*h.log, c),
            (CallLog{"on_pause Q", "on_pause R", "on_resume Q", "on_resume R", "execute Q", "execute R"}));
}

TEST(Pause, PausingTwiceOrResumingWhatRunsIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId resume = h.send(command::Resume{});
  const CommandId pause = h.send(command::Pause{});
  const CommandId again = h.send(command::Pause{});
  h.tick();
  EXPECT_EQ(h.feedback(resume), "refused: the behavior is not paused");
  EXPECT_EQ(h.feedback(pause), "accepted");
  EXPECT_EQ(h.feedback(again), "refused: the behavior is already paused");
  EXPECT_EQ(count(*h.log, "on_pause A"), 1u);
  EXPECT_EQ(h.rec.of(EventKind::paused).size(), 1u);
  EXPECT_TRUE(h.rec.of(EventKind::resumed).empty());
}

TEST(Pause, AForcedOutcomeGivenWhilePausedIsTakenAfterResume) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Pause{});
  h.tick();
  const CommandId force = h.send(command::Force{.outcome = "done", .path = "/a"});
  h.ticks(3);
  EXPECT_EQ(h.feedback(force), "accepted");
  EXPECT_TRUE(h.node("/a").active());
  const std::size_t c = h.log->size();
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_resume A", "on_exit A"}));
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
}

TEST(Pause, ARepeatGivenWhilePausedHappensAfterResume) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Pause{});
  h.send(command::Repeat{""});
  h.ticks(2);
  const std::size_t c = h.log->size();
  h.send(command::Resume{});
  h.ticks(2);
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_resume A", "execute A", "on_exit A", "on_enter A", "execute A"}));
}

TEST(Pause, APendingRequestSurvivesAPauseAndCanBeConfirmedMeanwhile) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  ASSERT_TRUE(h.node("/a").requested());
  h.send(command::Pause{});
  h.tick();
  EXPECT_TRUE(h.node("/a").requested());
  const CommandId confirm = h.send(command::Confirm{});
  h.ticks(2);
  EXPECT_EQ(h.feedback(confirm), "accepted");
  EXPECT_TRUE(h.node("/a").active());  // still paused
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
  EXPECT_EQ(count(*h.log, "execute A"), 1u);
  EXPECT_TRUE(h.rec.of(EventKind::request_withdrawn).empty());
}

TEST(Pause, ANestedStateIsPausedThroughItsContainers) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {""}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.tick();
  h.send(command::Pause{});
  h.tick();
  EXPECT_TRUE(h.node("/").paused());
  EXPECT_TRUE(h.node("/sub").paused());
  EXPECT_TRUE(h.node("/sub/x").paused());
  EXPECT_EQ(count(*h.log, "on_pause X"), 1u);
  h.send(command::Resume{});
  h.tick();
  EXPECT_FALSE(h.node("/sub/x").paused());
  EXPECT_EQ(count(*h.log, "on_resume X"), 1u);
  EXPECT_EQ(count(*h.log, "execute X"), 2u);
}
