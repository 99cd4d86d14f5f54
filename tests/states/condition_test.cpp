// CheckCondition and FlexibleCheckCondition: both outcomes, strict boolean results.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(CheckCondition, TrueAndFalse) {
  Single yes("CheckCondition", {{"predicate", "x > 0.5"}}, {{"input_value", 0.7}});
  EXPECT_EQ(yes.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(yes.behavior->outcome(), "true");
  Single no("CheckCondition", {{"predicate", "x > 0.5"}}, {{"input_value", 0.2}});
  EXPECT_EQ(no.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(no.behavior->outcome(), "false");
}

TEST(CheckCondition, PredicateOnAnObject) {
  Single s("CheckCondition", {{"predicate", "x.battery < 20 and not x.docked"}},
           {{"input_value", {{"battery", 12}, {"docked", false}}}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "true");
}

TEST(CheckCondition, ResultMustBeABoolean) {
  Single s("CheckCondition", {{"predicate", "x"}}, {{"input_value", 5}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_EQ(s.behavior->failure_path(), "/state");
  EXPECT_NE(s.behavior->failure().find("predicate 'x' returned an integer 5, but it must return true or false"),
            std::string::npos)
      << s.behavior->failure();
}

TEST(CheckCondition, NilIsNotFalse) {
  Single s("CheckCondition", {{"predicate", "x.missing"}}, {{"input_value", Value::object()}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::failed);
  EXPECT_NE(s.behavior->failure().find("returned null"), std::string::npos) << s.behavior->failure();
}

TEST(FlexibleCheckCondition, ChecksSeveralKeys) {
  const Parameters p{{"predicate", "distance < range and visible"}, {"input_keys", "distance, range, visible"}};
  Single in("FlexibleCheckCondition", p, {{"distance", 2.0}, {"range", 3.0}, {"visible", true}});
  EXPECT_EQ(in.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(in.behavior->outcome(), "true");
  Single out("FlexibleCheckCondition", p, {{"distance", 2.0}, {"range", 3.0}, {"visible", false}});
  EXPECT_EQ(out.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(out.behavior->outcome(), "false");
}

TEST(FlexibleCheckCondition, InterfaceListsTheKeys) {
  const auto impl = generic_library().at("FlexibleCheckCondition");
  const StateSpec spec =
      impl->instance_spec(Parameters::resolve("t", impl->spec, {{"predicate", "a"}, {"input_keys", "a, b"}}));
  ASSERT_EQ(spec.input_keys.size(), 2u);
  EXPECT_EQ(spec.input_keys[1].name, "b");
  EXPECT_EQ(spec.outcomes, (std::vector<std::string>{"true", "false"}));
}
