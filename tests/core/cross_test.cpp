// Cross combinations of the rules of DESIGN.md section 3 (issue 2, "Tests"): lock while paused,
// preempt while locked, force while a request is pending, a request withdrawn, lock of a container
// whose child transitions inside it, concurrency with a priority branch, userdata remapping through
// three levels, input-only write rejected, a throwing state in a concurrency container.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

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

StateSpec keys(std::vector<std::string> inputs, std::vector<std::string> outputs) {
  StateSpec s = Scripted::spec_with({"done"});
  for (auto& k : inputs) s.input_keys.push_back({k, ""});
  for (auto& k : outputs) s.output_keys.push_back({k, ""});
  return s;
}

}  // namespace

TEST(Cross, LockWhilePausedHoldsTheOutcomeReachedAfterResume) {
  Harness h;
  h.start(chain(h, {"", "done"}));
  h.tick();
  h.send(command::Pause{});
  h.tick();
  const std::size_t m = h.rec.mark();
  const CommandId lock = h.send(command::Lock{""});
  h.ticks(2);
  EXPECT_EQ(h.feedback(lock), "accepted");
  EXPECT_TRUE(h.node("/a").locked());
  EXPECT_EQ(count(*h.log, "execute A"), 1u);  // still paused: nothing ran
  h.send(command::Resume{});
  h.ticks(3);
  EXPECT_EQ(h.rec.lines(m), (Lines{"locked /a", "feedback lock #2 accepted", "resumed", "feedback resume #3 accepted",
                                   "held /a done"}));
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);
  h.send(command::Unlock{""});
  h.tick();
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
}

TEST(Cross, UnlockWhilePausedReleasesTheHeldOutcomeOnlyAfterResume) {
  Harness h;
  h.start(chain(h, {"", "done"}));
  h.tick();
  h.send(command::Lock{""});
  h.tick();  // held
  h.send(command::Pause{});
  h.send(command::Unlock{""});
  h.ticks(2);
  EXPECT_TRUE(h.node("/a").active());
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);
  h.send(command::Resume{});
  h.tick();
  EXPECT_EQ(since(*h.log, h.log->size() - 2), (CallLog{"on_resume A", "on_exit A"}));
}

TEST(Cross, PreemptWhileLockedEndsTheBehaviorAndReleasesNothing) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {"done"}), {}, {.transitions = {{"done", "y"}}})
                 .add("y", h.scripted("Y", {"done"}, {"", "done"}), {}, {.transitions = {{"done", "out"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.send(command::Lock{"/"});
  h.tick();
  h.send(command::Lock{"/sub"});
  h.send(command::Lock{"/sub/y"});
  h.ticks(3);  // y holds done; sub and the root are locked too
  ASSERT_TRUE(h.node("/sub/y").held());
  const std::size_t m = h.rec.mark();
  const std::size_t c = h.log->size();
  h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback preempt #4 accepted", "preempted"}));
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_stop X", "on_stop Y"}));
}

TEST(Cross, ForceWhileARequestIsPendingLeavesOtherRequestsPending) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok", "bad"}, {"ok"}), {}, {.autonomy = {{"ok", Autonomy::full}}})
               .add("q", h.scripted("Q", {"ok"}, {"ok"}), {}, {.autonomy = {{"ok", Autonomy::full}}})
               .condition("done", {{"p", "bad"}, {"q", "ok"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Force{.outcome = "bad", .path = "/c/p"});
  h.tick();
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback force #1 accepted", "withdrawn /c/p", "exited /c/p bad"}));
  EXPECT_EQ(h.node("/c/q").requested(), Outcome(0));
  h.send(command::Confirm{});  // the only request left needs no path
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
}

TEST(Cross, AConfirmationArrivingAfterTheRequestWasWithdrawnIsRefused) {
  Harness h;
  h.start(chain(h, {"done", ""}, {{"done", Autonomy::full}}));
  h.tick();
  h.tick();  // withdrawn
  const CommandId id = h.send(command::Confirm{.path = "/a", .outcome = "done"});
  h.ticks(2);
  EXPECT_EQ(h.feedback(id), "refused: '/a' has no pending outcome request");
  EXPECT_TRUE(h.node("/a").active());
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_requested, EventKind::request_withdrawn, EventKind::exited}),
            (Lines{"requested /a done", "withdrawn /a"}));
}

TEST(Cross, ARequestWithdrawnWhileLockedIsNotHeld) {
  Harness h;
  h.start(chain(h, {"done", "", ""}, {{"done", Autonomy::full}}));
  h.tick();
  h.send(command::Lock{""});
  h.ticks(3);
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_requested, EventKind::request_withdrawn, EventKind::outcome_held}),
            (Lines{"requested /a done", "withdrawn /a"}));
  EXPECT_FALSE(h.node("/a").held());
}

