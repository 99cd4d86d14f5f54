#pragma once
// Everything that happens in a running behavior is reported as an Event to its observers: the
// link, the recorder, the terminal and the tests all listen the same way. Events are delivered
// synchronously on the tick thread; string views point into the behavior or into a temporary and
// are valid only during the call, so an observer copies what it keeps.

#include <cstdint>
#include <string_view>

#include "tandem/core/autonomy.hpp"
#include "tandem/core/clock.hpp"
#include "tandem/core/value.hpp"

namespace tandem {

/// Stable numeric id of a state path: FNV-1a of the path text, so that it is the same in every run
/// and in every version of a behavior that keeps the path. The link sends ids, never names.
using StateId = std::uint32_t;
[[nodiscard]] constexpr StateId state_id_of(std::string_view path) noexcept {
  std::uint32_t h = 2166136261u;
  for (const char c : path) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 16777619u;
  }
  return h;
}

using CommandId = std::uint64_t;

enum class Severity : std::uint8_t { debug, info, warning, error };
[[nodiscard]] std::string_view to_string(Severity severity) noexcept;

enum class EventKind : std::uint8_t {
  behavior_started,   ///< on_start ran for every state
  behavior_finished,  ///< outcome: index into the root's outcomes; outcome_name is set
  behavior_failed,    ///< message says why, path names the state
  behavior_preempted,
  entered,            ///< on_enter ran
  exited,             ///< on_exit ran; outcome >= 0 when the state left with that outcome (a transition)
  outcome_requested,  ///< a returned outcome waits for the operator (autonomy gate or breakpoint)
  request_withdrawn,  ///< the state no longer returns the requested outcome
  outcome_held,       ///< a lock holds the outcome; the state stays active
  paused,
  resumed,
  locked,
  unlocked,
  autonomy_changed,
  feedback,         ///< command: the command's id; accepted; message: the reason when refused
  log,              ///< severity, message
  input_requested,  ///< an input state asks the operator for data; data: the request
  telemetry,        ///< a state published the latest value of a topic; message: the topic, data: the value
};
[[nodiscard]] std::string_view to_string(EventKind kind) noexcept;

struct Event {
  EventKind kind{};
  Time time{};
  StateId state = 0;      ///< 0 when the event concerns no state
  std::string_view path;  ///< the state's path, "" when none
  int outcome = -1;       ///< outcome index, -1 when none
  std::string_view outcome_name;
  Autonomy autonomy = Autonomy::off;  ///< autonomy_changed: the new level; outcome_requested: the required level
  CommandId command = 0;
  bool accepted = false;
  Severity severity = Severity::info;
  std::string_view message;
  const Value* data = nullptr;
};

class Observer {
public:
  virtual ~Observer() = default;
  virtual void on_event(const Event& event) = 0;
};

}  // namespace tandem
