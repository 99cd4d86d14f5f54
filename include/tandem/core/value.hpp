#pragma once
// Userdata values and parameter values are JSON values: they cross the link, fill behavior
// documents and reach Lua expressions without conversion.

#include <nlohmann/json.hpp>

namespace tandem {

using Value = nlohmann::json;

/// A short name of the JSON type of `v`, as used in error messages ("number", "text", ...).
[[nodiscard]] const char* type_name(const Value& v) noexcept;

}  // namespace tandem
