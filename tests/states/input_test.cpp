// Input: the request, each type's accepted answers, a refused answer asked again, cancelling.
#include <gtest/gtest.h>

#include "states_support.hpp"

using namespace tandem;
using namespace tandem::testing;

namespace {

/// Runs an Input state of `type`, answers each of `answers` in turn, and returns the state.
struct Asked {
  Asked(const Parameters& parameters, const std::vector<Value>& answers) : s("Input", parameters) {
    EXPECT_EQ(s.run_for(std::chrono::seconds(1)), BehaviorStatus::running);
    for (const auto& a : answers) {
      if (!s.behavior->running()) break;
      s.submit(command::AnswerInput{"/state", a});
      (void)s.run_for(std::chrono::seconds(1));
    }
  }
  [[nodiscard]] std::vector<Value> requests() const {
    std::vector<Value> out;
    for (const auto& e : s.events.of(EventKind::input_requested)) out.push_back(e.data.value_or(nullptr));
    return out;
  }
  Single s;
};

states::Input input(const Parameters& p) {
  const auto impl = generic_library().at("Input");
  return states::Input(Parameters::resolve("t", impl->spec, p));
}

}  // namespace

TEST(Input, AsksWhenEnteredAndWritesTheAnswer) {
  Asked a({{"type", "number"}, {"prompt", "How far is the door (m)?"}}, {3.5});
  EXPECT_EQ(a.s.behavior->status(), BehaviorStatus::finished);
  EXPECT_EQ(a.s.behavior->outcome(), "received");
  EXPECT_EQ(*a.s.key("data"), 3.5);
  const auto requests = a.requests();
  ASSERT_EQ(requests.size(), 1u);
  EXPECT_EQ(requests[0]["type"], "number");
  EXPECT_EQ(requests[0]["prompt"], "How far is the door (m)?");
  EXPECT_EQ(requests[0]["attempt"], 1);
  EXPECT_FALSE(requests[0].contains("error"));
}

TEST(Input, WaitsForTheAnswerWithoutFinishing) {
  Single s("Input", {{"type", "text"}});
  EXPECT_EQ(s.run_for(std::chrono::minutes(10)), BehaviorStatus::running);
  EXPECT_EQ(s.events.of(EventKind::input_requested).size(), 1u);
}

TEST(Input, RefusedAnswerIsAskedAgainWithTheReason) {
  Asked a({{"type", "point2d"}, {"prompt", "Where is the victim?"}},
          {"over there", Value{{"x", 1}}, {{"x", 1}, {"y", 2}}});
  EXPECT_EQ(a.s.behavior->outcome(), "received");
  EXPECT_EQ(*a.s.key("data"), Value({{"x", 1.0}, {"y", 2.0}}));
  const auto requests = a.requests();
  ASSERT_EQ(requests.size(), 3u);
  EXPECT_EQ(requests[1]["attempt"], 2);
  EXPECT_EQ(requests[1]["error"], "an object or a list was expected, got a text \"over there\"");
  EXPECT_EQ(requests[2]["attempt"], 3);
  EXPECT_EQ(requests[2]["error"], "'y' is missing");
  EXPECT_EQ(requests[2]["prompt"], "Where is the victim?");
  const auto logs = a.s.logs();
  ASSERT_EQ(logs.size(), 2u);
  EXPECT_EQ(logs[0],
            "warning: answer \"over there\" refused: an object or a list was expected, got a text \"over "
            "there\"; asking again");
}

TEST(Input, NullAnswerCancels) {
  Asked a({{"type", "text"}}, {nullptr});
  EXPECT_EQ(a.s.behavior->outcome(), "aborted");
  EXPECT_EQ(a.s.key("data"), nullptr);
}

TEST(Input, AnswerWhenNotAskedIsRefused) {
  Single s("Wait", {{"seconds", 5}});
  EXPECT_EQ(s.run_for(std::chrono::seconds(1)), BehaviorStatus::running);
  s.submit(command::AnswerInput{"/state", 1});
  EXPECT_EQ(s.run_for(std::chrono::seconds(1)), BehaviorStatus::running);
  bool refused = false;
  for (const auto& e : s.events.of(EventKind::feedback))
    refused = refused || e.message.find("not waiting") != std::string::npos;
  EXPECT_TRUE(refused);
}

TEST(Input, Numbers) {
  const auto in = input({{"type", "number"}, {"min", 0}, {"max", 10}});
  EXPECT_EQ(in.check(4).value, Value(4));
  EXPECT_EQ(in.check(" 2.5 ").value, Value(2.5));  // typed into a text field
  EXPECT_EQ(in.check("+7").value, Value(7.0));
  EXPECT_FALSE(in.check("+-7").value);
  EXPECT_EQ(in.check(11).error, "11 is above the maximum 10.0");
  EXPECT_EQ(in.check(-1).error, "-1 is below the minimum 0.0");
  EXPECT_EQ(in.check("ten").error, "a number was expected, got a text \"ten\"");
  EXPECT_EQ(in.check("3 m").error, "a number was expected, got a text \"3 m\"");
  EXPECT_EQ(in.check(true).error, "a number was expected, got a bool true");
  const Value r = in.request(1, "");
  EXPECT_EQ(r["min"], 0.0);
  EXPECT_EQ(r["max"], 10.0);
}

