// Autonomy (DESIGN.md section 3): levels off < low < high < full, a per-outcome required level,
// the strict-less-than gate, outcome requests that follow the state's latest result, operator
// confirmation and raising the level.
#include <gtest/gtest.h>

#include "support/recorder.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

const std::vector<EventKind> requests{EventKind::outcome_requested, EventKind::request_withdrawn, EventKind::exited};

/// root: a -> finished (done) / failed (fail), with the given required levels.
std::unique_ptr<StateMachine> guarded(Harness& h, std::vector<std::string> script,
                                      std::vector<std::pair<std::string, Autonomy>> autonomy) {
  return StateMachineBuilder()
      .outcomes({"finished", "failed"})
      .add("a", h.scripted("A", {"done", "fail"}, std::move(script)), {},
           {.transitions = {{"done", "finished"}, {"fail", "failed"}}, .autonomy = std::move(autonomy)})
      .build();
}

}  // namespace

static_assert(autonomy_allows(std::nullopt, Autonomy::off));
static_assert(!autonomy_allows(Autonomy::off, Autonomy::off));
static_assert(autonomy_allows(Autonomy::off, Autonomy::low));
static_assert(!autonomy_allows(Autonomy::high, Autonomy::high));
static_assert(!autonomy_allows(Autonomy::full, Autonomy::full));

TEST(Autonomy, LevelsAreOrderedAndNamed) {
  EXPECT_LT(static_cast<int>(Autonomy::off), static_cast<int>(Autonomy::low));
  EXPECT_LT(static_cast<int>(Autonomy::low), static_cast<int>(Autonomy::high));
  EXPECT_LT(static_cast<int>(Autonomy::high), static_cast<int>(Autonomy::full));
  EXPECT_EQ(static_cast<int>(Autonomy::off), 0);
  EXPECT_EQ(static_cast<int>(Autonomy::full), 3);
  for (const Autonomy a : {Autonomy::off, Autonomy::low, Autonomy::high, Autonomy::full}) {
    EXPECT_EQ(parse_autonomy(to_string(a)), a);
    EXPECT_EQ(parse_autonomy(std::to_string(static_cast<int>(a))), a);
  }
  EXPECT_EQ(to_string(Autonomy::high), "high");
  EXPECT_EQ(parse_autonomy("medium"), std::nullopt);
  EXPECT_EQ(parse_autonomy("4"), std::nullopt);
  EXPECT_EQ(parse_autonomy(""), std::nullopt);
}

TEST(Autonomy, DefaultLevelOfABehaviorIsHigh) {
  Harness h;
  h.start(guarded(h, {""}, {}));
  EXPECT_EQ(h.behavior->autonomy(), Autonomy::high);
}

// The whole gate table, through a running behavior: taken alone iff required < current.
TEST(Autonomy, GateIsStrictlyLessThanForEveryPairOfLevels) {
  const Autonomy levels[] = {Autonomy::off, Autonomy::low, Autonomy::high, Autonomy::full};
  for (const Autonomy required : levels) {
    for (const Autonomy current : levels) {
      Harness h;
      h.start(guarded(h, {"done"}, {{"done", required}}), {.autonomy = current});
      h.tick();
      const bool taken = static_cast<int>(required) < static_cast<int>(current);
      const std::string what =
          "required " + std::string(to_string(required)) + ", current " + std::string(to_string(current));
      EXPECT_EQ(h.behavior->status(), taken ? BehaviorStatus::finished : BehaviorStatus::running) << what;
      EXPECT_EQ(h.rec.of(EventKind::outcome_requested).size(), taken ? 0u : 1u) << what;
      EXPECT_EQ(autonomy_allows(required, current), taken) << what;
    }
  }
}

TEST(Autonomy, AnOutcomeWithoutLevelPassesEvenAtOff) {
  Harness h;
  h.start(guarded(h, {"fail"}, {{"done", Autonomy::off}}), {.autonomy = Autonomy::off});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->outcome(), "failed");
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
}

TEST(Autonomy, AtOffEveryGuardedOutcomeWaits) {
  Harness h;
  h.start(guarded(h, {"done"}, {{"done", Autonomy::off}}), {.autonomy = Autonomy::off});
  h.ticks(3);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"requested /a done"}));
}

