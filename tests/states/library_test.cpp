// The generic states as a library: every name registered, documented, and created.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(GenericStates, EveryNameIsRegisteredAsBuiltIn) {
  StateRegistry registry;
  states::register_generic_states(registry);
  const std::vector<std::string> expected{"Log",
                                          "LogKey",
                                          "Wait",
                                          "Calculation",
                                          "FlexibleCalculation",
                                          "CheckCondition",
                                          "FlexibleCheckCondition",
                                          "Decision",
                                          "OperatorDecision",
                                          "Input",
                                          "SetUserdata"};
  EXPECT_EQ(states::generic_state_names(), expected);
  EXPECT_EQ(registry.size(), expected.size());
  for (const auto& name : expected) {
    const auto impl = registry.find(name);
    ASSERT_NE(impl, nullptr) << name;
    EXPECT_EQ(impl->origin, "built-in");
  }
}

TEST(GenericStates, EveryStateParameterAndKeyIsDocumented) {
  for (const auto& name : states::generic_state_names()) {
    const auto impl = generic_library().at(name);
    EXPECT_GT(impl->spec.description.size(), 30u) << name;
    for (const auto& p : impl->spec.parameters) EXPECT_FALSE(p.doc.empty()) << name << "." << p.name;
    for (const auto& k : impl->spec.input_keys) EXPECT_FALSE(k.doc.empty()) << name << "." << k.name;
    for (const auto& k : impl->spec.output_keys) EXPECT_FALSE(k.doc.empty()) << name << "." << k.name;
  }
}

TEST(GenericStates, ParameterDependentInterfacesAreTheFlexibleOnes) {
  std::vector<std::string> dependent;
  for (const auto& name : states::generic_state_names()) {
    if (generic_library().at(name)->specialize) dependent.push_back(name);
  }
  EXPECT_EQ(dependent, (std::vector<std::string>{"FlexibleCalculation", "FlexibleCheckCondition", "Decision",
                                                 "OperatorDecision"}));
}

TEST(GenericStates, RegisteringTwiceIsRefused) {
  StateRegistry registry;
  states::register_generic_states(registry);
  EXPECT_THROW(states::register_generic_states(registry), LogicError);
}

TEST(GenericStates, SandboxLimitsReachTheStates) {
  StateRegistry registry;
  states::register_generic_states(registry, {.limits = {.instructions = 5'000, .memory = 1024 * 1024}});
  StateMachineBuilder b;
  b.outcomes({"done"}).userdata("input_value", 1);
  b.add("calc", registry.at("Calculation"), {{"expression", "local s = 0 for i = 1, 100000 do s = s + i end return s"}},
        {.transitions = {{"done", "done"}}});
  Behavior behavior(b.build());
  SimulatedClock clock;
  EXPECT_EQ(run(behavior, clock), BehaviorStatus::failed);
  EXPECT_NE(behavior.failure().find("ran longer than 5000 Lua instructions"), std::string::npos) << behavior.failure();
}
