#include "tandem/states/condition.hpp"

#include "tandem/core/error.hpp"
#include "tandem/states/calculation.hpp"

namespace tandem::states {

namespace {

ParameterSpec predicate_parameter(std::string doc) {
  return {.name = "predicate", .type = ParamType::text, .doc = std::move(doc)};
}

Outcome outcome_of(Context& ctx, const Expression& expression, const Value& result) {
  if (!result.is_boolean()) {
    throw RuntimeError(ctx.path(), "predicate " + expression.quoted() + " returned " + type_name(result) + " " +
                                       result.dump() + ", but it must return true or false");
  }
  return ctx.outcome(result.get<bool>() ? "true" : "false");
}

}  // namespace

CheckCondition::CheckCondition(const Parameters& parameters, SandboxLimits limits)
    : source_(parameters.get<std::string>("predicate")), limits_(limits) {}

StateSpec CheckCondition::spec() {
  return {
      .description =
          "Checks a Lua predicate of x, the value of 'input_value', and finishes with 'true' or "
          "'false'.",
      .outcomes = {"true", "false"},
      .input_keys = {{"input_value", "the value the predicate sees as x"}},
      .parameters = {predicate_parameter("a Lua 5.4 expression of x that returns true or false, such as 'x > 0.5' or "
                                         "'x.battery < 20 and not x.docked'")}};
}

void CheckCondition::on_start(Context& ctx) {
  if (!expression_) expression_.emplace(ctx.path(), source_, std::vector<std::string>{"x"}, limits_);
}

Outcome CheckCondition::execute(Context& ctx) {
  on_start(ctx);
  const Value& x = ctx.get("input_value");
  return outcome_of(ctx, *expression_, expression_->evaluate({&x}));
}

FlexibleCheckCondition::FlexibleCheckCondition(const Parameters& parameters, SandboxLimits limits)
    : source_(parameters.get<std::string>("predicate")),
      keys_(names_of(parameters.at("input_keys"), "FlexibleCheckCondition", "input_keys", false, true)),
      limits_(limits) {}

StateSpec FlexibleCheckCondition::spec() {
  return {.description =
              "Checks a Lua predicate of several input keys, each a variable under its own name, and "
              "finishes with 'true' or 'false'. Its input keys are the ones 'input_keys' names.",
          .outcomes = {"true", "false"},
          .parameters = {predicate_parameter("a Lua 5.4 expression of the input keys that returns true or false, "
                                             "such as 'distance < range and visible'"),
                         {.name = "input_keys",
                          .type = ParamType::any,
                          .doc = "the input keys, a list of names such as [\"distance\", \"range\"] (or the text "
                                 "\"distance, range\"); each one is a variable of the predicate"}}};
}

StateSpec FlexibleCheckCondition::specialize(const Parameters& parameters) {
  StateSpec s = spec();
  for (auto& k : names_of(parameters.at("input_keys"), "FlexibleCheckCondition", "input_keys", false, true)) {
    s.input_keys.push_back({std::move(k), "a variable of the predicate"});
  }
  return s;
}

void FlexibleCheckCondition::on_start(Context& ctx) {
  if (!expression_) expression_.emplace(ctx.path(), source_, keys_, limits_);
}

Outcome FlexibleCheckCondition::execute(Context& ctx) {
  on_start(ctx);
  std::vector<const Value*> values;
  values.reserve(keys_.size());
  for (const auto& k : keys_) values.push_back(&ctx.get(k));
  return outcome_of(ctx, *expression_, expression_->evaluate(values));
}

}  // namespace tandem::states
