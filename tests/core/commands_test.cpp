// Operator commands: queued, applied at the next tick boundary in the order they arrived, and
// every command gets exactly one feedback event (accepted, or refused with the reason). Commands
// that cannot apply never crash and change nothing.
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
      .add("b", h.scripted("B", {"done"}, {""}), {}, {.transitions = {{"done", "finished"}}})
      .build();
}

std::unique_ptr<StateMachine> two_guarded(Harness& h) {
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok"}, {"ok"}), {}, {.autonomy = {{"ok", Autonomy::full}}})
               .add("q", h.scripted("Q", {"ok"}, {"ok"}), {}, {.autonomy = {{"ok", Autonomy::full}}})
               .condition("done", {{"p", "ok"}, {"q", "ok"}})
               .build();
  return StateMachineBuilder()
      .outcomes({"finished"})
      .add("c", std::move(c), {.transitions = {{"done", "finished"}}})
      .build();
}

/// An input state: asks the operator on enter, finishes with the answer in its output key.
Hooks asking() {
  return {.execute = [](Context& ctx) -> Outcome {
            if (auto answer = ctx.take_answer()) {
              ctx.set("answer", *answer);
              return ctx.outcome("done");
            }
            return Outcome::none();
          },
          .on_enter =
              [](Context& ctx) {
                ctx.request_input(Value{{"prompt", "which way?"}});
              }};
}

}  // namespace

TEST(Commands, EveryKindOfCommandGetsExactlyOneFeedbackNamedAfterIt) {
  Harness h;
  StateSpec ask = Scripted::spec_with({"done"});
  ask.output_keys = {{"answer", ""}};
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .output_keys({"answer"})
                  .add("a", h.scripted("A", {"done"}, {"done"}), {},
                       {.transitions = {{"done", "ask"}}, .autonomy = {{"done", Autonomy::full}}})
                  .add("ask", h.probe("Ask", ask, asking()), {}, {.transitions = {{"done", "finished"}}})
                  .build();
  h.start(std::move(root));
  h.tick();
  const std::vector<std::pair<CommandId, std::string>> sent{
      {h.send(command::SetAutonomy{Autonomy::low}), "autonomy"},
      {h.send(command::SetBreakpoint{.path = "/a", .enabled = false}), "breakpoint"},
      {h.send(command::Lock{"/a"}), "lock"},
      {h.send(command::Unlock{"/a"}), "unlock"},
      {h.send(command::Pause{}), "pause"},
      {h.send(command::Resume{}), "resume"},
      {h.send(command::Repeat{"/a"}), "repeat"},
      {h.send(command::Force{.outcome = "done", .path = "/a"}), "force"},
      {h.send(command::Confirm{.path = "/a", .outcome = "done"}), "confirm"},
  };
  h.tick();  // a leaves with the forced outcome; ask is entered on the next tick and asks
  h.tick();
  const CommandId input = h.send(command::AnswerInput{.path = "/ask", .value = "left"});
  const CommandId preempt = h.send(command::Preempt{});
  EXPECT_EQ(h.tick(), BehaviorStatus::preempted);
  for (const auto& [id, name] : sent) {
    const auto fb = h.rec.feedback_of(id);
    ASSERT_EQ(fb.size(), 1u) << name;
    EXPECT_EQ(fb[0].outcome_name, name);
    EXPECT_TRUE(fb[0].accepted) << name << ": " << fb[0].message;
  }
  EXPECT_EQ(h.feedback(input), "accepted");
  EXPECT_EQ(h.rec.feedback_of(input)[0].outcome_name, "input");
  EXPECT_EQ(h.feedback(preempt), "accepted");
  EXPECT_EQ(h.rec.feedback_of(preempt)[0].outcome_name, "preempt");
  EXPECT_EQ(h.rec.of(EventKind::feedback).size(), sent.size() + 2);
}

