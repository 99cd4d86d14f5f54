#pragma once
// Runtime modification B -> B' (paper, Sections V.B and VI; DESIGN.md section 3 "switch").
// B' is built apart from B (another thread may build it while B keeps ticking); at a tick
// boundary, `switch_behavior` moves the running state of B into B': every active State object
// keeps running (no on_exit, no on_enter, its work in flight continues), the lock and any held
// outcome stay, userdata is carried over by key, and keys new in B' keep their defaults.
// Any refusal leaves B untouched and says which condition failed, where, and why.

#include <optional>
#include <string>

#include "tandem/core/behavior.hpp"

namespace tandem {

struct SwitchRefusal {
  std::string condition;  ///< "running", "lock", "active_path", "locked_unchanged", "defaults", "start"
  std::string path;       ///< the state the refusal is about ("" when none)
  std::string message;    ///< a sentence saying what is wrong and what to do
};

/// Why `next` cannot take over from `running`, or nullopt when it can. `next` must not be started.
[[nodiscard]] std::optional<SwitchRefusal> check_switch(const Behavior& running, const Behavior& next);

/// Checks, then calls on_start of the states new in `next`, then moves the running state over.
/// On success `running` has status `switched` (its states that did not move got on_stop) and
/// `next` is running; on refusal neither changed (states started in `next` got on_stop again).
[[nodiscard]] std::optional<SwitchRefusal> switch_behavior(Behavior& running, Behavior& next);

}  // namespace tandem
