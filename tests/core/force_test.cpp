// Forced outcomes (DESIGN.md section 3, paper V.A): the operator may trigger any outcome of an
// active state at any time; it replaces execute and bypasses the autonomy gate. Forcing an outcome
// of a container leaves its active children and takes the container's outcome.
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
      .outcomes({"finished", "failed"})
      .add("a", h.scripted("A", {"done", "fail"}, std::move(script_a)), {},
           {.transitions = {{"done", "b"}, {"fail", "failed"}}, .autonomy = std::move(autonomy)})
      .add("b", h.scripted("B", {"done"}, {"done"}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

std::unique_ptr<Concurrency> pair_of(Harness& h) {
  return ConcurrencyBuilder()
      .outcomes({"both", "p_only"})
      .add("p", h.scripted("P", {"ok", "bad"}, {""}))
      .add("q", h.scripted("Q", {"ok"}, {""}))
      .condition("both", {{"p", "ok"}, {"q", "ok"}})
      .condition("p_only", {{"p", "bad"}})
      .build();
}

}  // namespace

TEST(Force, TheForcedOutcomeReplacesExecuteAndItsTransitionIsFollowed) {
  Harness h;
  h.start(chain(h, {""}, {{"fail", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  const CommandId id = h.send(command::Force{.outcome = "fail", .path = "/a"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.rec.feedback_of(id)[0].message, "/a");
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_exit A", "on_stop A", "on_stop B"}));
  EXPECT_EQ(h.rec.lines(m),
            (Lines{"feedback force #1 accepted", "exited /a fail", "exited / failed", "finished failed"}));
}

TEST(Force, TheDefaultTargetIsTheActiveState) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Force{.outcome = "done", .path = ""});
  h.tick();
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
  EXPECT_EQ(h.active(), (Lines{"/b"}));
}

TEST(Force, AStateNotYetEnteredIsEnteredThenLeavesWithTheForcedOutcome) {
  Harness h;
  h.start(chain(h, {""}));
  const std::size_t c = h.log->size();
  h.send(command::Force{.outcome = "finished", .path = "/"});  // the root: nothing else is active yet
  h.send(command::Force{.outcome = "fail", .path = "/nowhere"});
  h.tick();
  EXPECT_EQ(h.feedback(2), "refused: there is no state at '/nowhere'");
  // enter -> forced outcome: the root enters (activating a) and leaves at once
  EXPECT_EQ(h.behavior->status(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "finished");
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop A", "on_stop B"}));
  EXPECT_EQ(h.rec.trace(), (Lines{"entered /", "exited / finished"}));
}

TEST(Force, ForcingAContainerOutcomeLeavesItsActiveChildren) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out", "abort"})
                 .add("x", h.scripted("X", {"done"}, {""}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished", "aborted"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}, {"abort", "aborted"}}})
              .build());
  h.tick();
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  h.send(command::Force{.outcome = "abort", .path = "/sub"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "aborted");
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_exit X", "on_stop X"}));  // x is not executed again
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #1 accepted", "exited /sub/x", "exited /sub abort",
                                   "exited / aborted", "finished aborted"}));
}

TEST(Force, ForcingAConcurrencyOutcomeLeavesEveryRunningChild) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished", "partial"})
              .add("c", pair_of(h), {.transitions = {{"both", "finished"}, {"p_only", "partial"}}})
              .build());
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Force{.outcome = "both", .path = "/c"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #1 accepted", "exited /c/p", "exited /c/q", "exited /c both",
                                   "exited / finished", "finished finished"}));
}

TEST(Force, AForcedChildOfAConcurrencyCountsForItsConditions) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished", "partial"})
              .add("c", pair_of(h), {.transitions = {{"both", "finished"}, {"p_only", "partial"}}})
              .build());
  h.tick();
  h.send(command::Force{.outcome = "bad", .path = "/c/p"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "partial");
  EXPECT_EQ(count(*h.log, "execute P"), 1u);
  EXPECT_EQ(h.rec.lines_of({EventKind::exited}),
            (Lines{"exited /c/p bad", "exited /c/q", "exited /c p_only", "exited / partial"}));
}

TEST(Force, WithoutPathWhenSeveralStatesAreActiveIsRefused) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished", "partial"})
              .add("c", pair_of(h), {.transitions = {{"both", "finished"}, {"p_only", "partial"}}})
              .build());
  h.tick();
  const CommandId id = h.send(command::Force{.outcome = "ok", .path = ""});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: several states are active (/c/p, /c/q): name the one you mean");
  EXPECT_TRUE(h.behavior->running());
}

TEST(Force, AnUnknownOutcomeIsRefusedAndListsTheKnownOnes) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId id = h.send(command::Force{.outcome = "explode", .path = "/a"});
  h.ticks(2);
  EXPECT_EQ(h.feedback(id), "refused: '/a' has no outcome 'explode' (its outcomes: done, fail)");
  EXPECT_TRUE(h.node("/a").active());
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);
}

TEST(Force, AnInactiveStateCannotBeForced) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId id = h.send(command::Force{.outcome = "done", .path = "/b"});
  h.ticks(2);
  EXPECT_EQ(h.feedback(id), "refused: '/b' is not active");
  EXPECT_TRUE(h.node("/a").active());
}

TEST(Force, WakesASlowStateAtOnce) {
  Harness h;
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("slow", h.scripted("S", {"done"}, {""}), {}, {.transitions = {{"done", "finished"}}, .rate_hz = 1})
          .build();
  h.start(std::move(root));
  h.tick();
  h.send(command::Force{.outcome = "done", .path = "/slow"});
  EXPECT_EQ(run_sim(*h.behavior, h.clock), BehaviorStatus::finished);
  EXPECT_EQ(h.clock.now(), 100ms);  // not at the state's next period (1 s)
  EXPECT_EQ(count(*h.log, "execute S"), 1u);
}

TEST(Force, WhileARequestIsPendingTheRequestIsWithdrawnAndTheForcedOutcomeTaken) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Force{.outcome = "fail", .path = "/a"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "failed");
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #1 accepted", "withdrawn /a", "exited /a fail", "exited / failed",
                                   "finished failed"}));
}

TEST(Force, ForcingTheRequestedOutcomeIsLikeConfirmingIt) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Force{.outcome = "done", .path = "/a"});
  h.tick();
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #1 accepted", "exited /a done"}));
}

TEST(Force, TheLastForceBeforeATickWins) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId first = h.send(command::Force{.outcome = "done", .path = "/a"});
  const CommandId second = h.send(command::Force{.outcome = "fail", .path = "/a"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(first), "accepted");
  EXPECT_EQ(h.feedback(second), "accepted");
  EXPECT_EQ(h.behavior->outcome(), "failed");
}
