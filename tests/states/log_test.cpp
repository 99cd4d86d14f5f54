// Log and LogKey: the message, its severity, and the outcome.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

TEST(Log, LogsItsTextWithItsSeverityAndFinishes) {
  Single s("Log", {{"text", "approaching checkpoint 1"}, {"severity", "warning"}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "done");
  EXPECT_EQ(s.logs(), std::vector<std::string>{"warning: approaching checkpoint 1"});
  EXPECT_EQ(s.events.of(EventKind::log).at(0).path, "/state");
}

TEST(Log, SeverityDefaultsToInfo) {
  Single s("Log", {{"text", "hello"}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.logs(), std::vector<std::string>{"info: hello"});
}

TEST(Log, TextIsRequiredAndSeverityMustBeKnown) {
  EXPECT_THROW(Single("Log", {}), LogicError);
  EXPECT_THROW(Single("Log", {{"text", "x"}, {"severity", "loud"}}), LogicError);
}

TEST(LogKey, LogsTheValueOfItsKey) {
  Single s("LogKey", {{"text", "battery at {} %"}, {"severity", "debug"}}, {{"data", 42}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.behavior->outcome(), "done");
  EXPECT_EQ(s.logs(), std::vector<std::string>{"debug: battery at 42 %"});
}

TEST(LogKey, FormatsTextAsItIsAndOtherValuesAsJson) {
  EXPECT_EQ(states::LogKey::format("{}", "plain"), "plain");
  EXPECT_EQ(states::LogKey::format("pose: {}", Value{{"x", 1}}), "pose: {\"x\":1}");
  EXPECT_EQ(states::LogKey::format("pose:", Value::array({1, 2})), "pose: [1,2]");
}

TEST(LogKey, RemappedKeyIsRead) {
  Single s("LogKey", {}, {{"battery", 17}}, {.remapping = {{"data", "battery"}}});
  EXPECT_EQ(s.run_for(), BehaviorStatus::finished);
  EXPECT_EQ(s.logs(), std::vector<std::string>{"info: 17"});
}

TEST(LogKey, UndefinedKeyFailsNamingStateAndKey) {
  StateMachineBuilder b;
  b.outcomes({"done"}).input_keys({"data"});
  b.add("show", generic_library().at("LogKey"), {}, {.transitions = {{"done", "done"}}});
  Behavior behavior(b.build());
  SimulatedClock clock;
  EXPECT_EQ(run(behavior, clock), BehaviorStatus::failed);
  EXPECT_EQ(behavior.failure_path(), "/show");
  EXPECT_NE(behavior.failure().find("'data'"), std::string::npos) << behavior.failure();
}
