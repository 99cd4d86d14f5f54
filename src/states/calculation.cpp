#include "tandem/states/calculation.hpp"

#include <algorithm>

#include "tandem/core/error.hpp"

namespace tandem::states {

namespace {

std::string trimmed(std::string_view s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string_view::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return std::string(s.substr(first, last - first + 1));
}

ParameterSpec expression_parameter(std::string name, std::string doc) {
  return {.name = std::move(name), .type = ParamType::text, .doc = std::move(doc)};
}

ParameterSpec input_keys_parameter() {
  return {.name = "input_keys",
          .type = ParamType::any,
          .doc =
              "the input keys, a list of names such as [\"a\", \"b\"] (or the text \"a, b\"); each one is a "
              "variable of the expression under its own name"};
}

std::vector<KeySpec> keys_named(const std::vector<std::string>& names) {
  std::vector<KeySpec> keys;
  keys.reserve(names.size());
  for (const auto& n : names) keys.push_back({n, "a variable of the expression"});
  return keys;
}

}  // namespace

std::vector<std::string> names_of(const Value& value, const std::string& implementation, const std::string& parameter,
                                  bool non_empty, bool lua_names) {
  const std::string where = implementation + ", parameter '" + parameter + "'";
  std::vector<std::string> names;
  if (value.is_array()) {
    for (const auto& item : value) {
      if (!item.is_string()) {
        throw LogicError(where + " lists " + std::string(type_name(item)) + " " + item.dump() +
                         ": it must be a list of names, such as [\"a\", \"b\"]");
      }
      names.push_back(trimmed(item.get<std::string>()));
    }
  } else if (value.is_string()) {
    const std::string& text = value.get_ref<const std::string&>();
    std::size_t start = 0;
    while (start <= text.size()) {
      const auto comma = std::min(text.find(',', start), text.size());
      std::string name = trimmed(std::string_view(text).substr(start, comma - start));
      if (!name.empty()) names.push_back(std::move(name));
      start = comma + 1;
    }
  } else {
    throw LogicError(where + " holds " + std::string(type_name(value)) + " " + value.dump() +
                     ": it must be a list of names, such as [\"a\", \"b\"]");
  }
  for (std::size_t i = 0; i < names.size(); ++i) {
    const auto& n = names[i];
    if (lua_names ? !Expression::is_lua_name(n) : !is_identifier(n)) {
      throw LogicError(where + " names '" + n + "', which is not " +
                       (lua_names ? "a Lua variable name: use letters, digits and '_', and no Lua keyword"
                                  : "an identifier: use letters, digits and '_', not starting with a digit"));
    }
    if (std::find(names.begin(), names.begin() + static_cast<std::ptrdiff_t>(i), n) !=
        names.begin() + static_cast<std::ptrdiff_t>(i)) {
      throw LogicError(where + " names '" + n + "' twice");
    }
  }
  if (non_empty && names.empty()) throw LogicError(where + " is empty: name at least one");
  return names;
}

// ---- Calculation ----

Calculation::Calculation(const Parameters& parameters, SandboxLimits limits)
    : source_(parameters.get<std::string>("expression")), limits_(limits) {}

StateSpec Calculation::spec() {
  return {.description =
              "Computes a userdata value with a Lua expression of x, the value of 'input_value', and "
              "writes it to 'output_value'; then finishes with 'done'.",
          .outcomes = {"done"},
          .input_keys = {{"input_value", "the value the expression sees as x"}},
          .output_keys = {{"output_value", "the expression's result"}},
          .parameters = {expression_parameter(
              "expression",
              "a Lua 5.4 expression of x, such as 'x * 2' or '{x.x + 1, x.y}', or statements ending in "
              "'return ...'; lists and objects convert to and from Lua tables")}};
}

void Calculation::on_start(Context& ctx) {
  if (!expression_) expression_.emplace(ctx.path(), source_, std::vector<std::string>{"x"}, limits_);
}

Outcome Calculation::execute(Context& ctx) {
  on_start(ctx);
  const Value& x = ctx.get("input_value");
  ctx.set("output_value", expression_->evaluate({&x}));
  return ctx.outcome("done");
}

// ---- FlexibleCalculation ----

FlexibleCalculation::FlexibleCalculation(const Parameters& parameters, SandboxLimits limits)
    : source_(parameters.get<std::string>("expression")),
      keys_(names_of(parameters.at("input_keys"), "FlexibleCalculation", "input_keys", false, true)),
      limits_(limits) {}

StateSpec FlexibleCalculation::spec() {
  return {.description =
              "Computes a userdata value with a Lua expression of several input keys, each a variable "
              "under its own name, and writes it to 'output_value'; then finishes with 'done'. Its "
              "input keys are the ones 'input_keys' names.",
          .outcomes = {"done"},
          .output_keys = {{"output_value", "the expression's result"}},
          .parameters = {expression_parameter("expression",
                                              "a Lua 5.4 expression of the input keys, such as 'a + b' or "
                                              "'math.sqrt(dx^2 + dy^2)', or statements ending in 'return ...'"),
                         input_keys_parameter()}};
}

StateSpec FlexibleCalculation::specialize(const Parameters& parameters) {
  StateSpec s = spec();
  s.input_keys = keys_named(names_of(parameters.at("input_keys"), "FlexibleCalculation", "input_keys", false, true));
  return s;
}

void FlexibleCalculation::on_start(Context& ctx) {
  if (!expression_) expression_.emplace(ctx.path(), source_, keys_, limits_);
}

Outcome FlexibleCalculation::execute(Context& ctx) {
  on_start(ctx);
  std::vector<const Value*> values;
  values.reserve(keys_.size());
  for (const auto& k : keys_) values.push_back(&ctx.get(k));
  ctx.set("output_value", expression_->evaluate(values));
  return ctx.outcome("done");
}

}  // namespace tandem::states