TEST(Cross, ALockedContainerHoldsAnOutcomeReachedByAConfirmedRequestInside) {
  Harness h;
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .add("x", h.scripted("X", {"done"}, {"done"}), {},
                      {.transitions = {{"done", "y"}}, .autonomy = {{"done", Autonomy::full}}})
                 .add("y", h.scripted("Y", {"done", "back"}, {"back", "done"}), {},
                      {.transitions = {{"done", "out"}, {"back", "x"}}})
                 .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}})
              .build());
  h.tick();
  h.send(command::Lock{"/sub"});
  h.send(command::Confirm{});
  h.ticks(4);
  // inside the locked container: x -> y -> x (back) -> request again; nothing leaves /sub
  EXPECT_EQ(
      h.rec.lines_of({EventKind::exited, EventKind::entered, EventKind::outcome_requested, EventKind::outcome_held}),
      (Lines{"entered /", "entered /sub", "entered /sub/x", "requested /sub/x done", "exited /sub/x done",
             "entered /sub/y", "exited /sub/y back", "entered /sub/x", "requested /sub/x done"}));
  h.send(command::Force{.outcome = "done", .path = "/sub/x"});
  h.ticks(3);
  EXPECT_EQ(h.rec.lines_of({EventKind::exited, EventKind::outcome_held}, 0).back(), "held /sub out");
  EXPECT_TRUE(h.behavior->running());
  h.send(command::Unlock{"/sub"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
}

TEST(Cross, APrioritysPausedSiblingCanBeConfirmedButLeavesOnlyAfterThePriorityEnds) {
  Harness h;
  auto urgent =
      StateMachineBuilder()
          .priority()
          .outcomes({"out"})
          .add("crit", h.scripted("K", {"done"}, {"", "", "", "done"}), {}, {.transitions = {{"done", "out"}}})
          .build();
  auto branch = StateMachineBuilder()
                    .outcomes({"done"})
                    .add("s1", h.scripted("S1", {"go"}, {"", "go"}), {}, {.transitions = {{"go", "urgent"}}})
                    .add("urgent", std::move(urgent), {.transitions = {{"out", "done"}}})
                    .build();
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("watch", h.scripted("W", {"ok"}, {"ok"}), {}, {.autonomy = {{"ok", Autonomy::full}}})
               .add("branch", std::move(branch))
               .condition("done", {{"watch", "ok"}, {"branch", "done"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  h.ticks(3);  // watch waits for confirmation; urgent was entered in tick 3 and paused watch
  ASSERT_TRUE(h.node("/c/watch").paused());
  ASSERT_TRUE(h.node("/c/watch").requested());
  const CommandId id = h.send(command::Confirm{.path = "/c/watch", .outcome = "ok"});
  h.tick();
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_TRUE(h.node("/c/watch").active());  // paused: the confirmed outcome waits
  h.ticks(2);                                // crit ends: urgent leaves, watch resumes and takes its confirmed outcome
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  const CallLog& log = *h.log;
  const auto at = [&](const std::string& entry) { return std::find(log.begin(), log.end(), entry) - log.begin(); };
  EXPECT_LT(at("on_exit K"), at("on_resume W"));
  EXPECT_LT(at("on_resume W"), at("on_exit W"));
  EXPECT_EQ(count(log, "execute W"), 3u);  // ticks 1-3 only: not while paused, not when confirmed
}

TEST(Cross, RemappingThroughThreeLevelsAcrossAConcurrency) {
  Harness h;
  // root.goal -> c.target (concurrency) -> branch.t (state machine) -> leaf.in; leaf.out -> branch.r -> c.result ->
  // root.final
  auto branch = StateMachineBuilder()
                    .outcomes({"done"})
                    .input_keys({"t"})
                    .output_keys({"r"})
                    .add("leaf",
                         h.probe("Leaf", keys({"in"}, {"out"}),
                                 {.execute =
                                      [](Context& ctx) {
                                        ctx.set("out", ctx.input<std::string>("in") + "!");
                                        return ctx.outcome("done");
                                      }}),
                         {}, {.transitions = {{"done", "done"}}, .remapping = {{"in", "t"}, {"out", "r"}}})
                    .build();
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .input_keys({"target"})
               .output_keys({"result"})
               .add("branch", std::move(branch), {.remapping = {{"t", "target"}, {"r", "result"}}})
               .add("idle", h.scripted("Idle", {"ok"}, {""}))
               .condition("done", {{"branch", "done"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .input_keys({"goal"})
              .output_keys({"final"})
              .add("c", std::move(c),
                   {.transitions = {{"done", "finished"}}, .remapping = {{"target", "goal"}, {"result", "final"}}})
              .build(),
          {.inputs = {{"goal", "cp3"}}});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outputs(), (std::vector<std::pair<std::string, Value>>{{"final", "cp3!"}}));
}

TEST(Cross, AnInputOnlyWriteInAConcurrencyFailsTheBehaviorAndLeavesTheValue) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .userdata("pose", "dock")
               .add("ok", h.scripted("Ok", {"ok"}, {""}))
               .add("bad", h.probe("Bad", keys({"pose"}, {}),
                                   {.execute =
                                        [](Context& ctx) {
                                          ctx.set("pose", "elsewhere");
                                          return ctx.outcome("done");
                                        }}))
               .condition("done", {{"bad", "done"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure(),
            "/c/bad: writes userdata key 'pose', which is an input-only key: input keys are read-only");
  EXPECT_EQ(*h.behavior->userdata_of("/c", "pose"), "dock");
  EXPECT_EQ(count(*h.log, "on_stop Ok"), 1u);
}

TEST(Cross, AThrowingStateInAConcurrencyWithALockedAndAPausedSibling) {
  Harness h;
  auto urgent =
      StateMachineBuilder()
          .priority()
          .outcomes({"out"})
          .add("boom", h.probe("Boom", Scripted::spec_with({"done"}), {.execute = [](Context& ctx) -> Outcome {
                                 if (ctx.now() >= std::chrono::milliseconds(200))
                                   throw std::runtime_error("motor stalled");
                                 return Outcome::none();
                               }}),
               {}, {.transitions = {{"done", "out"}}})
          .build();
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("held", h.scripted("H", {"ok"}, {"", "ok"}))
               .add("urgent", std::move(urgent))
               .condition("done", {{"held", "ok"}, {"urgent", "out"}})
               .build();
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
              .build());
  h.tick();  // urgent is entered and pauses held
  EXPECT_TRUE(h.node("/c/held").paused());
  h.send(command::Lock{"/c/held"});
  h.send(command::Pause{});
  h.send(command::Resume{});
  EXPECT_EQ(h.ticks(2), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure(), "/c/urgent/boom: motor stalled");
  EXPECT_EQ(h.behavior->failure_path(), "/c/urgent/boom");
  EXPECT_EQ(count(*h.log, "on_stop H"), 1u);
  EXPECT_EQ(count(*h.log, "on_stop Boom"), 1u);
  EXPECT_EQ(count(*h.log, "on_exit H"), 0u);
}

TEST(Cross, RaisingTheAutonomyWhileAnOutcomeIsHeldLetsItPassOnUnlock) {
  Harness h;
  h.start(chain(h, {"", "done"}, {{"done", Autonomy::high}}));
  h.tick();
  h.send(command::Lock{""});
  h.tick();  // held: the gate is not consulted while locked
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
  h.send(command::SetAutonomy{Autonomy::full});
  h.send(command::Unlock{""});
  h.tick();
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
}

TEST(Cross, ABreakpointedStateUnderALockAsksForConfirmationOnUnlock) {
  Harness h;
  h.start(chain(h, {"", "done"}), {.breakpoints = {"/a"}});
  h.tick();
  h.send(command::Lock{""});
  h.tick();
  h.send(command::Unlock{""});
  h.tick();
  EXPECT_EQ(h.rec.lines_of({EventKind::outcome_held, EventKind::outcome_requested, EventKind::exited}),
            (Lines{"held /a done", "requested /a done"}));
  h.send(command::Confirm{});
  h.tick();
  EXPECT_EQ(h.rec.trace().back(), "exited /a done");
}

TEST(Cross, RepeatWhilePausedAndLocked) {
  Harness h;
  h.start(chain(h, {"", "done", "", "done"}));
  h.tick();
  h.send(command::Lock{""});
  h.tick();  // held
  h.send(command::Pause{});
  h.send(command::Repeat{""});
  h.tick();
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);  // paused: the repeat waits
  const std::size_t c = h.log->size();
  h.send(command::Resume{});
  h.ticks(2);
  EXPECT_EQ(since(*h.log, c), (CallLog{"on_resume A", "on_exit A", "on_enter A", "execute A"}));
  EXPECT_TRUE(h.node("/a").locked());
}
