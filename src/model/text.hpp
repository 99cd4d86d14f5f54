#pragma once
// Text for messages, shared by the readers and checkers of behavior documents and test files:
// "did you mean" suggestions and values clipped for a one-line message.

#include <cstddef>
#include <string>
#include <string_view>

#include "tandem/core/edit_distance.hpp"

namespace tandem::model::detail {

/// The Levenshtein distance of two texts.
using tandem::edit_distance;  // one Levenshtein distance, core's

/// The name of `known` closest to `word`, within two edits; "" when none is that close.
template <typename Names>
[[nodiscard]] std::string closest(std::string_view word, const Names& known) {
  std::string best;
  std::size_t best_distance = 3;
  for (const auto& k : known) {
    const std::size_t d = edit_distance(word, k);
    if (d < best_distance) best_distance = d, best = std::string(k);
  }
  return best;
}

/// "a, b, c".
template <typename Names>
[[nodiscard]] std::string join(const Names& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += n;
  }
  return out;
}

/// "'colour' is not a key of a state: did you mean 'color'?", or with the known keys listed when
/// none is close.
template <typename Names>
[[nodiscard]] std::string unknown_key_message(std::string_view key, std::string_view in, const Names& known) {
  const std::string best = closest(key, known);
  return "'" + std::string(key) + "' is not a key of " + std::string(in) +
         (best.empty() ? " (known: " + join(known) + ")" : ": did you mean '" + best + "'?");
}

/// At most `n` bytes of `text`, not cutting a UTF-8 character in two ("..." when clipped).
[[nodiscard]] std::string clip(std::string_view text, std::size_t n);

}  // namespace tandem::model::detail
