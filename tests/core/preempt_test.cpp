// Preempt (DESIGN.md section 3): every active state ends with the reserved outcome `preempted`,
// which bubbles to the top. Design decision, like FlexBE: no on_exit, but every state gets on_stop.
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
      .add("b", h.scripted("B", {"done"}, {""}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

}  // namespace

TEST(Preempt, TheActiveStateEndsWithoutOnExitAndEveryStateIsStopped) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  const CommandId id = h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop A", "on_stop B"}));  // not executed, not exited
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback preempt #1 accepted", "preempted"}));
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::preempted);
  EXPECT_EQ(h.behavior->outcome(), "");
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(count(*h.log, "on_stop A"), 1u);
}

TEST(Preempt, BubblesUpThroughNestedStateMachinesAndConcurrency) {
  Harness h;
  auto conc = ConcurrencyBuilder()
                  .outcomes({"done"})
                  .add("p", h.scripted("P", {"ok"}, {"ok"}))
                  .add("q", h.scripted("Q", {"ok"}, {""}))
                  .add("r", h.scripted("R", {"ok"}, {""}))
                  .condition("done", {{"p", "ok"}, {"q", "ok"}, {"r", "ok"}})
                  .build();
  auto sub =
      StateMachineBuilder().outcomes({"out"}).add("c", std::move(conc), {.transitions = {{"done", "out"}}}).build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback preempt #1 accepted", "preempted"}));
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop P", "on_stop Q", "on_stop R"}));
  EXPECT_TRUE(h.rec.of(EventKind::behavior_finished).empty());
}

TEST(Preempt, ALockDoesNotStopIt) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.tick();
  h.send(command::Lock{"/sub"});
  h.send(command::Lock{"/sub/x"});
  h.ticks(2);
  ASSERT_TRUE(h.node("/sub/x").held());
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(count(*h.log, "on_exit X"), 0u);
  EXPECT_EQ(count(*h.log, "on_stop X"), 1u);
}

TEST(Preempt, WorksWhilePausedAndResumesNobody) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Pause{});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop A", "on_stop B"}));
}

TEST(Preempt, AStateActivatedButNotEnteredIsEnteredBeforeThePreempt) {
  // The order within a tick is enter -> preempt: a state activated by the last transition gets its
  // on_enter before it ends with `preempted`, exactly like FlexBE.
  Harness h;
  h.start(chain(h, {"done"}));
  h.tick();
  ASSERT_FALSE(h.node("/b").entered());
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_enter B", "on_stop A", "on_stop B"}));
}

TEST(Preempt, APausedStateNotYetEnteredIsNotEnteredJustToBePreempted) {
  // Paused states are not ticked until resume; preempt ends them as they are.
  Harness h;
  h.start(chain(h, {"done"}));
  h.tick();
  h.send(command::Pause{});
  h.tick();
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop A", "on_stop B"}));
  EXPECT_TRUE(h.rec.lines_of({EventKind::entered}, 0) == (Lines{"entered /", "entered /a"}));
}

TEST(Preempt, APendingRequestEndsWithTheBehavior) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback preempt #1 accepted", "preempted"}));
}

TEST(Preempt, IsAppliedAtTheNextTickEvenWhenNoStateIsDue) {
  Harness h;
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("slow", h.scripted("S", {"done"}, {""}), {}, {.transitions = {{"done", "finished"}}, .rate_hz = 0.1})
          .build();
  h.start(std::move(root));
  h.tick();
  EXPECT_EQ(h.behavior->next_due(), 10s);
  h.send(command::Preempt{});
  EXPECT_EQ(h.behavior->next_due(), 0ms);  // a queued command is due at once (the last tick's time)
  EXPECT_EQ(run_sim(*h.behavior, h.clock), BehaviorStatus::preempted);
  EXPECT_EQ(h.clock.now(), 100ms);
}

TEST(Preempt, AStateCannotProducePreemptedByItself) {
  Harness h;
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("a",
               h.probe("A", Scripted::spec_with({"done"}), {.execute = [](Context&) { return Outcome::preempted(); }}),
               {}, {.transitions = {{"done", "finished"}}})
          .build();
  h.start(std::move(root));
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure(), "/a: execute returned 'preempted', which only a preempt command may produce");
}

TEST(Preempt, PreemptedIsReservedAndCannotBeForced) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId id = h.send(command::Force{.outcome = "preempted", .path = ""});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: '/a' has no outcome 'preempted' (its outcomes: done)");
  EXPECT_TRUE(h.behavior->running());
}

TEST(Preempt, EveryLevelReturnsTheReservedOutcomeAndNoTransitionIsFollowed) {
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
  TickContext tc{*h.behavior, h.clock.now(), true};
  const Outcome inner = h.node("/sub").tick(tc);
  EXPECT_TRUE(inner.is_preempted());
  EXPECT_EQ(inner.wire_index(), -1);
  const Outcome top = h.behavior->root().tick(tc);
  EXPECT_TRUE(top.is_preempted());
  // nothing was exited and no transition was followed: the path is still where it was
  EXPECT_EQ(static_cast<StateMachine&>(h.behavior->root()).active_child(), &h.node("/sub"));
  EXPECT_TRUE(h.node("/sub/x").active());
  EXPECT_EQ(count(*h.log, "on_exit X"), 0u);
  EXPECT_TRUE(h.rec.of(EventKind::exited).empty());
}