TEST(Autonomy, AnOutcomeRequiringFullAlwaysWaits) {
  Harness h;
  h.start(guarded(h, {"done"}, {{"done", Autonomy::full}}), {.autonomy = Autonomy::full});
  h.ticks(3);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"requested /a done"}));
}

TEST(Autonomy, RequestCarriesTheRequiredLevelAndTheState) {
  Harness h;
  h.start(guarded(h, {"fail"}, {{"fail", Autonomy::high}}), {.autonomy = Autonomy::low});
  h.tick();
  const auto r = h.rec.of(EventKind::outcome_requested);
  ASSERT_EQ(r.size(), 1u);
  EXPECT_EQ(r[0].path, "/a");
  EXPECT_EQ(r[0].state, state_id_of("/a"));
  EXPECT_EQ(r[0].outcome, 1);
  EXPECT_EQ(r[0].outcome_name, "fail");
  EXPECT_EQ(r[0].autonomy, Autonomy::high);
  EXPECT_EQ(h.node("/a").requested(), Outcome(1));
}

TEST(Autonomy, ABlockedStateKeepsBeingTickedAndTheRequestFollowsItsLatestResult) {
  Harness h;
  h.start(guarded(h, {"done", "done", "fail", "", "done"}, {{"done", Autonomy::high}, {"fail", Autonomy::high}}),
          {.autonomy = Autonomy::low});
  h.ticks(5);
  EXPECT_EQ(count(*h.log, "execute A"), 5u);
  EXPECT_EQ(h.rec.lines_of(requests),
            (std::vector<std::string>{"requested /a done", "requested /a fail", "withdrawn /a", "requested /a done"}));
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(count(*h.log, "on_exit A"), 0u);
}

TEST(Autonomy, ARequestIsWithdrawnWhenTheStateReturnsNothing) {
  Harness h;
  h.start(guarded(h, {"done", ""}, {{"done", Autonomy::full}}));
  h.tick();
  EXPECT_TRUE(h.node("/a").requested());
  h.tick();
  EXPECT_FALSE(h.node("/a").requested());
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"requested /a done", "withdrawn /a"}));
  const auto w = h.rec.of(EventKind::request_withdrawn);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_EQ(w[0].outcome, -1);
  EXPECT_EQ(w[0].state, state_id_of("/a"));
}

TEST(Autonomy, AnUnguardedOutcomeReplacesAPendingRequest) {
  Harness h;
  h.start(guarded(h, {"done", "fail"}, {{"done", Autonomy::full}}));
  h.ticks(2);
  EXPECT_EQ(h.behavior->outcome(), "failed");
  // The request for 'done' does not silently vanish: it is withdrawn before the state leaves.
  EXPECT_EQ(h.rec.lines_of(requests),
            (std::vector<std::string>{"requested /a done", "withdrawn /a", "exited /a fail", "exited / failed"}));
}

TEST(Autonomy, ConfirmingTakesTheRequestedOutcomeOnTheNextTickWithoutExecute) {
  Harness h;
  h.start(guarded(h, {"done"}, {{"done", Autonomy::full}}));
  h.tick();
  const std::size_t m = h.rec.mark();
  const CommandId id = h.send(command::Confirm{});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(count(*h.log, "execute A"), 1u);
  EXPECT_EQ(h.rec.lines(m), (std::vector<std::string>{"feedback confirm #1 accepted", "exited /a done",
                                                      "exited / finished", "finished finished"}));
}

TEST(Autonomy, ConfirmingByPathAndOutcome) {
  Harness h;
  h.start(guarded(h, {"fail"}, {{"fail", Autonomy::high}}));
  h.tick();
  const CommandId id = h.send(command::Confirm{.path = "/a", .outcome = "fail"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.behavior->outcome(), "failed");
  EXPECT_EQ(h.rec.feedback_of(id)[0].message, "fail");  // accepted feedback names the confirmed outcome
}

TEST(Autonomy, RaisingTheLevelLetsThePendingOutcomePassOnItsNextExecute) {
  Harness h;
  h.start(guarded(h, {"done"}, {{"done", Autonomy::low}}), {.autonomy = Autonomy::low});
  h.ticks(2);
  ASSERT_TRUE(h.behavior->running());
  const std::size_t m = h.rec.mark();
  const CommandId id = h.send(command::SetAutonomy{Autonomy::high});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.behavior->autonomy(), Autonomy::high);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.rec.lines(m), (std::vector<std::string>{"autonomy high", "feedback autonomy #1 accepted",
                                                      "exited /a done", "exited / finished", "finished finished"}));
  EXPECT_EQ(count(*h.log, "execute A"), 3u);  // passed on a fresh execute, not on the old result
}

