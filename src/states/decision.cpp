#include "tandem/states/decision.hpp"

#include <algorithm>

#include "tandem/core/error.hpp"
#include "tandem/states/calculation.hpp"

namespace tandem::states {

namespace {

std::string listed(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out;
}

ParameterSpec outcomes_parameter(std::string doc) {
  return {.name = "outcomes", .type = ParamType::any, .doc = std::move(doc)};
}

}  // namespace

// ---- Decision ----

Decision::Decision(const Parameters& parameters, SandboxLimits limits)
    : source_(parameters.get<std::string>("expression")),
      outcomes_(names_of(parameters.at("outcomes"), "Decision", "outcomes", true, false)),
      limits_(limits) {}

StateSpec Decision::spec() {
  return {.description =
              "Chooses its outcome with a Lua expression of x, the value of 'input_value', that returns "
              "the outcome's name. Its outcomes are the ones 'outcomes' names.",
          .outcomes = {"low", "high"},
          .input_keys = {{"input_value", "the value the expression sees as x"}},
          .parameters = {outcomes_parameter("the outcomes to choose from, a list of names such as [\"low\", "
                                            "\"high\"] (or the text \"low, high\")"),
                         {.name = "expression",
                          .type = ParamType::text,
                          .doc = "a Lua 5.4 expression of x that returns the name of an outcome, such as "
                                 "'x < 20 and \"low\" or \"high\"'"}}};
}

StateSpec Decision::specialize(const Parameters& parameters) {
  StateSpec s = spec();
  s.outcomes = names_of(parameters.at("outcomes"), "Decision", "outcomes", true, false);
  return s;
}

void Decision::on_start(Context& ctx) {
  if (!expression_) expression_.emplace(ctx.path(), source_, std::vector<std::string>{"x"}, limits_);
}

Outcome Decision::execute(Context& ctx) {
  on_start(ctx);
  const Value& x = ctx.get("input_value");
  const Value result = expression_->evaluate({&x});
  if (!result.is_string()) {
    throw RuntimeError(ctx.path(), "expression " + expression_->quoted() + " returned " + type_name(result) + " " +
                                       result.dump() + ", but it must return the name of an outcome (" +
                                       listed(outcomes_) + ")");
  }
  const auto& name = result.get_ref<const std::string&>();
  if (std::find(outcomes_.begin(), outcomes_.end(), name) == outcomes_.end()) {
    throw RuntimeError(ctx.path(), "expression " + expression_->quoted() + " returned '" + name +
                                       "', which is not one of its outcomes (" + listed(outcomes_) + ")");
  }
  return ctx.outcome(name);
}

// ---- OperatorDecision ----

OperatorDecision::OperatorDecision(const Parameters& parameters)
    : hint_(parameters.get<std::string>("hint")), suggestion_(parameters.get<std::string>("suggestion")) {}

StateSpec OperatorDecision::spec() {
  return {.description =
              "Lets the operator choose the outcome. With a suggestion, it returns the suggested outcome "
              "at once and that outcome's autonomy level decides: the robot takes it alone, or asks "
              "the operator to confirm or pick another. Without one, it waits until the operator "
              "forces an outcome. Give every outcome but the suggestion the autonomy level 'full'.",
          .outcomes = {"continue", "abort"},
          .parameters = {outcomes_parameter("the outcomes the operator chooses from, a list of names such as "
                                            "[\"continue\", \"abort\"] (or the text \"continue, abort\")"),
                         {.name = "hint",
                          .type = ParamType::text,
                          .default_value = "",
                          .doc = "what the operator should decide, logged when the state is entered"},
                         {.name = "suggestion",
                          .type = ParamType::text,
                          .default_value = "",
                          .doc = "the outcome the robot suggests, one of 'outcomes'; empty: no suggestion, the "
                                 "operator decides"}}};
}

StateSpec OperatorDecision::specialize(const Parameters& parameters) {
  StateSpec s = spec();
  s.outcomes = names_of(parameters.at("outcomes"), "OperatorDecision", "outcomes", true, false);
  const auto suggestion = parameters.get<std::string>("suggestion");
  if (!suggestion.empty() && std::find(s.outcomes.begin(), s.outcomes.end(), suggestion) == s.outcomes.end()) {
    throw LogicError("OperatorDecision, parameter 'suggestion': '" + suggestion + "' is not one of its outcomes (" +
                     listed(s.outcomes) + ")");
  }
  return s;
}

void OperatorDecision::on_enter(Context& ctx) {
  if (!hint_.empty()) ctx.log(Severity::info, hint_);
}

Outcome OperatorDecision::execute(Context& ctx) {
  return suggestion_.empty() ? Outcome::none() : ctx.outcome(suggestion_);
}

}  // namespace tandem::states
