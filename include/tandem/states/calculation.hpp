#pragma once
// Calculation and FlexibleCalculation: compute a userdata value with a Lua expression (FlexBE's
// CalculationState and FlexibleCalculationState).

#include <optional>
#include <string>
#include <vector>

#include "tandem/core/state.hpp"
#include "tandem/states/expression.hpp"

namespace tandem::states {

/// output_value = expression(x), where x is the value of input key `input_value`.
class Calculation final : public State {
public:
  explicit Calculation(const Parameters& parameters, SandboxLimits limits = {});
  [[nodiscard]] static StateSpec spec();

  /// Compiles the expression, naming the state in errors (execute does it if on_start never ran).
  void on_start(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string source_;
  SandboxLimits limits_;
  std::optional<Expression> expression_;
};

/// output_value = expression(k1, k2, ...), where each input key named by `input_keys` is a
/// variable of the expression under its own name.
class FlexibleCalculation final : public State {
public:
  explicit FlexibleCalculation(const Parameters& parameters, SandboxLimits limits = {});
  [[nodiscard]] static StateSpec spec();
  /// The interface of an instantiation: one input key per name in `input_keys`.
  [[nodiscard]] static StateSpec specialize(const Parameters& parameters);

  /// Compiles the expression, naming the state in errors (execute does it if on_start never ran).
  void on_start(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string source_;
  std::vector<std::string> keys_;
  SandboxLimits limits_;
  std::optional<Expression> expression_;
};

/// The names a list parameter holds: a JSON array of texts, or one text of names separated by
/// commas. Throws LogicError naming `implementation` and `parameter` when a name is not a Lua name
/// (when `lua_names`) or an identifier, or appears twice, or (when `non_empty`) there is none.
[[nodiscard]] std::vector<std::string> names_of(const Value& value, const std::string& implementation,
                                                const std::string& parameter, bool non_empty, bool lua_names);

}  // namespace tandem::states
