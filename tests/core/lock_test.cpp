// Lock (DESIGN.md section 3, paper VI.A): a locked state keeps executing, its outcome is held and
// it stays active; a locked container lets its children transition among themselves and holds an
// outcome that would leave it; unlock releases the held outcome through the autonomy gate.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

using Lines = std::vector<std::string>;

/// root: a -> b -> finished; a may also fail.
std::unique_ptr<StateMachine> chain(Harness& h, std::vector<std::string> script_a,
                                    std::vector<std::pair<std::string, Autonomy>> autonomy = {}) {
  return StateMachineBuilder()
      .outcomes({"finished", "failed"})
      .add("a", h.scripted("A", {"done", "fail"}, std::move(script_a)), {},
           {.transitions = {{"done", "b"}, {"fail", "failed"}}, .autonomy = std::move(autonomy)})
      .add("b", h.scripted("B", {"done"}, {"done"}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

/// root: sub(x -> y -> out) -> finished
std::unique_ptr<StateMachine> nested(Harness& h, std::vector<std::string> script_x = {"", "done"}) {
  auto sub = StateMachineBuilder()
                 .outcomes({"out", "other"})
                 .add("x", h.scripted("X", {"done"}, std::move(script_x)), {}, {.transitions = {{"done", "y"}}})
                 .add("y", h.scripted("Y", {"done"}, {"done"}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  return StateMachineBuilder()
      .outcomes({"finished", "stopped"})
      .add("sub", std::move(sub), {.transitions = {{"out", "finished"}, {"other", "stopped"}}})
      .build();
}

}  // namespace

TEST(Lock, ALockedStateKeepsExecutingAndItsOutcomeIsHeld) {
  Harness h;
  h.start(chain(h, {"", "", "done"}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const CommandId lock = h.send(command::Lock{""});
  h.ticks(2);  // still executing while locked; the second execute returns done
  EXPECT_EQ(h.feedback(lock), "accepted");
  EXPECT_EQ(h.rec.lines(m), (Lines{"locked /a", "feedback lock #1 accepted", "held /a done"}));
  EXPECT_TRUE(h.node("/a").locked());
  EXPECT_EQ(h.node("/a").held(), Outcome(0));
  EXPECT_EQ(h.active(), (Lines{"/a"}));  // it stays active
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);

  h.ticks(5);  // a held outcome is not executed again, and nothing is scheduled
  EXPECT_EQ(count(*h.log, "execute A"), 3u);
  EXPECT_EQ(h.behavior->next_due(), Time::max());

  const std::size_t n = h.rec.mark();
  const CommandId unlock = h.send(command::Unlock{""});
  h.tick();
  EXPECT_EQ(h.feedback(unlock), "accepted");
  EXPECT_EQ(h.rec.lines(n), (Lines{"unlocked /a", "feedback unlock #2 accepted", "exited /a done"}));
  EXPECT_FALSE(h.node("/a").locked());
  EXPECT_EQ(count(*h.log, "execute A"), 3u);  // the held outcome itself is released, not a new one
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
}

TEST(Lock, LockAndUnlockEventsNameTheState) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Lock{"/a"});
  h.send(command::Unlock{"/a"});
  h.tick();
  const auto locked = h.rec.of(EventKind::locked);
  const auto unlocked = h.rec.of(EventKind::unlocked);
  ASSERT_EQ(locked.size(), 1u);
  ASSERT_EQ(unlocked.size(), 1u);
  EXPECT_EQ(locked[0].path, "/a");
  EXPECT_EQ(locked[0].state, state_id_of("/a"));
  EXPECT_EQ(unlocked[0].path, "/a");
  EXPECT_EQ(h.rec.feedback_of(1)[0].message, "/a");  // accepted feedback names the locked state
}

TEST(Lock, UnlockReleasesTheHeldOutcomeThroughTheAutonomyGate) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.send(command::Lock{"/"});  // locked before anything ran: the root holds nothing yet
  h.tick();
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_requested}), (Lines{"requested /a done"}));
  h.send(command::Unlock{"/"});
  h.send(command::Lock{"/a"});
  h.tick();
  EXPECT_EQ(h.rec.lines_of({EventKind::request_withdrawn, EventKind::outcome_held}),
            (Lines{"withdrawn /a", "held /a done"}));
  const std::size_t m = h.rec.mark();
  h.send(command::Unlock{""});
  h.tick();  // released: the gate blocks it, so it becomes a request again
  EXPECT_EQ(h.rec.lines(m), (Lines{"unlocked /a", "feedback unlock #4 accepted", "requested /a done"}));
  h.tick();  // and the state is ticked again like any blocked state
  EXPECT_EQ(count(*h.log, "execute A"), 3u);
  h.send(command::Confirm{});
  h.tick();
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
}

