// Concurrency (DESIGN.md section 3): all children run; an ordered list of conditions maps sets of
// (child, outcome) — all must hold — to a container outcome; the first satisfied condition wins; a
// finished child is not ticked again; leaving the container exits the children that still run.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;
using namespace std::chrono_literals;

namespace {

using Lines = std::vector<std::string>;

std::unique_ptr<StateMachine> around(std::unique_ptr<Concurrency> c, std::vector<std::string> outcomes) {
  StateMachineBuilder sm;
  Options o;
  for (const auto& out : outcomes) o.transitions.emplace_back(out, out);
  return sm.outcomes(outcomes).add("c", std::move(c), o).build();
}

}  // namespace

TEST(Concurrency, EveryChildRunsOnEveryTickInDeclarationOrder) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok"}, {"", "", "ok"}))
               .add("q", h.scripted("Q", {"ok"}, {"", "", "ok"}))
               .condition("done", {{"p", "ok"}, {"q", "ok"}})
               .build();
  h.start(around(std::move(c), {"done"}));
  EXPECT_EQ(h.ticks(3), BehaviorStatus::finished);
  EXPECT_EQ(*h.log,
            (CallLog{"on_start P", "on_start Q", "on_enter P", "execute P", "on_enter Q", "execute Q", "execute P",
                     "execute Q", "execute P", "on_exit P", "execute Q", "on_exit Q", "on_stop P", "on_stop Q"}));
  EXPECT_EQ(h.rec.trace(), (Lines{"entered /", "entered /c", "entered /c/p", "entered /c/q", "exited /c/p ok",
                                  "exited /c/q ok", "exited /c done", "exited / done"}));
}

TEST(Concurrency, AllPairsOfAConditionMustHoldAndAFinishedChildIsNotTickedAgain) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok"}, {"ok"}))
               .add("q", h.scripted("Q", {"ok"}, {"", "", "", "ok"}))
               .condition("done", {{"p", "ok"}, {"q", "ok"}})
               .build();
  h.start(around(std::move(c), {"done"}));
  h.ticks(3);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(count(*h.log, "execute P"), 1u);
  EXPECT_EQ(count(*h.log, "execute Q"), 3u);
  EXPECT_EQ(h.active(), (Lines{"/c/q"}));
  auto& conc = static_cast<Concurrency&>(h.node("/c"));
  EXPECT_EQ(conc.result(0), Outcome(0));
  EXPECT_FALSE(conc.result(1));
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "execute P"), 1u);
}

TEST(Concurrency, TheFirstSatisfiedConditionInOrderWins) {
  for (const bool specific_first : {true, false}) {
    Harness h;
    ConcurrencyBuilder b;
    b.outcomes({"any", "all"}).add("p", h.scripted("P", {"ok"}, {"ok"})).add("q", h.scripted("Q", {"ok"}, {"ok"}));
    if (specific_first) {
      b.condition("all", {{"p", "ok"}, {"q", "ok"}}).condition("any", {{"p", "ok"}});
    } else {
      b.condition("any", {{"p", "ok"}}).condition("all", {{"p", "ok"}, {"q", "ok"}});
    }
    h.start(around(b.build(), {"any", "all"}));
    EXPECT_EQ(h.tick(), BehaviorStatus::finished);
    EXPECT_EQ(h.behavior->outcome(), specific_first ? "all" : "any");
  }
}

TEST(Concurrency, SeveralConditionsForOneOutcomeMakeAnOr) {
  for (const std::string first : {"p", "q"}) {
    Harness h;
    const std::vector<std::string> soon{"ok"}, late{"", "", "ok"};
    auto c = ConcurrencyBuilder()
                 .outcomes({"either"})
                 .add("p", h.scripted("P", {"ok"}, first == "p" ? soon : late))
                 .add("q", h.scripted("Q", {"ok"}, first == "q" ? soon : late))
                 .condition("either", {{"p", "ok"}})
                 .condition("either", {{"q", "ok"}})
                 .build();
    h.start(around(std::move(c), {"either"}));
    EXPECT_EQ(h.tick(), BehaviorStatus::finished) << first;
    // the other child was still running: it is exited without an outcome
    const std::string other = first == "p" ? "q" : "p";
    EXPECT_EQ(h.rec.lines_of({EventKind::exited}),
              (Lines{"exited /c/" + first + " ok", "exited /c/" + other, "exited /c either", "exited / either"}));
  }
}

TEST(Concurrency, LeavingTheContainerExitsTheChildrenThatStillRun) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok"}, {""}))
               .add("q", h.scripted("Q", {"ok"}, {"", "ok"}))
               .add("r", h.scripted("R", {"ok"}, {""}))
               .condition("done", {{"q", "ok"}})
               .build();
  h.start(around(std::move(c), {"done"}));
  h.tick();
  const std::size_t c0 = h.log->size();
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(since(*h.log, c0), (CallLog{"execute P", "execute Q", "on_exit Q", "execute R", "on_exit P", "on_exit R",
                                        "on_stop P", "on_stop Q", "on_stop R"}));
  EXPECT_EQ(h.rec.lines_of({EventKind::exited}),
            (Lines{"exited /c/q ok", "exited /c/p", "exited /c/r", "exited /c done", "exited / done"}));
}

