// The builder API (issue 2): every mistake it can see is a LogicError naming the state and saying
// what to fix; a behavior refuses a tree it cannot run.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

template <typename F>
std::string error_of(F&& f) {
  try {
    f();
  } catch (const LogicError& e) {
    return e.what();
  }
  return "no error";
}

std::shared_ptr<const Implementation> impl(std::vector<std::string> outcomes = {"done", "fail"}) {
  StateSpec s = Scripted::spec_with(std::move(outcomes));
  s.input_keys = {{"pose", ""}};
  s.output_keys = {{"result", ""}};
  auto i = std::make_shared<Implementation>();
  i->name = "Step";
  i->spec = s;
  auto log = std::make_shared<CallLog>();
  i->create = [log](const Parameters&) {
    return std::make_unique<Scripted>("step", log, std::vector<std::string>{""});
  };
  return i;
}

}  // namespace

TEST(Builder, AWellFormedMachineBuildsWithItsStructure) {
  auto sm = StateMachineBuilder()
                .outcomes({"finished", "failed"})
                .add("a", impl(), {}, {.transitions = {{"done", "b"}, {"fail", "failed"}}})
                .add("b", impl(), {}, {.transitions = {{"done", "finished"}, {"fail", "a"}}})
                .initial("b")
                .build();
  EXPECT_EQ(sm->kind(), NodeKind::state_machine);
  EXPECT_EQ(sm->size(), 2u);
  EXPECT_EQ(sm->initial(), 1u);
  EXPECT_EQ(sm->child(0).name(), "a");
  EXPECT_EQ(sm->child_index("b"), 1u);
  EXPECT_EQ(sm->target(0, 0).sibling, 1);
  EXPECT_EQ(sm->target(0, 1).outcome, 1);
  EXPECT_EQ(sm->target(1, 1).sibling, 0);
  EXPECT_EQ(sm->target(1, 0).outcome, 0);
}

TEST(Builder, TheFirstStateIsInitialUnlessNamed) {
  Harness h;
  h.start(StateMachineBuilder()
              .outcomes({"finished"})
              .add("a", h.scripted("A", {"done"}, {"done"}), {}, {.transitions = {{"done", "finished"}}})
              .add("b", h.scripted("B", {"done"}, {"done"}), {}, {.transitions = {{"done", "a"}}})
              .initial("b")
              .build());
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.trace(), (std::vector<std::string>{"entered /", "entered /b", "exited /b done", "entered /a",
                                                     "exited /a done", "exited / finished"}));
}

TEST(Builder, AnUnknownTargetIsRefused) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished", "failed"})
                  .add("a", impl(), {}, {.transitions = {{"done", "nowhere"}, {"fail", "failed"}}})
                  .build();
            }),
            "state 'a' connects 'done' to 'nowhere', which is neither a state of the state machine nor one of its "
            "outcomes (finished, failed)");
}

TEST(Builder, AnUnconnectedOutcomeIsRefused) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", impl(), {}, {.transitions = {{"done", "finished"}}})
                  .build();
            }),
            "state 'a' leaves outcome 'fail' unconnected: connect it to a state or to an outcome of the state machine");
}

TEST(Builder, ConnectingAnOutcomeTheStateDoesNotHaveIsRefused) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", impl(), {},
                       {.transitions = {{"done", "finished"}, {"fail", "finished"}, {"oops", "finished"}}})
                  .build();
            }),
            "state 'a' connects outcome 'oops', which it does not have (its outcomes: done, fail)");
}

TEST(Builder, ATargetNamingBothAStateAndAnOutcomeIsRefused) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"b"})
                  .add("a", impl(), {}, {.transitions = {{"done", "b"}, {"fail", "b"}}})
                  .add("b", impl(), {}, {.transitions = {{"done", "a"}, {"fail", "a"}}})
                  .build();
            }),
            "state 'a' connects 'done' to 'b', which names both a state and an outcome of the container: rename one");
}

