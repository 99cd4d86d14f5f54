#pragma once
// Document -> runtime behavior of the core (StateMachineBuilder / ConcurrencyBuilder). Building
// assumes a document that passed the checker; it still refuses what it cannot build, with a
// LogicError naming the state path and the place in the file.

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tandem/core/behavior.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/resolver.hpp"

namespace tandem::model {

struct BuildOptions {
  /// Values of the behavior's parameters; the others take their defaults.
  std::vector<std::pair<std::string, Value>> parameters{};
  /// Values of the behavior's input keys (they override the default userdata).
  std::vector<std::pair<std::string, Value>> inputs{};
  Autonomy autonomy = Autonomy::high;
  /// Paths of states whose every outcome waits for the operator.
  std::vector<std::string> breakpoints{};
};

/// The root container of `document`, with behavior parameter values `parameters` (checked against
/// their declarations; defaults fill the others). Throws LogicError on anything it cannot build.
[[nodiscard]] std::unique_ptr<tandem::Container> build_container(
    const Document& document, const StateRegistry& registry, const BehaviorResolver& resolver,
    const std::vector<std::pair<std::string, Value>>& parameters);

/// The runnable behavior of `document`, named after it. Throws LogicError on anything it cannot build.
[[nodiscard]] std::unique_ptr<Behavior> build_behavior(const Document& document, const StateRegistry& registry,
                                                       const BehaviorResolver& resolver = no_behaviors(),
                                                       BuildOptions options = {});

/// The resolved values of the behavior's parameters: given ones checked against their declarations,
/// defaults for the others. Throws LogicError for an unknown name, a value that does not fit, or a
/// parameter with neither value nor default.
[[nodiscard]] std::vector<std::pair<std::string, Value>> resolve_behavior_parameters(
    const Document& document, const std::vector<std::pair<std::string, Value>>& given);

}  // namespace tandem::model
