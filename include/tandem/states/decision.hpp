#pragma once
// Decision and OperatorDecision: choose among outcomes the behavior author names (FlexBE's
// DecisionState and OperatorDecisionState).

#include <optional>
#include <string>
#include <vector>

#include "tandem/core/state.hpp"
#include "tandem/states/expression.hpp"

namespace tandem::states {

/// Finishes with the outcome whose name expression(x) returns, x being input key `input_value`.
class Decision final : public State {
public:
  explicit Decision(const Parameters& parameters, SandboxLimits limits = {});
  [[nodiscard]] static StateSpec spec();
  /// The interface of an instantiation: the outcomes named by `outcomes`.
  [[nodiscard]] static StateSpec specialize(const Parameters& parameters);

  /// Compiles the expression, naming the state in errors (execute does it if on_start never ran).
  void on_start(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string source_;
  std::vector<std::string> outcomes_;
  SandboxLimits limits_;
  std::optional<Expression> expression_;
};

/// Lets the operator choose one of `outcomes`. With a `suggestion` it returns that outcome at once,
/// so the outcome's autonomy level decides whether the robot takes it alone or asks the operator to
/// confirm; without one it returns nothing and waits until the operator forces an outcome.
class OperatorDecision final : public State {
public:
  explicit OperatorDecision(const Parameters& parameters);
  [[nodiscard]] static StateSpec spec();
  [[nodiscard]] static StateSpec specialize(const Parameters& parameters);

  void on_enter(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string hint_;
  std::string suggestion_;
};

}  // namespace tandem::states
