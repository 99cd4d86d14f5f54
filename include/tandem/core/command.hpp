#pragma once
// Operator commands. They are queued and applied at the next tick boundary, so a run is
// deterministic given the same inputs, clock and command times. Every command gets exactly one
// feedback event: accepted, or refused with the reason. An empty path means "the obvious target":
// the active leaf, or the only pending request.

#include <string>
#include <variant>

#include "tandem/core/autonomy.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/value.hpp"

namespace tandem::command {

struct SetAutonomy {
  Autonomy level = Autonomy::off;
};
/// Confirms a pending outcome request. When `outcome` is given it must still be the requested
/// one: a request that changed while the confirmation travelled is not confirmed blindly.
struct Confirm {
  std::string path;
  std::string outcome;
};
/// Takes `outcome` of the active state at `path` at once, bypassing the autonomy gate.
struct Force {
  std::string outcome;
  std::string path;
};
struct Lock {
  std::string path;
};
struct Unlock {
  std::string path;
};
struct Pause {};
struct Resume {};
struct Repeat {
  std::string path;
};
struct Preempt {};
struct SetBreakpoint {
  std::string path;
  bool enabled = true;
};
/// Answers an operator input request of the input state at `path`.
struct AnswerInput {
  std::string path;
  Value value;
};

}  // namespace tandem::command

namespace tandem {

struct Command {
  CommandId id = 0;
  std::variant<command::SetAutonomy, command::Confirm, command::Force, command::Lock, command::Unlock, command::Pause,
               command::Resume, command::Repeat, command::Preempt, command::SetBreakpoint, command::AnswerInput>
      action;
};

/// The command's name as the protocol spells it ("autonomy", "confirm", "force", ...).
[[nodiscard]] std::string_view name_of(const Command& command) noexcept;

}  // namespace tandem
