#include "tandem/link/message.hpp"

#include <algorithm>
#include <array>
#include <type_traits>
#include <utility>

namespace tandem::link {
namespace {

template <class T>
struct Tag;
#define TANDEM_LINK_TAG(Type, tag)                         \
  template <>                                              \
  struct Tag<Type> {                                       \
    static constexpr MessageType value = MessageType::tag; \
  }
TANDEM_LINK_TAG(Hello, hello);
TANDEM_LINK_TAG(Start, start);
TANDEM_LINK_TAG(SetAutonomy, autonomy);
TANDEM_LINK_TAG(Confirm, confirm);
TANDEM_LINK_TAG(Force, force);
TANDEM_LINK_TAG(Lock, lock);
TANDEM_LINK_TAG(Unlock, unlock);
TANDEM_LINK_TAG(Pause, pause);
TANDEM_LINK_TAG(Resume, resume);
TANDEM_LINK_TAG(Repeat, repeat);
TANDEM_LINK_TAG(Preempt, preempt);
TANDEM_LINK_TAG(SetBreakpoint, breakpoint);
TANDEM_LINK_TAG(AnswerInput, input);
TANDEM_LINK_TAG(Attach, attach);
TANDEM_LINK_TAG(Sync, sync);
TANDEM_LINK_TAG(StructureRequest, structure_request);
TANDEM_LINK_TAG(UserdataRequest, userdata_request);
TANDEM_LINK_TAG(Switch, switch_);
TANDEM_LINK_TAG(Welcome, welcome);
TANDEM_LINK_TAG(Refusal, refusal);
TANDEM_LINK_TAG(Status, status);
TANDEM_LINK_TAG(Heartbeat, heartbeat);
TANDEM_LINK_TAG(Transition, transition);
TANDEM_LINK_TAG(Entered, entered);
TANDEM_LINK_TAG(OutcomeRequest, request);
TANDEM_LINK_TAG(RequestWithdrawn, withdrawn);
TANDEM_LINK_TAG(OutcomeHeld, held);
TANDEM_LINK_TAG(CommandFeedback, feedback);
TANDEM_LINK_TAG(LogLine, log);
TANDEM_LINK_TAG(InputRequest, input_request);
TANDEM_LINK_TAG(Structure, structure);
TANDEM_LINK_TAG(UserdataValue, userdata);
TANDEM_LINK_TAG(Locked, locked);
TANDEM_LINK_TAG(Unlocked, unlocked);
TANDEM_LINK_TAG(Paused, paused);
TANDEM_LINK_TAG(Resumed, resumed);
TANDEM_LINK_TAG(AutonomyChanged, autonomy_changed);
TANDEM_LINK_TAG(Snapshot, snapshot);
TANDEM_LINK_TAG(Telemetry, telemetry);
#undef TANDEM_LINK_TAG

template <class T>
concept HasCommandId = requires(T t) {
  { t.id } -> std::same_as<CommandId&>;
};

template <std::size_t... I>
constexpr auto all_types(std::index_sequence<I...>) {
  std::array<MessageType, sizeof...(I)> out{Tag<std::variant_alternative_t<I, Message>>::value...};
  std::sort(out.begin(), out.end());
  return out;
}
constexpr auto kAllTypes = all_types(std::make_index_sequence<std::variant_size_v<Message>>{});

template <std::size_t... I>
Message make_of(MessageType type, std::index_sequence<I...>) {
  Message out;
  [[maybe_unused]] const bool found =
      ((Tag<std::variant_alternative_t<I, Message>>::value == type ? (out.emplace<I>(), true) : false) || ...);
  return out;
}

struct Names {
  MessageType type;
  std::string_view name;
};
constexpr std::array kNames{
    Names{MessageType::hello, "hello"},
    Names{MessageType::start, "start"},
    Names{MessageType::autonomy, "autonomy"},
    Names{MessageType::confirm, "confirm"},
    Names{MessageType::force, "force"},
    Names{MessageType::lock, "lock"},
    Names{MessageType::unlock, "unlock"},
    Names{MessageType::pause, "pause"},
    Names{MessageType::resume, "resume"},
    Names{MessageType::repeat, "repeat"},
    Names{MessageType::preempt, "preempt"},
    Names{MessageType::breakpoint, "breakpoint"},
    Names{MessageType::input, "input"},
    Names{MessageType::attach, "attach"},
    Names{MessageType::sync, "sync"},
    Names{MessageType::structure_request, "get_structure"},
    Names{MessageType::userdata_request, "get_userdata"},
    Names{MessageType::switch_, "switch"},
    Names{MessageType::welcome, "welcome"},
    Names{MessageType::refusal, "refusal"},
    Names{MessageType::status, "status"},
    Names{MessageType::heartbeat, "heartbeat"},
    Names{MessageType::transition, "transition"},
    Names{MessageType::entered, "entered"},
    Names{MessageType::request, "request"},
    Names{MessageType::withdrawn, "withdrawn"},
    Names{MessageType::held, "held"},
    Names{MessageType::feedback, "feedback"},
    Names{MessageType::log, "log"},
    Names{MessageType::input_request, "input_request"},
    Names{MessageType::structure, "structure"},
    Names{MessageType::userdata, "userdata"},
    Names{MessageType::locked, "locked"},
    Names{MessageType::unlocked, "unlocked"},
    Names{MessageType::paused, "paused"},
    Names{MessageType::resumed, "resumed"},
    Names{MessageType::autonomy_changed, "autonomy_changed"},
    Names{MessageType::snapshot, "snapshot"},
    Names{MessageType::telemetry, "telemetry"},
};
static_assert(kNames.size() == kAllTypes.size(), "every message type has a name");

constexpr std::array<std::string_view, 14> kFeedbackCodeNames{
    "none",    "malformed",  "unexpected", "role",        "unknown_behavior", "patch",    "version",
    "invalid", "parameters", "busy",       "not_running", "switch_condition", "rejected", "unavailable"};

constexpr std::array<std::string_view, 8> kStatusNames{"ready",  "started",   "running",  "finished",
                                                       "failed", "switching", "switched", "error"};

/// The name of an enumerator numbered as its table (`fallback` beyond it), and back.
template <class E, std::size_t N>
constexpr std::string_view name_in(const std::array<std::string_view, N>& names, E value,
                                   std::string_view fallback) noexcept {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : fallback;
}
template <class E, std::size_t N>
constexpr std::optional<E> parse_in(const std::array<std::string_view, N>& names, std::string_view text) noexcept {
  for (std::size_t i = 0; i < N; ++i) {
    if (names[i] == text) return static_cast<E>(i);
  }
  return std::nullopt;
}

/// A strong 32-bit mix (the finaliser of MurmurHash3), so that summing mixed ids is a good
/// order-independent hash of the set.
constexpr std::uint32_t mix(std::uint32_t h) noexcept {
  h ^= h >> 16;
  h *= 0x85ebca6bu;
  h ^= h >> 13;
  h *= 0xc2b2ae35u;
  h ^= h >> 16;
  return h;
}

}  // namespace

std::string_view to_string(Encoding encoding) noexcept {
  return encoding == Encoding::json ? "json" : "msgpack";
}

std::optional<Encoding> parse_encoding(std::string_view text) noexcept {
  if (text == "json") return Encoding::json;
  if (text == "msgpack") return Encoding::msgpack;
  return std::nullopt;
}

std::string_view to_string(Role role) noexcept {
  switch (role) {
    case Role::observer: return "observer";
    case Role::operator_: return "operator";
    case Role::supervisor: return "supervisor";
  }
  return "observer";
}

std::optional<Role> parse_role(std::string_view text) noexcept {
  if (text == "observer") return Role::observer;
  if (text == "operator") return Role::operator_;
  if (text == "supervisor") return Role::supervisor;
  return std::nullopt;
}

std::string_view to_string(RefusalCode code) noexcept {
  switch (code) {
    case RefusalCode::malformed: return "malformed";
    case RefusalCode::not_hello: return "not_hello";
    case RefusalCode::version: return "version";
    case RefusalCode::token: return "token";
    case RefusalCode::timeout: return "timeout";
    case RefusalCode::busy: return "busy";
  }
  return "malformed";
}

std::string_view to_string(FeedbackCode code) noexcept {
  return name_in(kFeedbackCodeNames, code, "unknown");
}

std::optional<FeedbackCode> parse_feedback_code(std::string_view text) noexcept {
  return parse_in<FeedbackCode>(kFeedbackCodeNames, text);
}

std::string_view to_string(StatusKind kind) noexcept {
  return name_in(kStatusNames, kind, "error");
}

std::optional<StatusKind> parse_status_kind(std::string_view text) noexcept {
  return parse_in<StatusKind>(kStatusNames, text);
}

std::span<const MessageType> all_message_types() noexcept {
  return kAllTypes;
}

MessageType type_of(const Message& message) noexcept {
  return std::visit([](const auto& m) { return Tag<std::decay_t<decltype(m)>>::value; }, message);
}

std::string_view name_of(MessageType type) noexcept {
  for (const auto& n : kNames) {
    if (n.type == type) return n.name;
  }
  return "unknown";
}

std::string_view name_of(const Message& message) noexcept {
  return name_of(type_of(message));
}

std::optional<MessageType> parse_message_type(std::string_view name) noexcept {
  for (const auto& n : kNames) {
    if (n.name == name) return n.type;
  }
  return std::nullopt;
}

std::optional<MessageType> message_type_of_tag(std::uint64_t tag) noexcept {
  for (const auto t : kAllTypes) {
    if (static_cast<std::uint64_t>(t) == tag) return t;
  }
  return std::nullopt;
}

Message make_message(MessageType type) {
  return make_of(type, std::make_index_sequence<std::variant_size_v<Message>>{});
}

std::optional<CommandId> command_id_of(const Message& message) noexcept {
  return std::visit(
      [](const auto& m) -> std::optional<CommandId> {
        if constexpr (HasCommandId<std::decay_t<decltype(m)>>) {
          return m.id;
        } else {
          return std::nullopt;
        }
      },
      message);
}

bool set_command_id(Message& message, CommandId id) noexcept {
  return std::visit(
      [id](auto& m) {
        if constexpr (HasCommandId<std::decay_t<decltype(m)>>) {
          m.id = id;
          return true;
        } else {
          return false;
        }
      },
      message);
}

namespace {
template <class T>
struct IsCommandMessage : std::false_type {};
template <class A>
struct IsCommandMessage<CommandMessage<A>> : std::true_type {};
}  // namespace

std::optional<Command> command_of(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::optional<Command> {
        if constexpr (IsCommandMessage<std::decay_t<decltype(m)>>::value) {
          return Command{m.id, m.action};
        } else {
          return std::nullopt;
        }
      },
      message);
}

