// Decision and OperatorDecision: outcomes from parameters, the autonomy gate on a suggestion, and
// the operator forcing an outcome.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(Decision, OutcomesComeFromItsParameter) {
  const auto impl = generic_library().at("Decision");
  const StateSpec spec = impl->instance_spec(Parameters::resolve(
      "t", impl->spec, {{"outcomes", Value::array({"left", "right", "stop"})}, {"expression", "'stop'"}}));
  EXPECT_EQ(spec.outcomes, (std::vector<std::string>{"left", "right", "stop"}));
}

TEST(Decision, TakesTheOutcomeItsExpressionNames) {
  const Parameters p{{"outcomes", "low, medium, high"},
                     {"expression", "x < 20 and 'low' or (x < 60 and 'medium' or 'high')"}};
  for (const auto& [level, expected] :
       std::vector<std::pair<int, std::string>>{{5, "low"}, {40, "medium"}, {90, "high"}}) {
    Single s("Decision", p, {{"input_value", level}});
    EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
    EXPECT_EQ(s.behavior->outcome(), expected);
  }
}

TEST(Decision, UnknownOutcomeNameFailsNamingTheOutcomes) {
  Single s("Decision", {{"outcomes", "yes, no"}, {"expression", "'maybe'"}}, {{"input_value", 1}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_NE(s.behavior->failure().find("/state: expression ''maybe'' returned 'maybe', which is not one of its "
                                       "outcomes (yes, no)"),
            std::string::npos)
      << s.behavior->failure();
}

TEST(Decision, ResultMustBeText) {
  Single s("Decision", {{"outcomes", "yes, no"}, {"expression", "x > 0"}}, {{"input_value", 1}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_NE(s.behavior->failure().find("returned a bool true, but it must return the name of an outcome"),
            std::string::npos)
      << s.behavior->failure();
}

TEST(Decision, OutcomesMustBeIdentifiers) {
  EXPECT_THROW(Single("Decision", {{"outcomes", Value::array({"go left"})}, {"expression", "'x'"}}), LogicError);
  EXPECT_THROW(Single("Decision", {{"outcomes", Value::array()}, {"expression", "'x'"}}), LogicError);
  EXPECT_THROW(Single("Decision", {{"outcomes", "yes, preempted"}, {"expression", "'yes'"}}), LogicError);
}

TEST(OperatorDecision, SuggestionIsTakenWhenTheAutonomyGateAllowsIt) {
  Single s("OperatorDecision", {{"outcomes", "continue, abort"}, {"suggestion", "continue"}}, {},
           {.autonomy = {{"continue", Autonomy::low}, {"abort", Autonomy::full}}}, {.autonomy = Autonomy::high});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "continue");
  EXPECT_TRUE(s.events.of(EventKind::outcome_requested).empty());
}

TEST(OperatorDecision, SuggestionWaitsForTheOperatorAboveTheAutonomyLevel) {
  Single s("OperatorDecision",
           {{"outcomes", "continue, abort"}, {"suggestion", "continue"}, {"hint", "Is the path clear?"}}, {},
           {.autonomy = {{"continue", Autonomy::high}, {"abort", Autonomy::full}}}, {.autonomy = Autonomy::low});
  EXPECT_EQ(s.run_for(std::chrono::seconds(5)), BehaviorStatus::running);
  const auto requests = s.events.of(EventKind::outcome_requested);
  ASSERT_EQ(requests.size(), 1u);
  EXPECT_EQ(requests[0].outcome_name, "continue");
  EXPECT_EQ(s.logs(), std::vector<std::string>{"info: Is the path clear?"});
  s.submit(command::Confirm{"/state", "continue"});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "continue");
}

TEST(OperatorDecision, WithoutSuggestionItWaitsUntilTheOperatorForcesAnOutcome) {
  Single s("OperatorDecision", {{"outcomes", "left, right"}}, {}, {}, {.autonomy = Autonomy::full});
  EXPECT_EQ(s.run_for(std::chrono::seconds(30)), BehaviorStatus::running);
  EXPECT_TRUE(s.events.of(EventKind::outcome_requested).empty());
  s.submit(command::Force{"right", "/state"});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "right");
}

TEST(OperatorDecision, SuggestionMustBeOneOfTheOutcomes) {
  try {
    Single s("OperatorDecision", {{"outcomes", "left, right"}, {"suggestion", "up"}});
    FAIL() << "accepted";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("'up' is not one of its outcomes (left, right)"), std::string::npos)
        << e.what();
  }
}
