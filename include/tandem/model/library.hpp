#pragma once
// The state library as JSON, for the editor and `tandem states --json`: every implementation with
// its full declaration, where it came from, and whether its interface depends on its parameters.
//
//   {"format": 1,
//    "states": [{"name": "Wait", "description": "...", "origin": "built-in", "parameter_dependent": false,
//                "parameters": [{"name": "seconds", "type": "number", "required": false, "default": 1.0,
//                                "doc": "...", "min": 0.0, "max": 1e9}],
//                "outcomes": ["done"], "input_keys": [], "output_keys": []}, ...]}
//
// A parameter has "default" only when it has one ("required" says so), "min"/"max" only when set,
// "options" only for enums. Keys are {"name", "doc"}. States are sorted by name.

#include "tandem/core/registry.hpp"
#include "tandem/core/value.hpp"

namespace tandem::model {

/// The version of the layout above; it grows when fields are added.
inline constexpr int library_format = 1;

[[nodiscard]] Value parameter_to_json(const ParameterSpec& parameter);
/// description, parameters, outcomes, input_keys, output_keys.
[[nodiscard]] Value spec_to_json(const StateSpec& spec);
/// spec_to_json of its declaration plus name, origin and parameter_dependent.
[[nodiscard]] Value implementation_to_json(const Implementation& implementation);
/// {"format", "states": [...]} for every implementation in `registry`.
[[nodiscard]] Value library_to_json(const StateRegistry& registry);

/// The interface of one instantiation, for an editor that shows a parameter-dependent state with
/// its actual outcomes and keys: `given` is checked and completed with defaults, then specialized.
/// Throws LogicError when the values do not fit the declaration or the state rejects them.
[[nodiscard]] Value instance_to_json(const Implementation& implementation, const Parameters& given);

}  // namespace tandem::model