TEST(Concurrency, EveryChildFinishedButNoConditionMatchesFailsTheBehaviorClearly) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("p", h.scripted("P", {"ok", "bad"}, {"bad"}))
               .add("q", h.scripted("Q", {"ok"}, {"", "ok"}))
               .condition("done", {{"p", "ok"}, {"q", "ok"}})
               .build();
  h.start(around(std::move(c), {"done"}));
  h.tick();
  EXPECT_TRUE(h.behavior->running());  // q still runs: a condition may still hold
  EXPECT_EQ(h.tick(), BehaviorStatus::failed);
  EXPECT_EQ(h.behavior->failure_path(), "/c");
  EXPECT_EQ(h.behavior->failure(),
            "/c: every child finished (p: bad, q: ok) but no outcome condition matches: add a condition for this case");
  EXPECT_EQ(count(*h.log, "on_stop P"), 1u);
}

TEST(Concurrency, ChildrenRunAtTheirOwnRates) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("slow", h.scripted("S", {"ok"}, {""}), {}, {.rate_hz = 1})
               .add("fast", h.scripted("F", {"ok"}, {""}), {}, {.rate_hz = 5})
               .condition("done", {{"slow", "ok"}})
               .build();
  h.start(around(std::move(c), {"done"}));
  EXPECT_EQ(run(*h.behavior, h.clock, 2s), BehaviorStatus::running);
  EXPECT_EQ(count(*h.log, "execute S"), 3u);   // 0 s, 1 s, 2 s
  EXPECT_EQ(count(*h.log, "execute F"), 11u);  // every 200 ms from 0 to 2 s
}

TEST(Concurrency, ABranchIsAStateMachineWithItsOwnTransitions) {
  Harness h;
  auto branch = StateMachineBuilder()
                    .outcomes({"done"})
                    .add("one", h.scripted("One", {"ok"}, {"ok"}), {}, {.transitions = {{"ok", "two"}}})
                    .add("two", h.scripted("Two", {"ok"}, {"ok"}), {}, {.transitions = {{"ok", "done"}}})
                    .build();
  auto c = ConcurrencyBuilder()
               .outcomes({"done"})
               .add("branch", std::move(branch))
               .add("w", h.scripted("W", {"ok"}, {""}))
               .condition("done", {{"branch", "done"}})
               .build();
  h.start(around(std::move(c), {"done"}));
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines_of({EventKind::entered, EventKind::exited}),
            (Lines{"entered /", "entered /c", "entered /c/branch", "entered /c/branch/one", "exited /c/branch/one ok",
                   "entered /c/w", "entered /c/branch/two", "exited /c/branch/two ok", "exited /c/branch done",
                   "exited /c/w", "exited /c done", "exited / done"}));
  EXPECT_EQ(count(*h.log, "execute W"), 2u);
}

TEST(Concurrency, NestedConcurrencyEndsWhenItsOwnConditionHolds) {
  Harness h;
  auto inner = ConcurrencyBuilder()
                   .outcomes({"in_done"})
                   .add("x", h.scripted("X", {"ok"}, {"ok"}))
                   .add("y", h.scripted("Y", {"ok"}, {"", "ok"}))
                   .condition("in_done", {{"x", "ok"}, {"y", "ok"}})
                   .build();
  auto outer = ConcurrencyBuilder()
                   .outcomes({"done"})
                   .add("inner", std::move(inner))
                   .add("z", h.scripted("Z", {"ok"}, {""}))
                   .condition("done", {{"inner", "in_done"}})
                   .build();
  h.start(around(std::move(outer), {"done"}));
  h.tick();
  EXPECT_EQ(h.active(), (Lines{"/c/z", "/c/inner/y"}));  // outermost first
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines_of({EventKind::exited}),
            (Lines{"exited /c/inner/x ok", "exited /c/inner/y ok", "exited /c/inner in_done", "exited /c/z",
                   "exited /c done", "exited / done"}));
}

TEST(Concurrency, EnteredAgainItStartsWithNoResults) {
  Harness h;
  auto c = ConcurrencyBuilder()
               .outcomes({"done", "loop"})
               .add("p", h.scripted("P", {"ok"}, {"ok"}))
               .add("q", h.scripted("Q", {"ok", "again"}, {"again", "ok"}))
               .condition("done", {{"p", "ok"}, {"q", "ok"}})
               .condition("loop", {{"q", "again"}})
               .build();
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("c", std::move(c), {.transitions = {{"done", "finished"}, {"loop", "c"}}})
                  .build();
  h.start(std::move(root));
  EXPECT_EQ(h.ticks(2), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "on_enter P"), 2u);
  EXPECT_EQ(count(*h.log, "execute P"), 2u);  // its first result does not carry over into the second run
  EXPECT_EQ(h.rec.lines_of({EventKind::exited}),
            (Lines{"exited /c/p ok", "exited /c/q again", "exited /c loop", "exited /c/p ok", "exited /c/q ok",
                   "exited /c done", "exited / finished"}));
}