TEST(Commands, NamesAsTheProtocolSpellsThem) {
  EXPECT_EQ(name_of(Command{1, command::SetAutonomy{Autonomy::off}}), "autonomy");
  EXPECT_EQ(name_of(Command{1, command::Confirm{}}), "confirm");
  EXPECT_EQ(name_of(Command{1, command::Force{}}), "force");
  EXPECT_EQ(name_of(Command{1, command::Lock{}}), "lock");
  EXPECT_EQ(name_of(Command{1, command::Unlock{}}), "unlock");
  EXPECT_EQ(name_of(Command{1, command::Pause{}}), "pause");
  EXPECT_EQ(name_of(Command{1, command::Resume{}}), "resume");
  EXPECT_EQ(name_of(Command{1, command::Repeat{}}), "repeat");
  EXPECT_EQ(name_of(Command{1, command::Preempt{}}), "preempt");
  EXPECT_EQ(name_of(Command{1, command::SetBreakpoint{}}), "breakpoint");
  EXPECT_EQ(name_of(Command{1, command::AnswerInput{}}), "input");
}

TEST(Commands, AreAppliedAtTheNextTickBoundaryInTheOrderTheyArrived) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const std::size_t m = h.rec.mark();
  h.send(command::Lock{"/a"});
  h.send(command::Unlock{"/a"});
  h.send(command::Lock{"/a"});
  EXPECT_TRUE(h.behavior->has_pending_commands());
  EXPECT_EQ(h.rec.mark(), m);  // nothing happens on submit
  EXPECT_FALSE(h.node("/a").locked());
  h.tick();
  EXPECT_FALSE(h.behavior->has_pending_commands());
  EXPECT_EQ(h.rec.lines(m), (Lines{"locked /a", "feedback lock #1 accepted", "unlocked /a",
                                   "feedback unlock #2 accepted", "locked /a", "feedback lock #3 accepted"}));
  EXPECT_TRUE(h.node("/a").locked());
}

TEST(Commands, ConfirmingAStaleOutcomeIsRefusedAndChangesNothing) {
  Harness h;
  h.start(chain(h, {"done", "fail"}, {{"done", Autonomy::full}, {"fail", Autonomy::full}}));
  h.ticks(2);  // the request changed from done to fail
  ASSERT_EQ(h.node("/a").requested(), Outcome(1));
  const std::size_t m = h.rec.mark();
  const CommandId id = h.send(command::Confirm{.path = "/a", .outcome = "done"});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: the request of '/a' is now 'fail', not 'done'");
  EXPECT_EQ(h.rec.lines(m), (Lines{"feedback confirm #1 refused: the request of '/a' is now 'fail', not 'done'"}));
  EXPECT_TRUE(h.node("/a").active());
  EXPECT_EQ(h.node("/a").requested(), Outcome(1));
}

TEST(Commands, ConfirmWithNothingToConfirmIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId any = h.send(command::Confirm{});
  const CommandId named = h.send(command::Confirm{.path = "/a", .outcome = ""});
  const CommandId inactive = h.send(command::Confirm{.path = "/b", .outcome = ""});
  h.tick();
  EXPECT_EQ(h.feedback(any), "refused: no outcome request is pending");
  EXPECT_EQ(h.feedback(named), "refused: '/a' has no pending outcome request");
  EXPECT_EQ(h.feedback(inactive), "refused: '/b' is not active");
}

TEST(Commands, ConfirmWithoutPathWhenSeveralRequestsArePendingIsRefused) {
  Harness h;
  h.start(two_guarded(h));
  h.tick();
  const CommandId any = h.send(command::Confirm{});
  const CommandId named = h.send(command::Confirm{.path = "/c/q", .outcome = "ok"});
  h.tick();
  EXPECT_EQ(h.feedback(any), "refused: several outcome requests are pending (/c/p, /c/q): name the state");
  EXPECT_EQ(h.feedback(named), "accepted");
  EXPECT_EQ(h.rec.lines_of({EventKind::exited}), (Lines{"exited /c/q ok"}));
}

TEST(Commands, AnInputStateGetsTheOperatorsAnswer) {
  Harness h;
  StateSpec ask = Scripted::spec_with({"done"});
  ask.output_keys = {{"answer", ""}};
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .output_keys({"answer"})
              .add("ask", h.probe("Ask", ask, asking()), {}, {.transitions = {{"done", "finished"}}})
              .build());
  h.ticks(3);
  EXPECT_EQ(h.rec.lines_of({EventKind::input_requested}), (Lines{"input /ask {\"prompt\":\"which way?\"}"}));
  const CommandId wrong = h.send(command::AnswerInput{.path = "/", .value = 1});
  const CommandId id = h.send(command::AnswerInput{.path = "", .value = "left"});
  const CommandId twice = h.send(command::AnswerInput{.path = "/ask", .value = "right"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(wrong), "refused: '/' is not waiting for operator input");
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.feedback(twice), "refused: '/ask' is not waiting for operator input");
  EXPECT_EQ(h.behavior->outputs(), (std::vector<std::pair<std::string, Value>>{{"answer", "left"}}));
}