TEST(Lock, AnUnlockedOutcomePassesAnOpenGateAtOnce) {
  Harness h;
  h.start(chain(h, {"", "done"}, {{"done", Autonomy::low}}), {.autonomy = Autonomy::high});
  h.tick();
  h.send(command::Lock{""});
  h.ticks(3);
  h.send(command::Unlock{""});
  h.tick();
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
}

TEST(Lock, AForcedOutcomeIsHeldTooAndBypassesTheGateOnUnlock) {
  Harness h;
  h.start(chain(h, {""}, {{"done", Autonomy::full}, {"fail", Autonomy::full}}));
  h.tick();
  h.send(command::Lock{""});
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Force{.outcome = "fail", .path = ""});
  h.ticks(2);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #2 accepted", "held /a fail"}));
  EXPECT_EQ(count(*h.log, "execute A"), 2u);  // the forced outcome replaced the execute of that tick
  h.send(command::Unlock{""});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "failed");
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
}

TEST(Lock, ForcingAnotherOutcomeWhileOneIsHeldReplacesIt) {
  Harness h;
  h.start(chain(h, {"", "done"}, {{"fail", Autonomy::full}}));
  h.tick();
  h.send(command::Lock{""});
  h.tick();  // done is held
  ASSERT_EQ(h.node("/a").held(), Outcome(0));
  const std::size_t m = h.rec.mark();
  const CommandId force = h.send(command::Force{.outcome = "fail", .path = "/a"});
  h.tick();
  EXPECT_EQ(h.feedback(force), "accepted");
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #2 accepted", "held /a fail"}));
  EXPECT_EQ(h.node("/a").held(), Outcome(1));
  h.send(command::Unlock{""});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "failed");  // the operator's choice, past the gate
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
}

TEST(Lock, ALockedContainerLetsItsChildrenTransitionAndHoldsItsOutcome) {
  Harness h;
  h.start(nested(h));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Lock{"/sub"});
  h.ticks(4);
  EXPECT_EQ(h.rec.lines(m), (Lines{"locked /sub", "feedback lock #1 accepted", "exited /sub/x done", "entered /sub/y",
                                   "exited /sub/y done", "held /sub out"}));
  EXPECT_EQ(h.active(), (Lines{"/sub"}));  // waiting on its held outcome, no child active
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.behavior->next_due(), Time::max());
  const std::size_t n = h.rec.mark();
  h.send(command::Unlock{"/sub"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines(n), (Lines{"unlocked /sub", "feedback unlock #2 accepted", "exited /sub out",
                                   "exited / finished", "finished finished"}));
}

TEST(Lock, TheDefaultTargetIsTheActiveLeaf) {
  Harness h;
  h.start(nested(h, {""}));
  h.tick();
  const CommandId id = h.send(command::Lock{""});
  h.tick();
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.rec.feedback_of(id)[0].message, "/sub/x");
  EXPECT_TRUE(h.node("/sub/x").locked());
  EXPECT_FALSE(h.node("/sub").locked());
  EXPECT_FALSE(h.node("/").locked());
}

TEST(Lock, LockingTheRootHoldsTheBehaviorsOutcome) {
  Harness h;
  h.start(chain(h, {"done"}));
  h.send(command::Lock{"/"});
  h.ticks(4);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_held}), (Lines{"held / finished"}));
  h.send(command::Unlock{""});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "finished");
}