TEST(Builder, AnUnknownRemappedKeyIsRefused) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", impl(), {},
                       {.transitions = {{"done", "finished"}, {"fail", "finished"}}, .remapping = {{"goal", "target"}}})
                  .build();
            }),
            "state 'a' remaps key 'goal', which is none of its keys (inputs: pose; outputs: result)");
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", impl(), {},
                       {.transitions = {{"done", "finished"}, {"fail", "finished"}}, .remapping = {{"pose", ""}}})
                  .build();
            }),
            "state 'a' remaps key 'pose' to an empty key");
}

TEST(Builder, AnUnknownRemappedKeyOfAContainerIsRefused) {
  auto sub = StateMachineBuilder()
                 .outcomes({"out"})
                 .input_keys({"target"})
                 .add("a", impl(), {}, {.transitions = {{"done", "out"}, {"fail", "out"}}})
                 .build();
  EXPECT_EQ(error_of([&] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("sub", std::move(sub), {.transitions = {{"out", "finished"}}, .remapping = {{"goal", "x"}}})
                  .build();
            }),
            "state 'sub' remaps key 'goal', which is none of its keys (inputs: target; outputs: none)");
}

TEST(Builder, AutonomyOfAnUnknownOutcomeIsRefused) {
  EXPECT_EQ(
      error_of([] {
        (void)StateMachineBuilder()
            .outcomes({"finished"})
            .add("a", impl(), {},
                 {.transitions = {{"done", "finished"}, {"fail", "finished"}}, .autonomy = {{"dne", Autonomy::low}}})
            .build();
      }),
      "state 'a' sets the autonomy of outcome 'dne', which it does not have (its outcomes: done, fail)");
}

TEST(Builder, StateNamesMustBeDistinctIdentifiers) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .build();
            }),
            "two states in one state machine are called 'a'");
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("go home", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .build();
            }),
            "state name 'go home' is not an identifier: use letters, digits and '_'");
}

TEST(Builder, AContainerNeedsStatesOutcomesAndAKnownInitialState) {
  EXPECT_EQ(error_of([] { (void)StateMachineBuilder().outcomes({"finished"}).build(); }),
            "a state machine needs at least one state");
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder().add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}}).build();
            }),
            "a state machine needs at least one outcome");
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .priority()
                  .outcomes({"finished"})
                  .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .initial("start")
                  .build();
            }),
            "the initial state 'start' of the priority container does not exist");
}

TEST(Builder, ATickRateMustBePositive) {
  for (const double rate : {0.0, -1.0}) {
    const std::string e = error_of([rate] {
      (void)StateMachineBuilder()
          .outcomes({"finished"})
          .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}, .rate_hz = rate})
          .build();
    });
    EXPECT_EQ(e.rfind("state 'a' has tick rate ", 0), 0u) << e;
    EXPECT_NE(e.find(" Hz: give it a positive rate"), std::string::npos) << e;
  }
}

TEST(Builder, ParametersAreCheckedWhenTheStateIsAdded) {
  auto i = std::make_shared<Implementation>(*impl({"done"}));
  i->spec.parameters = {{.name = "speed", .type = ParamType::number, .default_value = 1.0, .max = 2.0}};
  EXPECT_EQ(error_of([&] {
              (void)StateMachineBuilder().add("go", i, {{"speed", 3}});
            }),
            "state 'go' (Step): parameter 'speed' 3 is above the maximum 2.0");
  EXPECT_EQ(error_of([&] {
              (void)StateMachineBuilder().add("go", i, {{"sped", 1}});
            }),
            "state 'go' (Step): unknown parameter 'sped' (known: speed)");
  EXPECT_EQ(error_of([&] { (void)StateMachineBuilder().add("go", std::shared_ptr<const Implementation>{}); }),
            "state 'go' has no implementation");
  EXPECT_EQ(error_of([&] { (void)StateMachineBuilder().add("sub", std::unique_ptr<Container>{}); }),
            "container 'sub' is null");
}