TEST(Input, Text) {
  const auto in = input({{"type", "text"}});
  EXPECT_EQ(in.check("door B").value, Value("door B"));
  EXPECT_EQ(in.check("").value, Value(""));
  EXPECT_FALSE(in.check(3).value);
}

TEST(Input, Points) {
  const auto p2 = input({{"type", "point2d"}});
  EXPECT_EQ(p2.check(Value::array({1, 2})).value, Value({{"x", 1.0}, {"y", 2.0}}));
  EXPECT_EQ(p2.check(Value::array({1, 2, 3})).error, "a list of 2 numbers was expected, got 3 item(s)");
  EXPECT_EQ(p2.check({{"x", 1}, {"y", "2"}}).error, "'y' must be a number, got \"2\"");
  const auto p3 = input({{"type", "point3d"}});
  EXPECT_EQ(p3.check({{"x", 1}, {"y", 2}, {"z", -3.5}}).value, Value({{"x", 1.0}, {"y", 2.0}, {"z", -3.5}}));
  EXPECT_EQ(p3.check(Value::array({1, 2})).error, "a list of 3 numbers was expected, got 2 item(s)");
}

TEST(Input, Poses) {
  const auto in = input({{"type", "pose"}});
  const Value identity = {{"position", {{"x", 1.0}, {"y", 2.0}, {"z", 0.0}}},
                          {"orientation", {{"x", 0.0}, {"y", 0.0}, {"z", 0.0}, {"w", 1.0}}}};
  EXPECT_EQ(in.check({{"position", {1, 2, 0}}}).value, identity);
  const auto turned = in.check({{"position", {{"x", 1}, {"y", 2}, {"z", 0}}}, {"orientation", {0, 0, 2, 2}}});
  ASSERT_TRUE(turned.value);
  EXPECT_NEAR((*turned.value)["orientation"]["z"].get<double>(), 0.7071, 1e-4);
  EXPECT_NEAR((*turned.value)["orientation"]["w"].get<double>(), 0.7071, 1e-4);
  EXPECT_EQ(in.check({{"position", {1, 2, 0}}, {"orientation", {0, 0, 0, 0}}}).error,
            "orientation: a quaternion of length 0 is no rotation");
  EXPECT_EQ(in.check({{"position", {1, 2}}}).error, "position: a list of 3 numbers was expected, got 2 item(s)");
  EXPECT_FALSE(in.check(Value::array({1, 2, 3})).value);
}

TEST(Input, Selection) {
  Asked a({{"type", "selection"}, {"options", {"stairs", "ramp", "elevator"}}, {"prompt", "Which way?"}},
          {"ladder", 1});
  EXPECT_EQ(a.s.behavior->outcome(), "received");
  EXPECT_EQ(*a.s.key("data"), "ramp");
  const auto requests = a.requests();
  ASSERT_EQ(requests.size(), 2u);
  EXPECT_EQ(requests[0]["options"], Value({"stairs", "ramp", "elevator"}));
  EXPECT_EQ(requests[1]["error"], "\"ladder\" is not one of the options (stairs, ramp, elevator)");
  const auto in = input({{"type", "selection"}, {"options", {"a", "b"}}});
  EXPECT_EQ(in.check("b").value, Value("b"));
  EXPECT_FALSE(in.check(2).value);
  EXPECT_FALSE(in.check(-1).value);
}

TEST(Input, DeclarationMistakesAreRefusedWhenBuilt) {
  EXPECT_THROW(Single("Input", {{"type", "selection"}}), LogicError);
  EXPECT_THROW(Single("Input", {{"type", "colour"}}), LogicError);
  EXPECT_THROW(Single("Input", {{"type", "number"}, {"min", 5}, {"max", 1}}), LogicError);
  EXPECT_THROW(Single("Input", {{"type", "number"}, {"min", "low"}}), LogicError);
  EXPECT_THROW(Single("Input", {{"options", "a, b"}}), LogicError);
}

TEST(Input, RepeatAsksAgain) {
  Single s("Input", {{"type", "text"}});
  EXPECT_EQ(s.run_for(std::chrono::seconds(1)), BehaviorStatus::running);
  s.submit(command::Repeat{"/state"});
  EXPECT_EQ(s.run_for(std::chrono::seconds(1)), BehaviorStatus::running);
  const auto requests = s.events.of(EventKind::input_requested);
  ASSERT_EQ(requests.size(), 2u);
  EXPECT_EQ((*requests[1].data)["attempt"], 1);
}
