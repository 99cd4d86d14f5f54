#pragma once
// The operator protocol (docs/protocol.md): every message an operator station and a robot
// exchange, as plain C++ structs in one std::variant. The robot sends ids and outcome indices,
// never names or structure unless asked, so that a transition costs a few bytes on a thin link.
//
// Operator -> robot: hello, then commands. Every command carries a command id, chosen by the
// client, unique per robot and below 2^53 (so that JavaScript can carry it), never 0; the robot
// answers every command with exactly one CommandFeedback, and applies a retransmitted one once.
// Robot -> operator: welcome or refusal, then status, events, feedback and replies.

#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <tuple>
#include <variant>
#include <vector>

#include "tandem/core/autonomy.hpp"
#include "tandem/core/command.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/value.hpp"

namespace tandem::link {

/// Exchanged in hello and welcome; a robot refuses any other version. 2: feedback carries a
/// refusal code, a started status the autonomy level the behavior starts with.
inline constexpr std::uint32_t protocol_version = 2;
/// Command ids stay below 2^53 so that a browser's numbers carry them exactly.
inline constexpr CommandId max_command_id = (CommandId{1} << 53) - 1;

/// Identifies one running version of a behavior: a start or a switch gives a new id.
using BehaviorId = std::uint32_t;
/// Identifies one connection of one client, as the robot numbers them.
using SessionId = std::uint64_t;

enum class Encoding : std::uint8_t { json = 0, msgpack = 1 };
[[nodiscard]] std::string_view to_string(Encoding encoding) noexcept;
[[nodiscard]] std::optional<Encoding> parse_encoding(std::string_view text) noexcept;

/// What a client may do (paper, Section III.A): an observer sees everything and commands
/// nothing; an operator adjusts autonomy and answers the robot; a supervisor also starts,
/// locks and switches behaviors. Ordered: each role may do what the ones before it may.
enum class Role : std::uint8_t { observer = 0, operator_ = 1, supervisor = 2 };
[[nodiscard]] std::string_view to_string(Role role) noexcept;
/// "observer", "operator", "supervisor"; nullopt for anything else.
[[nodiscard]] std::optional<Role> parse_role(std::string_view text) noexcept;

// ---------------------------------------------------------------------------------------------
// Operator -> robot

struct Hello {
  std::uint32_t version = protocol_version;
  std::string token;
  std::string client;                     ///< the client's own name, for logs ("tandem op", "ocs")
  Encoding encoding = Encoding::msgpack;  ///< what the robot sends this client from now on
  friend bool operator==(const Hello&, const Hello&) = default;
};

/// A JSON Patch (RFC 6902): an array of operations against a base document.
struct Patch {
  Value operations = Value::array();
  friend bool operator==(const Patch&, const Patch&) = default;
};
/// A whole behavior document (the parsed tree of its YAML or JSON text).
struct Document {
  Value content = Value::object();
  friend bool operator==(const Document&, const Document&) = default;
};
/// How the operator's version of a document reaches the robot for a start: nothing (the robot's
/// own version is the one wanted), a patch against the robot's version, or the whole document.
using StartRevision = std::variant<std::monostate, Patch, Document>;
/// How a new version B' reaches the robot for a switch: a patch against the running version,
/// or the whole document.
using SwitchRevision = std::variant<Patch, Document>;

struct Start {
  CommandId id = 0;
  std::string behavior;  ///< the name of the behavior in the robot's library
  std::string hash;      ///< the hash of the document wanted; the robot verifies it ("" : any)
  StartRevision revision;
  Value parameters = Value::object();  ///< parameter name -> value
  Value inputs = Value::object();      ///< input key -> value; overrides the root's defaults
  std::optional<Autonomy> autonomy;    ///< initial level; the robot's default when none
  friend bool operator==(const Start&, const Start&) = default;
};

namespace detail {
[[nodiscard]] inline auto tie(const command::SetAutonomy& c) noexcept {
  return std::tie(c.level);
}
[[nodiscard]] inline auto tie(const command::Confirm& c) noexcept {
  return std::tie(c.path, c.outcome);
}
[[nodiscard]] inline auto tie(const command::Force& c) noexcept {
  return std::tie(c.outcome, c.path);
}
[[nodiscard]] inline auto tie(const command::Lock& c) noexcept {
  return std::tie(c.path);
}
[[nodiscard]] inline auto tie(const command::Unlock& c) noexcept {
  return std::tie(c.path);
}
[[nodiscard]] inline auto tie(const command::Pause&) noexcept {
  return std::tie();
}
[[nodiscard]] inline auto tie(const command::Resume&) noexcept {
  return std::tie();
}
[[nodiscard]] inline auto tie(const command::Repeat& c) noexcept {
  return std::tie(c.path);
}
[[nodiscard]] inline auto tie(const command::Preempt&) noexcept {
  return std::tie();
}
[[nodiscard]] inline auto tie(const command::SetBreakpoint& c) noexcept {
  return std::tie(c.path, c.enabled);
}
[[nodiscard]] inline auto tie(const command::AnswerInput& c) noexcept {
  return std::tie(c.path, c.value);
}
}  // namespace detail

/// One of the core's operator commands (tandem/core/command.hpp) with its command id.
template <class Action>
struct CommandMessage {
  CommandId id = 0;
  Action action{};
  friend bool operator==(const CommandMessage& a, const CommandMessage& b) {
    return a.id == b.id && detail::tie(a.action) == detail::tie(b.action);
  }
};
using SetAutonomy = CommandMessage<command::SetAutonomy>;
using Confirm = CommandMessage<command::Confirm>;
using Force = CommandMessage<command::Force>;
using Lock = CommandMessage<command::Lock>;
using Unlock = CommandMessage<command::Unlock>;
using Pause = CommandMessage<command::Pause>;
using Resume = CommandMessage<command::Resume>;
using Repeat = CommandMessage<command::Repeat>;
using Preempt = CommandMessage<command::Preempt>;
using SetBreakpoint = CommandMessage<command::SetBreakpoint>;
using AnswerInput = CommandMessage<command::AnswerInput>;

/// Join the running behavior: the robot answers with a Snapshot (and the pending requests).
struct Attach {
  CommandId id = 0;
  friend bool operator==(const Attach&, const Attach&) = default;
};
/// Re-synchronise a mirror that saw a heartbeat checksum it did not expect: answered by a Snapshot.
struct Sync {
  CommandId id = 0;
  friend bool operator==(const Sync&, const Sync&) = default;
};
/// Ask for the running behavior's document: answered by a Structure.
struct StructureRequest {
  CommandId id = 0;
  friend bool operator==(const StructureRequest&, const StructureRequest&) = default;
};
/// Read one userdata key as the state or container at `path` sees it: answered by a UserdataValue.
struct UserdataRequest {
  CommandId id = 0;
  std::string path;  ///< "" : the active leaf
  std::string key;
  friend bool operator==(const UserdataRequest&, const UserdataRequest&) = default;
};
/// Switch the running behavior B to B' (paper, Section VI.B) while a lock is held.
struct Switch {
  CommandId id = 0;
  BehaviorId base = 0;  ///< the running version the patch applies to; the robot refuses another
  SwitchRevision revision;
  std::string hash;  ///< the hash of B' as the sender computed it; the robot verifies it ("" : none)
  friend bool operator==(const Switch&, const Switch&) = default;
};

// ---------------------------------------------------------------------------------------------
// Robot -> operator

struct Welcome {
  std::uint32_t version = protocol_version;
  Role role = Role::observer;
  std::string robot;
  SessionId session = 0;
  friend bool operator==(const Welcome&, const Welcome&) = default;
};

enum class RefusalCode : std::uint8_t {
  malformed = 0,  ///< the first message could not be decoded
  not_hello = 1,  ///< the first message was not hello
  version = 2,    ///< the client speaks another protocol version
  token = 3,      ///< missing or unknown token
  timeout = 4,    ///< no hello in time
  busy = 5,       ///< the robot has as many sessions as it accepts
};
[[nodiscard]] std::string_view to_string(RefusalCode code) noexcept;
/// Whether trying again with the same hello is pointless (wrong token or version).
[[nodiscard]] constexpr bool is_permanent(RefusalCode code) noexcept {
  return code == RefusalCode::malformed || code == RefusalCode::not_hello || code == RefusalCode::version ||
         code == RefusalCode::token;
}

/// The handshake failed; the robot closes the connection after sending it.
struct Refusal {
  RefusalCode code = RefusalCode::malformed;
  std::string reason;
  friend bool operator==(const Refusal&, const Refusal&) = default;
};

enum class StatusKind : std::uint8_t {
  ready = 0,      ///< no behavior runs; the robot waits for a start
  started = 1,    ///< a behavior started (name, behavior id)
  running = 2,    ///< a behavior runs (answer to attach when nothing changed)
  finished = 3,   ///< detail: the root outcome ("preempted" when preempted)
  failed = 4,     ///< detail: why, naming the state's path
  switching = 5,  ///< a switch was accepted and B' is being built; B keeps running
  switched = 6,   ///< B' runs; behavior: its new id
  error = 7,      ///< detail: something went wrong outside any behavior (a start refused, a switch failed)
};
[[nodiscard]] std::string_view to_string(StatusKind kind) noexcept;
[[nodiscard]] std::optional<StatusKind> parse_status_kind(std::string_view text) noexcept;

struct Status {
  StatusKind kind = StatusKind::ready;
  BehaviorId behavior = 0;             ///< the behavior concerned (switched: the new id), 0 when none
  std::string name;                    ///< the behavior's name, when one concerned
  std::string detail;                  ///< finished: the outcome; failed, error: why
  CommandId command = 0;               ///< the command that caused it (start, switch), 0 when none
  std::optional<Autonomy> autonomy{};  ///< started: the level the behavior starts with; none otherwise
  friend bool operator==(const Status&, const Status&) = default;
};

/// Sent once a second: lets a mirror notice a missed event from the checksum alone.
struct Heartbeat {
  BehaviorId behavior = 0;     ///< 0 when no behavior runs
  std::uint32_t checksum = 0;  ///< checksum_of(the active state ids)
  Autonomy autonomy = Autonomy::off;
  friend bool operator==(const Heartbeat&, const Heartbeat&) = default;
};

/// The compact event: the state with id `state` left with its outcome number `outcome`; the
/// mirror knows the structure and so knows where this leads.
struct Transition {
  StateId state = 0;
  std::uint16_t outcome = 0;
  friend bool operator==(const Transition&, const Transition&) = default;
};
struct Entered {
  StateId state = 0;
  friend bool operator==(const Entered&, const Entered&) = default;
};
/// An outcome the autonomy gate or a breakpoint holds back until the operator confirms it.
struct OutcomeRequest {
  StateId state = 0;
  std::uint16_t outcome = 0;
  Autonomy required = Autonomy::off;
  friend bool operator==(const OutcomeRequest&, const OutcomeRequest&) = default;
};
/// The state no longer returns the outcome it requested.
struct RequestWithdrawn {
  StateId state = 0;
  friend bool operator==(const RequestWithdrawn&, const RequestWithdrawn&) = default;
};
/// A lock holds the outcome; the state stays active.
struct OutcomeHeld {
  StateId state = 0;
  std::uint16_t outcome = 0;
  friend bool operator==(const OutcomeHeld&, const OutcomeHeld&) = default;
};
/// Why a command was refused, for programs (docs/protocol.md, "Refusal codes"); the feedback's
/// reason says it in words for the operator and may change from one release to the next.
enum class FeedbackCode : std::uint8_t {
  none = 0,               ///< accepted
  malformed = 1,          ///< the message could not be decoded (command 0)
  unexpected = 2,         ///< no message a client sends once connected, or one this receiver does not take
  role = 3,               ///< the sender's role may not send it
  unknown_behavior = 4,   ///< start: the robot has no behavior of that name; send the whole document
  patch = 5,              ///< start, switch: the patch does not apply to the robot's version
  version = 6,            ///< start, switch: the robot's version is not the one the command names
  invalid = 7,            ///< start, switch: the version does not read, fails the check or cannot be built
  parameters = 8,         ///< start: a parameter the behavior does not take, or a value of the wrong type
  busy = 9,               ///< start: a behavior runs; or too many commands wait for their feedback
  not_running = 10,       ///< no behavior runs (switch, get_structure, get_userdata)
  switch_condition = 11,  ///< switch: a switch condition does not hold (the reason names it and where)
  rejected = 12,          ///< the behavior refused the command as it is now (the reason says why)
  unavailable = 13,       ///< a station: no robot, or the link to it is down
};
[[nodiscard]] std::string_view to_string(FeedbackCode code) noexcept;
[[nodiscard]] std::optional<FeedbackCode> parse_feedback_code(std::string_view text) noexcept;
/// Whether a refused start should come again with the whole document: the robot's version of
/// the behavior is not the one the sender made its patch (or named its hash) against.
[[nodiscard]] constexpr bool wants_whole_document(FeedbackCode code) noexcept {
  return code == FeedbackCode::unknown_behavior || code == FeedbackCode::patch || code == FeedbackCode::version;
}

/// Exactly one for each command: accepted, or refused and why. Refused: code is never none;
/// accepted: always none. Made by accept() and refuse(), or with all four fields: a refusal
/// without its code does not compile.
struct CommandFeedback {
  CommandId command = 0;  ///< 0 only for a message the robot could not decode
  bool accepted = false;
  std::string reason;
  FeedbackCode code = FeedbackCode::none;