TEST(Builder, ConcurrencyMistakesAreRefused) {
  const auto conc = [] {
    ConcurrencyBuilder b;
    b.outcomes({"done"}).add("p", impl({"ok"})).add("q", impl({"ok"}));
    return b;
  };
  EXPECT_EQ(error_of([&] { (void)conc().build(); }), "a concurrency container needs at least one outcome condition");
  EXPECT_EQ(error_of([&] {
              (void)conc().condition("finish", {{"p", "ok"}}).build();
            }),
            "a concurrency condition leads to 'finish', which is not an outcome of the container (done)");
  EXPECT_EQ(error_of([&] { (void)conc().condition("done", {}).build(); }),
            "the concurrency condition for 'done' names no child");
  EXPECT_EQ(error_of([&] {
              (void)conc().condition("done", {{"r", "ok"}}).build();
            }),
            "the concurrency condition for 'done' names child 'r', which the container does not have");
  EXPECT_EQ(
      error_of([&] {
        (void)conc().condition("done", {{"p", "ko"}}).build();
      }),
      "the concurrency condition for 'done' names outcome 'ko' of 'p', which it does not have (its outcomes: ok)");
  EXPECT_EQ(error_of([&] {
              ConcurrencyBuilder b;
              (void)b.outcomes({"done"})
                  .add("p", impl({"ok"}), {}, {.transitions = {{"ok", "done"}}})
                  .condition("done", {{"p", "ok"}})
                  .build();
            }),
            "state 'p' of a concurrency container has transitions: map its outcomes with condition() instead");
  EXPECT_EQ(error_of([&] { (void)ConcurrencyBuilder().outcomes({"done"}).build(); }),
            "a concurrency container needs at least one state");
}

TEST(Builder, AContainerDeclaringNonsenseOutcomesIsRefused) {
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished", "preempted"})
                  .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .build();
            }),
            "a state machine declares the outcome 'preempted', which is reserved for preemption: rename it");
  EXPECT_EQ(error_of([] {
              (void)StateMachineBuilder()
                  .outcomes({"finished", "finished"})
                  .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                  .build();
            }),
            "a state machine declares the outcome 'finished' twice: give each one a distinct name");
  EXPECT_EQ(error_of([] {
              (void)ConcurrencyBuilder()
                  .outcomes({"done"})
                  .input_keys({"k", "k"})
                  .add("p", impl({"ok"}))
                  .condition("done", {{"p", "ok"}})
                  .build();
            }),
            "a concurrency container declares the input key 'k' twice: give each one a distinct name");
}

TEST(Builder, ABehaviorRefusesATreeItCannotRun) {
  EXPECT_EQ(error_of([] { Behavior b(nullptr); }), "a behavior needs a root container");
  EXPECT_EQ(error_of([] {
              Behavior b(StateMachineBuilder()
                             .outcomes({"finished"})
                             .add("a", impl({"done"}), {}, {.transitions = {{"done", "finished"}}})
                             .build(),
                         {.name = "patrol", .breakpoints = {"/b"}});
            }),
            "breakpoint at '/b': behavior 'patrol' has no state at that path");
}

TEST(Builder, NestedContainersGetPathsFromTheirNames) {
  auto inner = StateMachineBuilder()
                   .outcomes({"out"})
                   .add("leaf", impl({"done"}), {}, {.transitions = {{"done", "out"}}})
                   .build();
  auto conc = ConcurrencyBuilder()
                  .outcomes({"done"})
                  .add("branch", std::move(inner))
                  .condition("done", {{"branch", "out"}})
                  .build();
  Behavior b(StateMachineBuilder()
                 .outcomes({"finished"})
                 .add("c", std::move(conc), {.transitions = {{"done", "finished"}}})
                 .build());
  ASSERT_NE(b.find("/c/branch/leaf"), nullptr);
  EXPECT_EQ(b.find("/c/branch/leaf")->name(), "leaf");
  EXPECT_EQ(b.find("/c/branch/leaf")->parent(), b.find("/c/branch"));
  EXPECT_EQ(b.find("/c")->kind(), NodeKind::concurrency);
  EXPECT_EQ(b.root().path(), "/");
  EXPECT_EQ(b.root().parent(), nullptr);
  EXPECT_EQ(b.find("/c/branch/nope"), nullptr);
  EXPECT_EQ(b.find("c/branch"), nullptr);
}