Message message_of(const Command& command) {
  return std::visit(
      [&](const auto& action) -> Message {
        return CommandMessage<std::decay_t<decltype(action)>>{command.id, action};
      },
      command.action);
}

std::optional<Message> message_of(const Event& event, BehaviorId behavior, std::string_view name) {
  const auto index = [&]() { return static_cast<std::uint16_t>(std::max(event.outcome, 0)); };
  switch (event.kind) {
    case EventKind::behavior_started: return Status{StatusKind::started, behavior, std::string(name), {}, 0};
    case EventKind::behavior_finished:
      return Status{StatusKind::finished, behavior, std::string(name), std::string(event.outcome_name), 0};
    case EventKind::behavior_preempted:
      return Status{StatusKind::finished, behavior, std::string(name), "preempted", 0};
    case EventKind::behavior_failed: {
      std::string why(event.message);
      if (!event.path.empty() && why.find(event.path) == std::string::npos) {
        why = std::string(event.path) + ": " + why;
      }
      return Status{StatusKind::failed, behavior, std::string(name), std::move(why), 0};
    }
    case EventKind::entered: return Entered{event.state};
    case EventKind::exited:
      if (event.outcome < 0) return std::nullopt;
      return Transition{event.state, index()};
    case EventKind::outcome_requested: return OutcomeRequest{event.state, index(), event.autonomy};
    case EventKind::request_withdrawn: return RequestWithdrawn{event.state};
    case EventKind::outcome_held: return OutcomeHeld{event.state, index()};
    case EventKind::paused: return Paused{};
    case EventKind::resumed: return Resumed{};
    case EventKind::locked: return Locked{event.state};
    case EventKind::unlocked: return Unlocked{event.state};
    case EventKind::autonomy_changed: return AutonomyChanged{event.autonomy};
    case EventKind::feedback:
      // The core's refusals: the command does not apply to the behavior as it is now.
      return CommandFeedback{event.command, event.accepted, std::string(event.message),
                             event.accepted ? FeedbackCode::none : FeedbackCode::rejected};
    case EventKind::log: return LogLine{event.severity, event.state, std::string(event.message)};
    case EventKind::input_requested:
      return InputRequest{event.state, event.data != nullptr ? *event.data : Value::object()};
    case EventKind::telemetry:
      return Telemetry{std::string(event.message), event.data != nullptr ? *event.data : Value()};
  }
  return std::nullopt;
}

std::uint32_t checksum_of(std::span<const StateId> active) noexcept {
  std::uint32_t sum = 0;
  for (const StateId id : active) sum += mix(id ^ 0x9e3779b9u);
  return mix(sum + static_cast<std::uint32_t>(active.size()));
}

}  // namespace tandem::link