TEST(Autonomy, LoweringTheLevelBlocksWhatPassedBefore) {
  Harness h;
  h.start(guarded(h, {"", "done"}, {{"done", Autonomy::low}}), {.autonomy = Autonomy::full});
  h.send(command::SetAutonomy{Autonomy::low});
  h.ticks(2);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"requested /a done"}));
}

TEST(Autonomy, AForcedOutcomeBypassesTheGate) {
  Harness h;
  h.start(guarded(h, {""}, {{"done", Autonomy::full}, {"fail", Autonomy::full}}), {.autonomy = Autonomy::off});
  h.tick();
  const CommandId id = h.send(command::Force{.outcome = "done", .path = ""});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(h.behavior->outcome(), "finished");
  EXPECT_TRUE(h.rec.of(EventKind::outcome_requested).empty());
  EXPECT_EQ(count(*h.log, "execute A"), 1u);  // the forced outcome replaces execute
}

TEST(Autonomy, AContainerOutcomeWaitsAtItsGateWhileItsChildHasLeft) {
  Harness h;
  auto inner = StateMachineBuilder()
                   .outcomes({"out"})
                   .add("x", h.scripted("X", {"done"}, {"done"}), {}, {.transitions = {{"done", "out"}}})
                   .build();
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("sub", std::move(inner), {.transitions = {{"out", "finished"}}, .autonomy = {{"out", Autonomy::full}}})
          .build();
  h.start(std::move(root));
  h.ticks(3);
  EXPECT_TRUE(h.behavior->running());
  EXPECT_EQ(h.active(), (std::vector<std::string>{"/sub"}));
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"exited /sub/x done", "requested /sub out"}));
  EXPECT_EQ(h.behavior->next_due(), Time::max());  // only the operator can move it on
  const CommandId id = h.send(command::Confirm{});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.feedback(id), "accepted");
  EXPECT_EQ(count(*h.log, "execute X"), 1u);
}

TEST(Autonomy, AConcurrencyOutcomeWaitsAtItsGateWhileTheOtherChildKeepsRunning) {
  Harness h;
  auto conc = ConcurrencyBuilder()
                  .outcomes({"done"})
                  .add("fast", h.scripted("F", {"ok"}, {"ok"}))
                  .add("slow", h.scripted("S", {"ok"}, {""}))
                  .condition("done", {{"fast", "ok"}})
                  .build();
  auto root =
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("c", std::move(conc), {.transitions = {{"done", "finished"}}, .autonomy = {{"done", Autonomy::full}}})
          .build();
  h.start(std::move(root));
  h.ticks(3);
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"exited /c/fast ok", "requested /c done"}));
  EXPECT_EQ(count(*h.log, "execute S"), 3u);
  h.send(command::Confirm{.path = "/c", .outcome = "done"});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(count(*h.log, "execute S"), 3u);  // the confirmed outcome is taken without ticking the children
  EXPECT_EQ(since(*h.log, h.log->size() - 3), (CallLog{"on_exit S", "on_stop F", "on_stop S"}));
}

TEST(Autonomy, RaisingTheLevelLetsAWaitingContainerOutcomePass) {
  Harness h;
  auto inner = StateMachineBuilder()
                   .outcomes({"out"})
                   .add("x", h.scripted("X", {"done"}, {"done"}), {}, {.transitions = {{"done", "out"}}})
                   .build();
  h.start(
      StateMachineBuilder()
          .outcomes({"finished"})
          .add("sub", std::move(inner), {.transitions = {{"out", "finished"}}, .autonomy = {{"out", Autonomy::low}}})
          .build(),
      {.autonomy = Autonomy::low});
  h.ticks(2);
  ASSERT_EQ(h.node("/sub").requested(), Outcome(0));
  h.send(command::SetAutonomy{Autonomy::high});
  EXPECT_EQ(h.tick(), BehaviorStatus::finished);
  EXPECT_EQ(h.rec.lines_of(requests), (std::vector<std::string>{"exited /sub/x done", "requested /sub out",
                                                                "exited /sub out", "exited / finished"}));
}