TEST(Commands, ABreakpointOnAnUnknownPathIsRefused) {
  Harness h;
  h.start(chain(h, {""}));
  h.tick();
  const CommandId id = h.send(command::SetBreakpoint{.path = "/zz", .enabled = true});
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: there is no state at '/zz'");
}

TEST(Commands, ACommandToABehaviorThatHasEndedIsRefused) {
  Harness h;
  h.start(chain(h, {"fail"}));
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  const CommandId id = h.send(command::Lock{""});
  EXPECT_EQ(h.feedback(id), "refused: the behavior has ended (finished)");
  h.tick();
  EXPECT_EQ(h.feedback(id), "refused: the behavior has ended (finished)");
  EXPECT_FALSE(h.behavior->has_pending_commands());
}

TEST(Commands, CommandsLeftWhenTheBehaviorEndsInATickAreRefused) {
  // An observer that answers every exit with a command: the last one arrives while the behavior ends.
  struct Eager final : Observer {
    Behavior* b = nullptr;
    CommandId next = 100;
    void on_event(const Event& e) override {
      if (e.kind == EventKind::exited && e.path == "/") b->submit({next++, command::Repeat{""}});
    }
  };
  Harness h;
  h.start(chain(h, {"fail"}));
  Eager eager;
  eager.b = h.behavior.get();
  h.behavior->add_observer(eager);
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(100), "refused: the behavior has ended (finished)");
  EXPECT_FALSE(h.behavior->has_pending_commands());
  h.behavior->remove_observer(eager);
}

TEST(Commands, AnObserverMaySubmitWhileCommandsAreApplied) {
  // Submitting from an event handler while the queue is being applied must neither invalidate
  // the command being applied nor be lost: the new command applies at the next tick.
  struct Chaser final : Observer {
    Behavior* b = nullptr;
    int left = 20;
    CommandId next = 100;
    void on_event(const Event& e) override {
      if (e.kind == EventKind::locked && left-- > 0) b->submit({next++, command::Unlock{""}});
    }
  };
  Harness h;
  h.start(chain(h, {""}));
  Chaser chaser;
  chaser.b = h.behavior.get();
  h.behavior->add_observer(chaser);
  h.tick();
  const CommandId lock = h.send(command::Lock{"/a"});
  h.tick();
  EXPECT_EQ(h.feedback(lock), "accepted");
  EXPECT_TRUE(h.node("/a").locked());
  EXPECT_TRUE(h.behavior->has_pending_commands());
  h.tick();
  EXPECT_EQ(h.feedback(100), "accepted");
  EXPECT_FALSE(h.node("/a").locked());
  h.behavior->remove_observer(chaser);
}

TEST(Commands, RefusedCommandsChangeNothing) {
  Harness h;
  h.start(chain(h, {"", "", "done"}));
  h.tick();
  h.send(command::Lock{"/b"});
  h.send(command::Unlock{""});
  h.send(command::Force{.outcome = "nope", .path = "/a"});
  h.send(command::Repeat{"/zz"});
  h.send(command::Confirm{});
  h.send(command::Resume{});
  h.send(command::AnswerInput{.path = "/a", .value = 1});
  h.ticks(2);
  EXPECT_EQ(h.rec.of(EventKind::feedback).size(), 7u);
  for (const auto& fb : h.rec.of(EventKind::feedback)) EXPECT_FALSE(fb.accepted) << describe(fb);
  // the run is exactly what it would have been without them
  EXPECT_EQ(*h.log,
            (CallLog{"on_start A", "on_start B", "on_enter A", "execute A", "execute A", "execute A", "on_exit A"}));
  EXPECT_EQ(h.rec.lines_of({EventKind::entered, EventKind::exited, EventKind::locked, EventKind::unlocked,
                            EventKind::paused, EventKind::resumed}),
            (Lines{"entered /", "entered /a", "exited /a done"}));
}
