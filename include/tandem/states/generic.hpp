#pragma once
// The generic states FlexBE ships, registered under these names:
//   Log, LogKey, Wait, Calculation, FlexibleCalculation, CheckCondition, FlexibleCheckCondition,
//   Decision, OperatorDecision, Input, SetUserdata.
// Their expressions are Lua 5.4 in a sandbox (see expression.hpp).

#include <string>
#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/states/calculation.hpp"
#include "tandem/states/condition.hpp"
#include "tandem/states/decision.hpp"
#include "tandem/states/expression.hpp"
#include "tandem/states/input.hpp"
#include "tandem/states/log.hpp"
#include "tandem/states/userdata.hpp"
#include "tandem/states/wait.hpp"

namespace tandem::states {

struct GenericStateOptions {
  /// Limits of the sandbox of every expression state.
  SandboxLimits limits{};
};

/// Adds every generic state to `registry` (origin "built-in"). Throws LogicError when one of the
/// names is already taken.
void register_generic_states(StateRegistry& registry);
void register_generic_states(StateRegistry& registry, const GenericStateOptions& options);

/// The names register_generic_states adds, in the order above.
[[nodiscard]] std::vector<std::string> generic_state_names();

}  // namespace tandem::states