  CommandFeedback() = default;
  CommandFeedback(CommandId command_, bool accepted_, std::string reason_, FeedbackCode code_)
      : command(command_), accepted(accepted_), reason(std::move(reason_)), code(code_) {}
  /// Accepted; `reason` may say what the command did ("/patrol/go").
  [[nodiscard]] static CommandFeedback accept(CommandId command, std::string reason = {}) {
    return {command, true, std::move(reason), FeedbackCode::none};
  }
  [[nodiscard]] static CommandFeedback refuse(CommandId command, FeedbackCode code, std::string reason) {
    return {command, false, std::move(reason), code};
  }
  friend bool operator==(const CommandFeedback&, const CommandFeedback&) = default;
};
struct LogLine {
  Severity severity = Severity::info;
  StateId state = 0;  ///< 0 when the line concerns no state
  std::string text;
  friend bool operator==(const LogLine&, const LogLine&) = default;
};
/// An input state asks the operator for data; answered by AnswerInput.
struct InputRequest {
  StateId state = 0;
  Value request;
  friend bool operator==(const InputRequest&, const InputRequest&) = default;
};
/// The running behavior's document: sent only to the client that asked (StructureRequest).
struct Structure {
  CommandId command = 0;
  BehaviorId behavior = 0;
  Value document;
  friend bool operator==(const Structure&, const Structure&) = default;
};
/// The answer to a UserdataRequest.
struct UserdataValue {
  CommandId command = 0;
  std::string path;
  std::string key;
  bool found = false;  ///< false when the key has no value there (value is then null)
  Value value;
  friend bool operator==(const UserdataValue&, const UserdataValue&) = default;
};
struct Locked {
  StateId state = 0;
  friend bool operator==(const Locked&, const Locked&) = default;
};
struct Unlocked {
  StateId state = 0;
  friend bool operator==(const Unlocked&, const Unlocked&) = default;
};
struct Paused {
  friend bool operator==(const Paused&, const Paused&) = default;
};
struct Resumed {
  friend bool operator==(const Resumed&, const Resumed&) = default;
};
struct AutonomyChanged {
  Autonomy level = Autonomy::off;
  friend bool operator==(const AutonomyChanged&, const AutonomyChanged&) = default;
};
/// The latest value of a telemetry topic (a state published it): what the robot's capabilities
/// show operators besides the behavior ("sim/robot": where the robot is). Sent at most at the
/// robot's telemetry rate per topic, always the latest value; a station keeps the latest of each.
struct Telemetry {
  std::string topic;
  Value data;
  friend bool operator==(const Telemetry&, const Telemetry&) = default;
};
/// The answer to attach and sync: enough for a mirror that has the document to rebuild its state.
struct Snapshot {
  CommandId command = 0;
  BehaviorId behavior = 0;
  std::string name;
  std::string hash;
  Autonomy autonomy = Autonomy::off;
  bool paused = false;
  std::vector<StateId> active;  ///< the active states, outermost first
  std::vector<StateId> locked;  ///< the locked states and containers
  friend bool operator==(const Snapshot&, const Snapshot&) = default;
};

// ---------------------------------------------------------------------------------------------

/// Every message; the order of the alternatives is no part of the protocol (MessageType is).
using Message =
    std::variant<Hello, Start, SetAutonomy, Confirm, Force, Lock, Unlock, Pause, Resume, Repeat, Preempt, SetBreakpoint,
                 AnswerInput, Attach, Sync, StructureRequest, UserdataRequest, Switch,  // operator -> robot
                 Welcome, Refusal, Status, Heartbeat, Transition, Entered, OutcomeRequest, RequestWithdrawn,
                 OutcomeHeld, CommandFeedback, LogLine, InputRequest, Structure, UserdataValue, Locked, Unlocked,
                 Paused, Resumed, AutonomyChanged, Snapshot, Telemetry>;  // robot -> operator

/// The type tag of each message on the wire (MessagePack: element 0; JSON: "type" by name).
/// Operator -> robot below 32, robot -> operator from 32; all fit MessagePack's one-byte integers.
enum class MessageType : std::uint8_t {
  hello = 1,
  start = 2,
  autonomy = 3,
  confirm = 4,
  force = 5,
  lock = 6,
  unlock = 7,
  pause = 8,
  resume = 9,
  repeat = 10,
  preempt = 11,
  breakpoint = 12,
  input = 13,
  attach = 14,
  sync = 15,
  structure_request = 16,
  userdata_request = 17,
  switch_ = 18,
  welcome = 32,
  refusal = 33,
  status = 34,
  heartbeat = 35,
  transition = 36,
  entered = 37,
  request = 38,
  withdrawn = 39,
  held = 40,
  feedback = 41,
  log = 42,
  input_request = 43,
  structure = 44,
  userdata = 45,
  locked = 46,
  unlocked = 47,
  paused = 48,
  resumed = 49,
  autonomy_changed = 50,
  snapshot = 51,
  telemetry = 52,
};

/// Every message type, in tag order.
[[nodiscard]] std::span<const MessageType> all_message_types() noexcept;
[[nodiscard]] MessageType type_of(const Message& message) noexcept;
/// The name of the type as JSON spells it ("transition", "get_structure", ...); the core
/// commands are named as tandem::name_of(Command) names them ("autonomy", "force", ...).
[[nodiscard]] std::string_view name_of(MessageType type) noexcept;
[[nodiscard]] std::string_view name_of(const Message& message) noexcept;
[[nodiscard]] std::optional<MessageType> parse_message_type(std::string_view name) noexcept;
[[nodiscard]] std::optional<MessageType> message_type_of_tag(std::uint64_t tag) noexcept;
/// Whether operators send it (hello and the commands) rather than robots.
[[nodiscard]] constexpr bool from_operator(MessageType type) noexcept {
  return static_cast<std::uint8_t>(type) < 32;
}
/// A default-constructed message of that type.
[[nodiscard]] Message make_message(MessageType type);

/// The command id of a command (every operator -> robot message but hello), nullopt otherwise.
[[nodiscard]] std::optional<CommandId> command_id_of(const Message& message) noexcept;
/// Sets the command id of a command; false (and nothing changes) when the message is no command.
bool set_command_id(Message& message, CommandId id) noexcept;

/// The core command a message carries (autonomy, confirm, force, lock, unlock, pause, resume,
/// repeat, preempt, breakpoint, input), nullopt for every other message.
[[nodiscard]] std::optional<Command> command_of(const Message& message);
/// The message that carries a core command.
[[nodiscard]] Message message_of(const Command& command);
/// The message that reports a core event to operators, nullopt for events the protocol does not
/// carry (an exit without outcome). `behavior` and `name` fill the status messages.
[[nodiscard]] std::optional<Message> message_of(const Event& event, BehaviorId behavior = 0,
                                                std::string_view name = {});

/// The heartbeat's checksum of the active state ids: independent of their order (concurrent
/// branches have none), and different for two different sets in all but about one case in four
/// billion. The mirror computes the same from its own active states and compares.
[[nodiscard]] std::uint32_t checksum_of(std::span<const StateId> active) noexcept;

}  // namespace tandem::link
