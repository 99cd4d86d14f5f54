#pragma once
// YAML 1.2 core-schema scalars, shared by the reader and the writer so that what one writes plain
// the other reads back as the same value.

#include <string>
#include <string_view>

#include "tandem/core/value.hpp"

namespace tandem::model::detail {

/// Whether a plain (unquoted) scalar is null: empty, ~, null, Null or NULL.
[[nodiscard]] bool is_plain_null(std::string_view text) noexcept;
/// The value of a plain (unquoted) scalar: null, bool, integer, float or text.
[[nodiscard]] Value resolve_plain(std::string_view text);

/// Appends `text` as a YAML scalar: plain when it reads back as the same text, else double-quoted.
/// With `block_indent` >= 0, text of several lines becomes a literal block indented that far.
void append_string(std::string& out, std::string_view text, int block_indent = -1);

/// Appends a number so that it reads back as the same number (shortest round-trip form, .inf and
/// .nan). With `keep_float`, a whole number gets ".0" so that it reads back as a float, not an integer.
void append_double(std::string& out, double value, bool keep_float);

/// Index of the first byte that is not valid UTF-8, or npos.
[[nodiscard]] std::size_t invalid_utf8(std::string_view text) noexcept;

}  // namespace tandem::model::detail
