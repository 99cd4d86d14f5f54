#pragma once
// CheckCondition and FlexibleCheckCondition: branch on a Lua predicate (FlexBE's
// CheckConditionState and FlexibleCheckConditionState).

#include <optional>
#include <string>
#include <vector>

#include "tandem/core/state.hpp"
#include "tandem/states/expression.hpp"

namespace tandem::states {

/// Outcome `true` or `false`: predicate(x), where x is the value of input key `input_value`.
class CheckCondition final : public State {
public:
  explicit CheckCondition(const Parameters& parameters, SandboxLimits limits = {});
  [[nodiscard]] static StateSpec spec();

  /// Compiles the expression, naming the state in errors (execute does it if on_start never ran).
  void on_start(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string source_;
  SandboxLimits limits_;
  std::optional<Expression> expression_;
};

/// Outcome `true` or `false`: predicate(k1, k2, ...) over the input keys named by `input_keys`.
class FlexibleCheckCondition final : public State {
public:
  explicit FlexibleCheckCondition(const Parameters& parameters, SandboxLimits limits = {});
  [[nodiscard]] static StateSpec spec();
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

}  // namespace tandem::states
