#pragma once
// The static interface of a state implementation (paper, Section IV: a state s in S with outcomes
// s_Oc, input keys s_I and output keys s_O), plus typed parameters. The editor, the checker and the
// builder all work from this declaration, so it is validated once, when the state is registered.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/value.hpp"

namespace tandem {

/// The outcome every state may end with when the behavior is preempted. States may not declare it.
inline constexpr std::string_view preempted_outcome = "preempted";

enum class ParamType { number, integer, boolean, text, enumeration, any };

[[nodiscard]] std::string_view to_string(ParamType type) noexcept;
[[nodiscard]] std::optional<ParamType> parse_param_type(std::string_view text) noexcept;

struct ParameterSpec {
  std::string name{};
  ParamType type = ParamType::any;
  std::optional<Value> default_value{};  ///< none: the instantiation must give a value
  std::string doc{};
  std::optional<double> min{};  ///< number / integer only
  std::optional<double> max{};
  std::vector<std::string> options{};  ///< enumeration only
};

struct KeySpec {
  std::string name{};
  std::string doc{};
};

struct StateSpec {
  std::string description{};
  std::vector<std::string> outcomes{};
  std::vector<KeySpec> input_keys{};
  std::vector<KeySpec> output_keys{};
  std::vector<ParameterSpec> parameters{};

  [[nodiscard]] std::optional<std::size_t> outcome_index(std::string_view name) const noexcept;
  [[nodiscard]] const ParameterSpec* parameter(std::string_view name) const noexcept;
  [[nodiscard]] bool has_input_key(std::string_view name) const noexcept;
  [[nodiscard]] bool has_output_key(std::string_view name) const noexcept;
};

/// Throws LogicError naming `implementation` and saying what to fix when the declaration is
/// nonsense: no outcome, the reserved outcome, empty or duplicate names, a bad parameter.
void validate_spec(std::string_view implementation, const StateSpec& spec);

/// Why `value` does not fit `param` (wrong type, outside min/max, not an option), or nullopt.
[[nodiscard]] std::optional<std::string> parameter_mismatch(const ParameterSpec& param, const Value& value);

/// True when `name` is a C-like identifier: what state, key and parameter names must be.
[[nodiscard]] bool is_identifier(std::string_view name) noexcept;

}  // namespace tandem
