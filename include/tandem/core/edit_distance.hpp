#pragma once
// The Levenshtein distance of two texts, for "did you mean" suggestions in every component's
// messages (the state registry here, documents and test files in model).

#include <cstddef>
#include <string_view>

namespace tandem {

[[nodiscard]] std::size_t edit_distance(std::string_view a, std::string_view b);

}  // namespace tandem