TEST(Lock, LockOfAPathThatIsNotActiveIsRefusedAndChangesNothing) {
  Harness h;
  h.start(chain(h, {"", "done"}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const CommandId id = h.send(command::Lock{"/b"});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: '/b' is not active");
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback lock #1 refused: '/b' is not active", "exited /a done"}));
  EXPECT_FALSE(h.node("/b").locked());
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);  // b leaves as if nothing had been asked
  EXPECT_TRUE(h.rec.of(EventKind::outcome_held).empty());
  EXPECT_TRUE(h.rec.of(EventKind::locked).empty());
}

TEST(Lock, LockOfAnUnknownPathIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId id = h.send(command::Lock{"/nowhere"});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: there is no state at '/nowhere'");
  EXPECT_FALSE(h.node("/a").locked());
}

TEST(Lock, LockingTwiceIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  h.send(command::Lock{"/a"});
  const CommandId again = h.send(command::Lock{""});
  h.tick();
  EXPECT_EQ(h.feedback(again), "refused: '/a' is already locked");
  EXPECT_EQ(h.rec.of(EventKind::locked).size(), 1u);
}

TEST(Lock, UnlockWhenNothingIsLockedIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const CommandId any = h.send(command::Unlock{""});
  const CommandId named = h.send(command::Unlock{"/a"});
  const CommandId unknown = h.send(command::Unlock{"/zz"});
  h.tick();
  EXPECT_EQ(h.feedback(any), "refused: nothing is locked");
  EXPECT_EQ(h.feedback(named), "refused: '/a' is not locked");
  EXPECT_EQ(h.feedback(unknown), "refused: there is no state at '/zz'");
  EXPECT_TRUE(h.rec.of(EventKind::unlocked).empty());
  EXPECT_EQ(h.rec.lines_of({EventKind::feedback}, m).size(), 3u);
}

TEST(Lock, UnlockWithoutPathWhenSeveralAreLockedIsRefused) {
  Harness h;
  h.start(nested(h, {""}));
  h.tick();
  h.send(command::Lock{"/sub"});
  h.send(command::Lock{"/sub/x"});
  const CommandId id = h.send(command::Unlock{""});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: several states are locked (/sub, /sub/x): name one");
  EXPECT_TRUE(h.node("/sub").locked());
  EXPECT_TRUE(h.node("/sub/x").locked());
}

TEST(Lock, APendingRequestIsWithdrawnWhenTheLockHoldsTheOutcome) {
  Harness h;
  h.start(chain(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Lock{""});
  h.tick();
  EXPECT_EQ(h.rec.lines(m), (Lines{"locked /a", "feedback lock #1 accepted", "withdrawn /a", "held /a done"}));
  EXPECT_FALSE(h.node("/a").requested());
}

TEST(Lock, ALockEndsWithTheStateItHolds) {
  Harness h;
  h.start(nested(h, {""}));
  h.tick();
  h.send(command::Lock{"/sub/x"});
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Force{.outcome = "other", .path = "/sub"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #2 accepted", "exited /sub/x", "unlocked /sub/x",
                                   "exited /sub other", "exited / stopped", "finished stopped"}));
  EXPECT_FALSE(h.node("/sub/x").locked());
}

TEST(Lock, RepeatOfAStateThatHoldsAnOutcomeRestartsItAndKeepsTheLock) {
  Harness h;
  h.start(chain(h, {"", "done", "", "done"}));
  h.tick();
  h.send(command::Lock{""});
  h.tick();  // done is held
  ASSERT_EQ(h.node("/a").held(), Outcome(0));
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  const CommandId id = h.send(command::Repeat{"/a"});
  h.ticks(2);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_exit A", "on_enter A", "execute A"}));
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback repeat #2 accepted", "exited /a", "entered /a"}));
  EXPECT_TRUE(h.node("/a").locked());
  EXPECT_FALSE(h.node("/a").held());
  h.tick();  // the restarted state returns done again: still locked, so held again
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_held}), (Lines{"held /a done", "held /a done"}));
}

TEST(Lock, ALockedChildOfAConcurrencyHoldsWhileItsSiblingsRun) {
  Harness h;
  auto conc = ConcurrencyBuilder()
                  .outcomes({"done"})
                  .add("p", h.scripted("P", {"ok"}, {"ok"}))
                  .add("q", h.scripted("Q", {"ok"}, {"", "", "ok"}))
                  .condition("done", {{"p", "ok"}, {"q", "ok"}})
                  .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("c", std::move(conc), {.transitions = {{"done", "finished"}}})
                  .build();
  h.start(std::move(root));
  h.tick();
  EXPECT_EQ(h.rec.lines_of({EventKind::exited}), (Lines{"exited /c/p ok"}));
  // p already left; lock q, which is still running.
  h.send(command::Lock{"/c/q"});
  h.ticks(4);
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_held}), (Lines{"held /c/q ok"}));
  EXPECT_EQ(count(*h.log, "execute Q"), 3u);
  EXPECT_TRUE(h.behavior->running());
  h.send(command::Unlock{""});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
}

TEST(Lock, UnlockingAContainerWhoseOutcomeIsGuardedTurnsItIntoARequest) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}, .autonomy = {{"out", Autonomy::full}}})
              .build());
  h.tick();
  h.send(command::Lock{"/sub"});
  h.ticks(2);
  const std::size_t m = h.rec.mark();
  h.send(command::Unlock{"/sub"});
  h.ticks(2);
  EXPECT_EQ(h.rec.lines(m), (Lines{"unlocked /sub", "feedback unlock #2 accepted", "requested /sub out"}));
  h.send(command::Confirm{});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "execute X"), 2u);
}
