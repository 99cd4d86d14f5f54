// Calculation and FlexibleCalculation: outputs, interfaces from parameters, errors with the state's
// path and the expression.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(Calculation, WritesTheResultOfItsExpression) {
  Single s("Calculation", {{"expression", "x * 2 + 1"}}, {{"input_value", 20}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "done");
  EXPECT_EQ(*s.key("output_value"), 41);
}

TEST(Calculation, WorksOnStructuredValuesThroughRemapping) {
  Single s("Calculation", {{"expression", "{x = x.x + 1, y = x.y}"}}, {{"pose", {{"x", 1}, {"y", 2.5}}}},
           {.remapping = {{"input_value", "pose"}, {"output_value", "next"}}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(*s.key("next"), Value({{"x", 2}, {"y", 2.5}}));
}

TEST(Calculation, RuntimeErrorFailsTheBehaviorNamingStateAndExpression) {
  Single s("Calculation", {{"expression", "x.distance * 2"}}, {{"input_value", 3}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_EQ(s.behavior->failure_path(), "/state");
  EXPECT_NE(s.behavior->failure().find("/state: expression 'x.distance * 2' failed: expression:1: attempt to index"),
            std::string::npos)
      << s.behavior->failure();
}

TEST(Calculation, SyntaxErrorFailsTheStartNamingStateAndExpression) {
  Single s("Calculation", {{"expression", "x * * 2"}}, {{"input_value", 3}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_EQ(s.behavior->failure_path(), "/state");
  EXPECT_NE(s.behavior->failure().find("/state: expression 'x * * 2' does not compile"), std::string::npos)
      << s.behavior->failure();
  EXPECT_TRUE(s.events.of(EventKind::entered).empty());  // it failed before anything ran
}

TEST(Calculation, EndlessLoopFailsTheBehaviorInsteadOfHangingIt) {
  Single s("Calculation", {{"expression", "while true do end"}}, {{"input_value", 3}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_NE(s.behavior->failure().find("ran longer than 200000 Lua instructions"), std::string::npos)
      << s.behavior->failure();
}

TEST(Calculation, ResultUserdataCannotHoldFailsTheBehavior) {
  Single s("Calculation", {{"expression", "function() return x end"}}, {{"input_value", 3}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_NE(s.behavior->failure().find("returned a function"), std::string::npos) << s.behavior->failure();
}

TEST(Calculation, EvaluatesAgainEachTimeItIsEntered) {
  // A loop: inc -> check -> inc ... until the value reaches 5.
  StateMachineBuilder b;
  b.outcomes({"finished"}).userdata("input_value", 1).output_keys({"input_value"});
  b.add("inc", generic_library().at("Calculation"), {{"expression", "x + 1"}},
        {.transitions = {{"done", "check"}}, .remapping = {{"output_value", "input_value"}}});
  b.add("check", generic_library().at("CheckCondition"), {{"predicate", "x >= 5"}},
        {.transitions = {{"true", "finished"}, {"false", "inc"}}});
  Behavior behavior(b.build());
  SimulatedClock clock;
  EXPECT_EQ(run(behavior, clock), BehaviorStatus::finished);
  EXPECT_EQ(*behavior.userdata_of("/", "input_value"), 5);
}

TEST(FlexibleCalculation, InputKeysComeFromItsParameter) {
  const auto impl = generic_library().at("FlexibleCalculation");
  EXPECT_TRUE(impl->specialize);
  const StateSpec spec = impl->instance_spec(
      Parameters::resolve("t", impl->spec, {{"expression", "a + b"}, {"input_keys", Value::array({"a", "b"})}}));
  ASSERT_EQ(spec.input_keys.size(), 2u);
  EXPECT_EQ(spec.input_keys[0].name, "a");
  EXPECT_EQ(spec.input_keys[1].name, "b");
  EXPECT_TRUE(spec.has_output_key("output_value"));
}

TEST(FlexibleCalculation, ComputesFromSeveralKeys) {
  Single s("FlexibleCalculation", {{"expression", "math.sqrt(dx^2 + dy^2)"}, {"input_keys", "dx, dy"}},
           {{"dx", 3}, {"dy", 4}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_DOUBLE_EQ(s.key("output_value")->get<double>(), 5.0);
}

TEST(FlexibleCalculation, KeysAreRemappedLikeAnyOther) {
  Single s("FlexibleCalculation", {{"expression", "a .. '/' .. b"}, {"input_keys", Value::array({"a", "b"})}},
           {{"site", "depot"}, {"room", "3"}}, {.remapping = {{"a", "site"}, {"b", "room"}}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(*s.key("output_value"), "depot/3");
}

TEST(FlexibleCalculation, BadKeyNamesAreRefusedWhenBuilt) {
  for (const Value& keys : {Value("a, end"), Value("a, a"), Value(3), Value::array({"ok", 1}), Value("not a name")}) {
    try {
      Single s("FlexibleCalculation", {{"expression", "1"}, {"input_keys", keys}});
      FAIL() << keys.dump() << " was accepted";
    } catch (const LogicError& e) {
      EXPECT_NE(std::string(e.what()).find("FlexibleCalculation, parameter 'input_keys'"), std::string::npos)
          << e.what();
    }
  }
}
