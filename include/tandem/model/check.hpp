#pragma once
// The consistency checker (paper, Section III.C): finds modelling mistakes before anything reaches
// the robot. It knows the state library, so every instantiation is checked against the interface
// its implementation has with exactly these parameter values (Implementation::instance_spec).
// Every code it reports is described in docs/checks.md.

#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/resolver.hpp"

namespace tandem::model {

struct CheckOptions {
  /// Also check the documents of embedded behaviors (each once), reporting in their own files.
  bool embedded = true;
  /// Report warnings (unreachable states, missing description, ...), not only errors.
  bool warnings = true;
};

/// Every diagnostic for `document`, in document order (embedded behaviors' after the document's).
[[nodiscard]] std::vector<Diagnostic> check(const Document& document, const StateRegistry& registry,
                                            const BehaviorResolver& resolver = no_behaviors(),
                                            const CheckOptions& options = {});

}  // namespace tandem::model
