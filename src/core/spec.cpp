#include "tandem/core/spec.hpp"

#include <algorithm>
#include <set>

#include "tandem/core/error.hpp"

namespace tandem {

std::optional<std::size_t> StateSpec::outcome_index(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < outcomes.size(); ++i) {
    if (outcomes[i] == name) return i;
  }
  return std::nullopt;
}

const ParameterSpec* StateSpec::parameter(std::string_view name) const noexcept {
  for (const auto& p : parameters) {
    if (p.name == name) return &p;
  }
  return nullptr;
}

bool StateSpec::has_input_key(std::string_view name) const noexcept {
  return std::any_of(input_keys.begin(), input_keys.end(), [&](const KeySpec& k) { return k.name == name; });
}

bool StateSpec::has_output_key(std::string_view name) const noexcept {
  return std::any_of(output_keys.begin(), output_keys.end(), [&](const KeySpec& k) { return k.name == name; });
}

bool is_identifier(std::string_view name) noexcept {
  if (name.empty()) return false;
  const auto alpha = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || c == '_'; };
  if (!alpha(name.front())) return false;
  return std::all_of(name.begin(), name.end(), [&](char c) { return alpha(c) || (c >= '0' && c <= '9'); });
}

namespace {

template <typename Range, typename Name>
void check_names(std::string_view implementation, std::string_view what, const Range& items, Name name_of) {
  std::set<std::string_view> seen;
  for (const auto& item : items) {
    const std::string_view name = name_of(item);
    const std::string where = "state implementation '" + std::string(implementation) + "'";
    if (!is_identifier(name)) {
      throw LogicError(where + " declares the " + std::string(what) + " '" + std::string(name) +
                       "', which is not an identifier: use letters, digits and '_', not starting with a digit");
    }
    if (!seen.insert(name).second) {
      throw LogicError(where + " declares the " + std::string(what) + " '" + std::string(name) +
                       "' twice: give each one a distinct name");
    }
  }
}

}  // namespace

void validate_spec(std::string_view implementation, const StateSpec& spec) {
  const std::string where = "state implementation '" + std::string(implementation) + "'";
  if (!is_identifier(implementation)) {
    throw LogicError(where + " has a name that is not an identifier: use letters, digits and '_'");
  }
  if (spec.outcomes.empty()) {
    throw LogicError(where + " declares no outcome: a state must end with at least one outcome");
  }
  check_names(implementation, "outcome", spec.outcomes, [](const std::string& s) -> std::string_view { return s; });
  if (spec.outcome_index(preempted_outcome)) {
    throw LogicError(where + " declares the outcome 'preempted', which is reserved for preemption: rename it");
  }
  check_names(implementation, "input key", spec.input_keys,
              [](const KeySpec& k) -> std::string_view { return k.name; });
  check_names(implementation, "output key", spec.output_keys,
              [](const KeySpec& k) -> std::string_view { return k.name; });
  check_names(implementation, "parameter", spec.parameters,
              [](const ParameterSpec& p) -> std::string_view { return p.name; });
  for (const auto& p : spec.parameters) {
    const std::string pw = where + ", parameter '" + p.name + "'";
    if (p.type == ParamType::enumeration && p.options.empty()) {
      throw LogicError(pw + " is an enum without options: list the values it may take");
    }
    if (p.min && p.max && *p.min > *p.max) {
      throw LogicError(pw + " has min " + std::to_string(*p.min) + " above max " + std::to_string(*p.max));
    }
    if (p.default_value) {
      if (auto why = parameter_mismatch(p, *p.default_value)) throw LogicError(pw + ": default " + *why);
    }
  }
}

std::optional<std::string> parameter_mismatch(const ParameterSpec& param, const Value& value) {
  const auto limits = [&](double x) -> std::optional<std::string> {
    if (param.min && x < *param.min) return value.dump() + " is below the minimum " + Value(*param.min).dump();
    if (param.max && x > *param.max) return value.dump() + " is above the maximum " + Value(*param.max).dump();
    return std::nullopt;
  };
  switch (param.type) {
    case ParamType::number:
      if (!value.is_number()) return std::string("expects a number, got ") + type_name(value) + " " + value.dump();
      return limits(value.get<double>());
    case ParamType::integer:
      if (!value.is_number_integer()) {
        return std::string("expects an integer, got ") + type_name(value) + " " + value.dump();
      }
      return limits(value.get<double>());
    case ParamType::boolean:
      if (!value.is_boolean())
        return std::string("expects true or false, got ") + type_name(value) + " " + value.dump();
      return std::nullopt;
    case ParamType::text:
      if (!value.is_string()) return std::string("expects a text, got ") + type_name(value) + " " + value.dump();
      return std::nullopt;
    case ParamType::enumeration: {
      if (!value.is_string() ||
          std::find(param.options.begin(), param.options.end(), value.get<std::string>()) == param.options.end()) {
        std::string opts;
        for (const auto& o : param.options) opts += (opts.empty() ? "" : ", ") + o;
        return value.dump() + " is not one of its options (" + opts + ")";
      }
      return std::nullopt;
    }
    case ParamType::any: return std::nullopt;
  }
  return std::nullopt;
}

}  // namespace tandem
