// Names of enumerations as events, documents and the protocol spell them.

#include "tandem/core/behavior.hpp"
#include "tandem/core/command.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/node.hpp"
#include "tandem/core/spec.hpp"
#include "tandem/core/value.hpp"

namespace tandem {

const char* type_name(const Value& v) noexcept {
  switch (v.type()) {
    case Value::value_t::null: return "null";
    case Value::value_t::boolean: return "a bool";
    case Value::value_t::number_integer:
    case Value::value_t::number_unsigned: return "an integer";
    case Value::value_t::number_float: return "a number";
    case Value::value_t::string: return "a text";
    case Value::value_t::array: return "a list";
    case Value::value_t::object: return "a map";
    case Value::value_t::binary: return "binary data";
    case Value::value_t::discarded: return "nothing";
  }
  return "nothing";
}

std::string_view to_string(Severity severity) noexcept {
  switch (severity) {
    case Severity::debug: return "debug";
    case Severity::info: return "info";
    case Severity::warning: return "warning";
    case Severity::error: return "error";
  }
  return "info";
}

std::string_view to_string(EventKind kind) noexcept {
  switch (kind) {
    case EventKind::behavior_started: return "behavior_started";
    case EventKind::behavior_finished: return "behavior_finished";
    case EventKind::behavior_failed: return "behavior_failed";
    case EventKind::behavior_preempted: return "behavior_preempted";
    case EventKind::entered: return "entered";
    case EventKind::exited: return "exited";
    case EventKind::outcome_requested: return "outcome_requested";
    case EventKind::request_withdrawn: return "request_withdrawn";
    case EventKind::outcome_held: return "outcome_held";
    case EventKind::paused: return "paused";
    case EventKind::resumed: return "resumed";
    case EventKind::locked: return "locked";
    case EventKind::unlocked: return "unlocked";
    case EventKind::autonomy_changed: return "autonomy_changed";
    case EventKind::feedback: return "feedback";
    case EventKind::log: return "log";
    case EventKind::input_requested: return "input_requested";
    case EventKind::telemetry: return "telemetry";
  }
  return "log";
}

std::string_view to_string(NodeKind kind) noexcept {
  switch (kind) {
    case NodeKind::state: return "state";
    case NodeKind::state_machine: return "state_machine";
    case NodeKind::concurrency: return "concurrency";
    case NodeKind::priority: return "priority";
  }
  return "state";
}

std::string_view to_string(BehaviorStatus status) noexcept {
  switch (status) {
    case BehaviorStatus::idle: return "idle";
    case BehaviorStatus::running: return "running";
    case BehaviorStatus::finished: return "finished";
    case BehaviorStatus::failed: return "failed";
    case BehaviorStatus::preempted: return "preempted";
    case BehaviorStatus::switched: return "switched";
  }
  return "idle";
}

std::string_view to_string(ParamType type) noexcept {
  switch (type) {
    case ParamType::number: return "number";
    case ParamType::integer: return "integer";
    case ParamType::boolean: return "bool";
    case ParamType::text: return "text";
    case ParamType::enumeration: return "enum";
    case ParamType::any: return "yaml";
  }
  return "yaml";
}

std::optional<ParamType> parse_param_type(std::string_view text) noexcept {
  if (text == "number") return ParamType::number;
  if (text == "integer") return ParamType::integer;
  if (text == "bool") return ParamType::boolean;
  if (text == "text") return ParamType::text;
  if (text == "enum") return ParamType::enumeration;
  if (text == "yaml") return ParamType::any;
  return std::nullopt;
}

std::string_view name_of(const Command& command) noexcept {
  struct Names {
    std::string_view operator()(const command::SetAutonomy&) const { return "autonomy"; }
    std::string_view operator()(const command::Confirm&) const { return "confirm"; }
    std::string_view operator()(const command::Force&) const { return "force"; }
    std::string_view operator()(const command::Lock&) const { return "lock"; }
    std::string_view operator()(const command::Unlock&) const { return "unlock"; }
    std::string_view operator()(const command::Pause&) const { return "pause"; }
    std::string_view operator()(const command::Resume&) const { return "resume"; }
    std::string_view operator()(const command::Repeat&) const { return "repeat"; }
    std::string_view operator()(const command::Preempt&) const { return "preempt"; }
    std::string_view operator()(const command::SetBreakpoint&) const { return "breakpoint"; }
    std::string_view operator()(const command::AnswerInput&) const { return "input"; }
  };
  return std::visit(Names{}, command.action);
}

}  // namespace tandem
