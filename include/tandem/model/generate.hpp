#pragma once
// Synthetic behavior documents of any size, for benchmarks and scaling tests: nested state machines
// of chained states, with transitions, autonomy, remapping, parameters and layout on every state,
// so that loading, checking and building do the work a real document asks of them.

#include <cstddef>
#include <memory>

#include "tandem/core/registry.hpp"
#include "tandem/model/document.hpp"

namespace tandem::model {

/// The name of the one implementation generated documents use ("GeneratedStep").
inline constexpr std::string_view generated_implementation = "GeneratedStep";

/// A document with about `states` states: groups of ten (one state machine holding nine steps), and
/// every tenth group a concurrency container. Every step reads and writes the key "value".
[[nodiscard]] Document generate_document(std::size_t states);

/// The implementation generated documents use: outcomes done/failed, input and output key "value",
/// a number parameter "increment". Its execute adds the increment to "value" and ends with done.
[[nodiscard]] std::shared_ptr<const Implementation> generated_step_implementation();

}  // namespace tandem::model
