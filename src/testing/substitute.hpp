#pragma once
// Substitutes (docs/behavior-tests.md, "Substitutes"): states of a built tree replaced, before the
// behavior is assembled, by a state that has the interface of what it replaces and returns what the
// test file scripts.

#include <memory>
#include <set>
#include <string>
#include <vector>

#include "tandem/core/node.hpp"
#include "tandem/testing/test_file.hpp"

namespace tandem::testing::detail {

/// The paths of the active substitutes whose entry returns nothing: only the operator moves them on.
using Waiting = std::set<std::string>;

/// Replaces, in the tree under `root`, the state at each substitute's path and every state of
/// each substitute's implementation (a path wins over an implementation). `used[i]` is set when
/// substitute i replaced something. Returns what does not fit (an outcome the replaced state does
/// not have, a key it does not write), as diagnostics in `file`. The substitutes keep `waiting` up to date.
[[nodiscard]] std::vector<Diagnostic> apply_substitutes(Container& root, const std::vector<Substitute>& substitutes,
                                                        const std::string& file, std::vector<bool>& used,
                                                        const std::shared_ptr<Waiting>& waiting);

/// The state paths of the tree under `root`, for messages ("its states: ...").
[[nodiscard]] std::vector<std::string> state_paths(const Container& root);

}  // namespace tandem::testing::detail
