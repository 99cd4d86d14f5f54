#include "tandem/link/codec.hpp"

#include <array>
#include <exception>
#include <limits>
#include <optional>
#include <string>
#include <type_traits>
#include <vector>

namespace tandem::link {
namespace {

// ---------------------------------------------------------------------------------------------
// The fields of each message, in wire order. `f(name, field)` is called once per field; the
// same description drives both encodings and both directions.

template <class T>
struct Schema;

// One line per message: TANDEM_LINK_SCHEMA(Type, f("name", m.member); ...)
#define TANDEM_LINK_SCHEMA(Type, ...)                                  \
  template <>                                                          \
  struct Schema<Type> {                                                \
    template <class M, class F>                                        \
    static void fields([[maybe_unused]] M& m, [[maybe_unused]] F& f) { \
      __VA_ARGS__                                                      \
    }                                                                  \
  };

// clang-format off
TANDEM_LINK_SCHEMA(command::SetAutonomy, f("level", m.level);)
TANDEM_LINK_SCHEMA(command::Confirm, f("path", m.path); f("outcome", m.outcome);)
TANDEM_LINK_SCHEMA(command::Force, f("outcome", m.outcome); f("path", m.path);)
TANDEM_LINK_SCHEMA(command::Lock, f("path", m.path);)
TANDEM_LINK_SCHEMA(command::Unlock, f("path", m.path);)
TANDEM_LINK_SCHEMA(command::Pause)
TANDEM_LINK_SCHEMA(command::Resume)
TANDEM_LINK_SCHEMA(command::Repeat, f("path", m.path);)
TANDEM_LINK_SCHEMA(command::Preempt)
TANDEM_LINK_SCHEMA(command::SetBreakpoint, f("path", m.path); f("enabled", m.enabled);)
TANDEM_LINK_SCHEMA(command::AnswerInput, f("path", m.path); f("value", m.value);)

template <class A>
struct Schema<CommandMessage<A>> {
  template <class M, class F>
  static void fields(M& m, F& f) {
    f("id", m.id);
    Schema<A>::fields(m.action, f);
  }
};

TANDEM_LINK_SCHEMA(Hello,
    f("version", m.version); f("token", m.token); f("client", m.client); f("encoding", m.encoding);)
TANDEM_LINK_SCHEMA(Start,
    f("id", m.id); f("behavior", m.behavior); f("hash", m.hash); f("revision", m.revision);
    f("parameters", m.parameters); f("inputs", m.inputs); f("autonomy", m.autonomy);)
TANDEM_LINK_SCHEMA(Attach, f("id", m.id);)
TANDEM_LINK_SCHEMA(Sync, f("id", m.id);)
TANDEM_LINK_SCHEMA(StructureRequest, f("id", m.id);)
TANDEM_LINK_SCHEMA(UserdataRequest, f("id", m.id); f("path", m.path); f("key", m.key);)
TANDEM_LINK_SCHEMA(Switch, f("id", m.id); f("base", m.base); f("revision", m.revision); f("hash", m.hash);)
TANDEM_LINK_SCHEMA(Welcome, f("version", m.version); f("role", m.role); f("robot", m.robot); f("session", m.session);)
TANDEM_LINK_SCHEMA(Refusal, f("code", m.code); f("reason", m.reason);)
TANDEM_LINK_SCHEMA(Status,
    f("status", m.kind); f("behavior", m.behavior); f("name", m.name); f("detail", m.detail);
    f("command", m.command); f("autonomy", m.autonomy);)
TANDEM_LINK_SCHEMA(Heartbeat, f("behavior", m.behavior); f("checksum", m.checksum); f("autonomy", m.autonomy);)
TANDEM_LINK_SCHEMA(Transition, f("state", m.state); f("outcome", m.outcome);)
TANDEM_LINK_SCHEMA(Entered, f("state", m.state);)
TANDEM_LINK_SCHEMA(OutcomeRequest, f("state", m.state); f("outcome", m.outcome); f("required", m.required);)
TANDEM_LINK_SCHEMA(RequestWithdrawn, f("state", m.state);)
TANDEM_LINK_SCHEMA(OutcomeHeld, f("state", m.state); f("outcome", m.outcome);)
TANDEM_LINK_SCHEMA(CommandFeedback,
    f("command", m.command); f("accepted", m.accepted); f("reason", m.reason); f("code", m.code);)
TANDEM_LINK_SCHEMA(LogLine, f("severity", m.severity); f("state", m.state); f("text", m.text);)
TANDEM_LINK_SCHEMA(InputRequest, f("state", m.state); f("request", m.request);)
TANDEM_LINK_SCHEMA(Structure, f("command", m.command); f("behavior", m.behavior); f("document", m.document);)
TANDEM_LINK_SCHEMA(UserdataValue,
    f("command", m.command); f("path", m.path); f("key", m.key); f("found", m.found); f("value", m.value);)
TANDEM_LINK_SCHEMA(Locked, f("state", m.state);)
TANDEM_LINK_SCHEMA(Unlocked, f("state", m.state);)
TANDEM_LINK_SCHEMA(Paused)
TANDEM_LINK_SCHEMA(Resumed)
TANDEM_LINK_SCHEMA(AutonomyChanged, f("level", m.level);)
TANDEM_LINK_SCHEMA(Snapshot,
    f("command", m.command); f("behavior", m.behavior); f("name", m.name); f("hash", m.hash);
    f("autonomy", m.autonomy); f("paused", m.paused); f("active", m.active); f("locked", m.locked);)
TANDEM_LINK_SCHEMA(Telemetry, f("topic", m.topic); f("data", m.data);)

// clang-format on
#undef TANDEM_LINK_SCHEMA

// ---------------------------------------------------------------------------------------------
// Enumerations: integers in MessagePack, names in JSON.

template <class E>
struct EnumInfo;
template <>
struct EnumInfo<Autonomy> {
  static constexpr std::uint64_t max = 3;
  static constexpr const char* what = "an autonomy level (off, low, high, full)";
  static std::string_view name(Autonomy v) { return to_string(v); }
  static std::optional<Autonomy> parse(std::string_view s) { return parse_autonomy(s); }
};
template <>
struct EnumInfo<Role> {
  static constexpr std::uint64_t max = 2;
  static constexpr const char* what = "a role (observer, operator, supervisor)";
  static std::string_view name(Role v) { return to_string(v); }
  static std::optional<Role> parse(std::string_view s) { return parse_role(s); }
};
template <>
struct EnumInfo<Encoding> {
  static constexpr std::uint64_t max = 1;
  static constexpr const char* what = "an encoding (json, msgpack)";
  static std::string_view name(Encoding v) { return to_string(v); }
  static std::optional<Encoding> parse(std::string_view s) { return parse_encoding(s); }
};
template <>
struct EnumInfo<Severity> {
  static constexpr std::uint64_t max = 3;
  static constexpr const char* what = "a severity (debug, info, warning, error)";
  static std::string_view name(Severity v) { return to_string(v); }
  static std::optional<Severity> parse(std::string_view s) {
    for (std::uint8_t i = 0; i <= max; ++i) {
      if (to_string(static_cast<Severity>(i)) == s) return static_cast<Severity>(i);
    }
    return std::nullopt;
  }
};
template <>
struct EnumInfo<StatusKind> {
  static constexpr std::uint64_t max = 7;
  static constexpr const char* what =
      "a status (ready, started, running, finished, failed, switching, switched, error)";
  static std::string_view name(StatusKind v) { return to_string(v); }
  static std::optional<StatusKind> parse(std::string_view s) { return parse_status_kind(s); }
};
template <>
struct EnumInfo<RefusalCode> {
  static constexpr std::uint64_t max = 5;
  static constexpr const char* what = "a refusal code (malformed, not_hello, version, token, timeout, busy)";
  static std::string_view name(RefusalCode v) { return to_string(v); }
  static std::optional<RefusalCode> parse(std::string_view s) {
    for (std::uint8_t i = 0; i <= max; ++i) {
      if (to_string(static_cast<RefusalCode>(i)) == s) return static_cast<RefusalCode>(i);
    }
    return std::nullopt;
  }
};

template <>
struct EnumInfo<FeedbackCode> {
  static constexpr std::uint64_t max = 13;
  static constexpr const char* what =
      "a refusal code (none, malformed, unexpected, role, unknown_behavior, patch, version, invalid, parameters, "
      "busy, not_running, switch_condition, rejected, unavailable)";
  static std::string_view name(FeedbackCode v) { return to_string(v); }
  static std::optional<FeedbackCode> parse(std::string_view s) { return parse_feedback_code(s); }
};

template <class T>
struct IsOptional : std::false_type {};
template <class T>
struct IsOptional<std::optional<T>> : std::true_type {};

// ---------------------------------------------------------------------------------------------
// Writing

class Writer {
public:
  Writer(Encoding encoding, std::string_view type_name, MessageType type) : encoding_(encoding) {
    if (encoding_ == Encoding::msgpack) {
      out_ = Value::array();
      out_.push_back(static_cast<std::uint64_t>(type));
    } else {
      out_ = Value::object();
      out_["type"] = type_name;
    }
  }

  template <class T>
  void operator()(std::string_view name, const T& field) {
    if (encoding_ == Encoding::msgpack) {
      out_.push_back(wire(field));
    } else if constexpr (IsOptional<T>::value) {
      if (field) out_[std::string(name)] = wire(*field);
    } else {
      out_[std::string(name)] = wire(field);
    }
  }

  void operator()(std::string_view, const StartRevision& revision) {
    if (encoding_ == Encoding::msgpack) {
      if (const auto* p = std::get_if<Patch>(&revision)) {
        out_.push_back(p->operations);
      } else if (const auto* d = std::get_if<Document>(&revision)) {
        out_.push_back(d->content);
      } else {
        out_.push_back(nullptr);
      }
    } else if (const auto* p = std::get_if<Patch>(&revision)) {
      out_["patch"] = p->operations;
    } else if (const auto* d = std::get_if<Document>(&revision)) {
      out_["document"] = d->content;
    }
  }

  void operator()(std::string_view name, const SwitchRevision& revision) {
    std::visit([&](const auto& r) { (*this)(name, StartRevision(r)); }, revision);
  }

  [[nodiscard]] Value take() && { return std::move(out_); }

private:
  template <class T>
  [[nodiscard]] Value wire(const T& v) const {
    if constexpr (IsOptional<T>::value) {
      return v ? wire(*v) : Value(nullptr);
    } else if constexpr (std::is_enum_v<T>) {
      if (encoding_ == Encoding::msgpack) return static_cast<std::uint64_t>(v);
      return std::string(EnumInfo<T>::name(v));
    } else if constexpr (std::is_same_v<T, bool>) {
      return v;
    } else if constexpr (std::is_unsigned_v<T>) {
      return static_cast<std::uint64_t>(v);
    } else if constexpr (std::is_same_v<T, std::vector<StateId>>) {
      Value a = Value::array();
      for (const StateId id : v) a.push_back(static_cast<std::uint64_t>(id));
      return a;
    } else {
      return Value(v);
    }
  }

  Encoding encoding_;
  Value out_;
};

// ---------------------------------------------------------------------------------------------
// Reading

class Reader {
public:
  Reader(Encoding encoding, const Value& in, std::string_view type_name)
      : encoding_(encoding), in_(in), type_(type_name) {}

  template <class T>
  void operator()(std::string_view name, T& field) {
    if (error_) return;
    const Value* slot = next(name);
    if (slot == nullptr) {
      if (encoding_ == Encoding::json && !required(name)) return;  // the default stays
      fail(name, "missing");
      return;
    }
    if constexpr (IsOptional<T>::value) {
      if (slot->is_null()) {
        field.reset();
        return;
      }
      typename T::value_type value{};
      if (read(name, *slot, value)) field = std::move(value);
    } else {
      read(name, *slot, field);
    }
  }

  void operator()(std::string_view name, StartRevision& revision) {
    if (error_) return;
    if (encoding_ == Encoding::msgpack) {
      const Value* slot = next(name);
      if (slot == nullptr) {
        fail(name, "missing");
      } else if (slot->is_null()) {
        revision = std::monostate{};
      } else if (slot->is_array()) {
        if (check_patch("patch", *slot)) revision = Patch{*slot};
      } else if (slot->is_object()) {
        revision = Document{*slot};
      } else {
        fail(name, std::string("expected nothing, a patch (a list) or a document (a map), got ") + type_name(*slot));
      }
      return;
    }
    const auto patch = in_.find("patch");
    const auto document = in_.find("document");
    if (patch != in_.end() && document != in_.end()) {
      fail("patch", "give a patch or a document, not both");
    } else if (patch != in_.end()) {
      if (!patch->is_array()) {
        fail("patch", std::string("expected a JSON Patch (a list of operations), got ") + type_name(*patch));
      } else if (check_patch("patch", *patch)) {
        revision = Patch{*patch};
      }
    } else if (document != in_.end()) {
      if (!document->is_object()) {
        fail("document", std::string("expected a behavior document (a map), got ") + type_name(*document));
      } else {
        revision = Document{*document};
      }
    } else {
      revision = std::monostate{};
    }
  }

  void operator()(std::string_view name, SwitchRevision& revision) {
    StartRevision any;
    (*this)(name, any);
    if (error_) return;
    if (const auto* p = std::get_if<Patch>(&any)) {
      revision = *p;
    } else if (const auto* d = std::get_if<Document>(&any)) {
      revision = *d;
    } else {
      fail(encoding_ == Encoding::json ? "patch" : name, "a switch needs a patch or a whole document");
    }
  }

  [[nodiscard]] std::optional<DecodeError>& error() noexcept { return error_; }

  /// A field is wrong; in MessagePack, the element just read.
  void fail(std::string_view name, std::string what) {
    if (error_) return;
    std::string where = std::string(type_) + "." + std::string(name);
    if (encoding_ == Encoding::msgpack) where += " (element " + std::to_string(index_ - 1) + ")";
    error_ = DecodeError{std::move(what), std::move(where)};
  }
  /// The message as a whole is wrong about a field.
  void fail_whole(std::string_view name, std::string what) {
    if (error_) return;
    error_ = DecodeError{std::move(what), std::string(type_) + "." + std::string(name)};
  }

private:
  [[nodiscard]] static bool required(std::string_view name) noexcept {
    return name == "id" || name == "version" || name == "token";
  }

  const Value* next(std::string_view name) {
    if (encoding_ == Encoding::msgpack) {
      const std::size_t i = index_++;
      return i < in_.size() ? &in_[i] : nullptr;
    }
    const auto it = in_.find(name);
    return it == in_.end() ? nullptr : &*it;
  }

  static std::optional<std::uint64_t> as_unsigned(const Value& v) {
    if (v.is_number_unsigned()) return v.get<std::uint64_t>();
    if (v.is_number_integer() && v.get<std::int64_t>() >= 0) return static_cast<std::uint64_t>(v.get<std::int64_t>());
    return std::nullopt;
  }

  template <class T>
  bool read(std::string_view name, const Value& v, T& out) {
    if constexpr (std::is_enum_v<T>) {
      if (v.is_string()) {
        if (const auto parsed = EnumInfo<T>::parse(v.get_ref<const std::string&>())) {
          out = *parsed;
          return true;
        }
        fail(name, std::string("expected ") + EnumInfo<T>::what + ", got \"" + v.get<std::string>() + "\"");
        return false;
      }
      const auto n = as_unsigned(v);
      if (!n || *n > EnumInfo<T>::max) {
        fail(name, std::string("expected ") + EnumInfo<T>::what + ", got " +
                       (n ? std::to_string(*n) : std::string(type_name(v))));
        return false;
      }
      out = static_cast<T>(*n);
      return true;
    } else if constexpr (std::is_same_v<T, bool>) {
      if (!v.is_boolean()) {
        fail(name, std::string("expected a bool, got ") + type_name(v));
        return false;
      }
      out = v.get<bool>();
      return true;
    } else if constexpr (std::is_unsigned_v<T>) {
      const auto n = as_unsigned(v);
      if (!n) {
        fail(name, std::string("expected an unsigned integer, got ") + type_name(v));
        return false;
      }
      if (*n > std::numeric_limits<T>::max()) {
        fail(name, "expected an unsigned integer of at most " + std::to_string(std::numeric_limits<T>::max()) +
                       ", got " + std::to_string(*n));
        return false;
      }
      out = static_cast<T>(*n);
      return true;
    } else if constexpr (std::is_same_v<T, std::string>) {
      if (!v.is_string()) {
        fail(name, std::string("expected a text, got ") + type_name(v));
        return false;
      }
      out = v.get<std::string>();
      return true;
    } else if constexpr (std::is_same_v<T, std::vector<StateId>>) {
      if (!v.is_array()) {
        fail(name, std::string("expected a list of state ids, got ") + type_name(v));
        return false;
      }
      out.clear();
      out.reserve(v.size());
      for (std::size_t i = 0; i < v.size(); ++i) {
        const auto n = as_unsigned(v[i]);
        if (!n || *n > std::numeric_limits<StateId>::max()) {
          fail(std::string(name) + "[" + std::to_string(i) + "]",
               std::string("expected a state id (an unsigned 32-bit integer), got ") +
                   (n ? std::to_string(*n) : std::string(type_name(v[i]))));
          return false;
        }
        out.push_back(static_cast<StateId>(*n));
      }
      return true;
    } else {
      static_assert(std::is_same_v<T, Value>);
      out = v;
      return true;
    }
  }

  bool check_patch(std::string_view name, const Value& ops) {
    static constexpr std::array<std::string_view, 6> kOps{"add", "remove", "replace", "move", "copy", "test"};
    for (std::size_t i = 0; i < ops.size(); ++i) {
      const Value& op = ops[i];
      const std::string at = std::string(name) + "[" + std::to_string(i) + "]";
      if (!op.is_object()) {
        fail(at, std::string("expected a JSON Patch operation (a map), got ") + type_name(op));
        return false;
      }
      const auto kind = op.find("op");
      const auto path = op.find("path");
      if (kind == op.end() || !kind->is_string()) {
        fail(at, "a JSON Patch operation needs \"op\" as a text");
        return false;
      }
      const auto& k = kind->get_ref<const std::string&>();
      if (std::find(kOps.begin(), kOps.end(), k) == kOps.end()) {
        fail(at, "unknown JSON Patch operation \"" + k + "\" (add, remove, replace, move, copy, test)");
        return false;
      }
      if (path == op.end() || !path->is_string()) {
        fail(at, "a JSON Patch operation needs \"path\" as a text");
        return false;
      }
      if ((k == "add" || k == "replace" || k == "test") && !op.contains("value")) {
        fail(at, "JSON Patch \"" + k + "\" needs a \"value\"");
        return false;
      }
      if ((k == "move" || k == "copy") && !(op.contains("from") && op["from"].is_string())) {
        fail(at, "JSON Patch \"" + k + "\" needs \"from\" as a text");
        return false;
      }
    }
    return true;
  }

  Encoding encoding_;
  const Value& in_;
  std::string_view type_;
  std::size_t index_ = 1;  // element 0 is the tag
  std::optional<DecodeError> error_;
};

template <class T>
concept HasId = requires(T t) {
  { t.id } -> std::same_as<CommandId&>;
};

/// Checks that need the whole message; fills in what may be left out.
template <class M>
void check(M& m, Reader& reader) {
  if constexpr (HasId<M>) {
    if (m.id == 0) reader.fail_whole("id", "command id 0 is reserved: every command needs an id");
    if (m.id > max_command_id) {
      reader.fail_whole("id", "command ids must stay below 2^53, got " + std::to_string(m.id));
    }
  }
  if constexpr (std::is_same_v<M, CommandFeedback>) {
    if (m.accepted && m.code != FeedbackCode::none) {
      reader.fail_whole("code",
                        "an accepted command has no refusal code, got \"" + std::string(to_string(m.code)) + "\"");
    }
    if (!m.accepted && m.code == FeedbackCode::none) {
      reader.fail_whole("code", "a refused command needs a refusal code (docs/protocol.md, \"Refusal codes\")");
    }
  }
  if constexpr (std::is_same_v<M, Start>) {
    if (m.parameters.is_null()) m.parameters = Value::object();
    if (m.inputs.is_null()) m.inputs = Value::object();
    if (!m.parameters.is_object()) {
      reader.fail_whole("parameters",
                        std::string("expected a map of parameter values, got ") + type_name(m.parameters));
    }
    if (!m.inputs.is_object()) {
      reader.fail_whole("inputs", std::string("expected a map of input values, got ") + type_name(m.inputs));
    }
  }
}

DecodeError byte_error(std::string what, std::size_t at) {
  return {std::move(what), "byte " + std::to_string(at)};
}

/// Walks the MessagePack structure without building anything: refuses truncation, sizes larger
/// than what remains, nesting deeper than the limit and trailing bytes, so that the parser that
/// builds the value never recurses too deep nor waits for bytes that are not there.
std::optional<DecodeError> scan_msgpack(std::string_view bytes, std::size_t max_depth) {
  const auto* p = reinterpret_cast<const unsigned char*>(bytes.data());
  const std::size_t n = bytes.size();
  std::size_t pos = 0;
  std::vector<std::uint64_t> remaining{1};  // items still wanted at each open level
  const auto big_endian = [&](std::size_t at, std::size_t width) {
    std::uint64_t v = 0;
    for (std::size_t i = 0; i < width; ++i) v = (v << 8) | p[at + i];
    return v;
  };
  while (true) {
    while (!remaining.empty() && remaining.back() == 0) remaining.pop_back();
    if (remaining.empty()) break;
    --remaining.back();
    if (pos >= n) return byte_error("unexpected end of input: the message is truncated", pos);
    const std::size_t at = pos;
    const unsigned char t = p[pos++];
    std::uint64_t payload = 0;
    std::uint64_t children = 0;
    std::size_t length_width = 0;  // bytes of a length that follows the type byte
    std::uint64_t extra = 0;       // fixed bytes after the length (an ext's type)
    bool counts_children = false;
    std::uint64_t per_count = 1;
    if (t <= 0x7f || t >= 0xe0) {
      // fixint
    } else if (t <= 0x8f) {
      children = std::uint64_t{2} * (t & 0x0fu);
    } else if (t <= 0x9f) {
      children = t & 0x0fu;
    } else if (t <= 0xbf) {
      payload = t & 0x1fu;
    } else {
      switch (t) {
        case 0xc0:
        case 0xc2:
        case 0xc3: break;
        case 0xc1: return byte_error("0xc1 is no MessagePack type", at);
        case 0xc4:
        case 0xd9: length_width = 1; break;
        case 0xc5:
        case 0xda: length_width = 2; break;
        case 0xc6:
        case 0xdb: length_width = 4; break;
        case 0xc7: length_width = 1, extra = 1; break;
        case 0xc8: length_width = 2, extra = 1; break;
        case 0xc9: length_width = 4, extra = 1; break;
        case 0xca: payload = 4; break;
        case 0xcb: payload = 8; break;
        case 0xcc:
        case 0xd0: payload = 1; break;
        case 0xcd:
        case 0xd1: payload = 2; break;
        case 0xce:
        case 0xd2: payload = 4; break;
        case 0xcf:
        case 0xd3: payload = 8; break;
        case 0xd4: payload = 2; break;
        case 0xd5: payload = 3; break;
        case 0xd6: payload = 5; break;
        case 0xd7: payload = 9; break;
        case 0xd8: payload = 17; break;
        case 0xdc: length_width = 2, counts_children = true; break;
        case 0xdd: length_width = 4, counts_children = true; break;
        case 0xde: length_width = 2, counts_children = true, per_count = 2; break;
        case 0xdf: length_width = 4, counts_children = true, per_count = 2; break;
        default: return byte_error("unknown MessagePack type", at);
      }
    }
    if (length_width > 0) {
      if (n - pos < length_width) return byte_error("unexpected end of input: the message is truncated", pos);
      const std::uint64_t length = big_endian(pos, length_width);
      pos += length_width;
      if (counts_children) {
        children = length * per_count;
      } else {
        payload = length + extra;
      }
    }
    if (payload > n - pos) {
      return byte_error(
          "a value announces " + std::to_string(payload) + " bytes but only " + std::to_string(n - pos) + " remain",
          at);
    }
    pos += payload;
    if (children > 0) {
      if (children > n - pos) {
        return byte_error("a " + std::string((t >= 0x80 && t <= 0x8f) || t >= 0xde ? "map" : "list") + " announces " +
                              std::to_string(children) + " elements but only " + std::to_string(n - pos) +
                              " bytes remain",
                          at);
      }
      if (remaining.size() > max_depth) {
        return byte_error("lists and maps nest deeper than " + std::to_string(max_depth), at);
      }
      remaining.push_back(children);
    }
  }
  if (pos != n) return byte_error(std::to_string(n - pos) + " bytes after the end of the message", pos);
  return std::nullopt;
}

/// Refuses JSON text that nests deeper than the limit, before any parser recurses into it.
std::optional<DecodeError> scan_json(std::string_view text, std::size_t max_depth) {
  std::size_t depth = 0;
  bool in_string = false;
  bool escaped = false;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (in_string) {
      if (escaped) {
        escaped = false;
      } else if (c == '\\') {
        escaped = true;
      } else if (c == '"') {
        in_string = false;
      }
    } else if (c == '"') {
      in_string = true;
    } else if (c == '[' || c == '{') {
      if (++depth > max_depth) return byte_error("lists and maps nest deeper than " + std::to_string(max_depth), i);
    } else if ((c == ']' || c == '}') && depth > 0) {
      --depth;
    }
  }
  return std::nullopt;
}

/// Depth of a value, without recursion.
std::optional<DecodeError> check_depth(const Value& root, std::size_t max_depth) {
  std::vector<std::pair<const Value*, std::size_t>> todo{{&root, 0}};
  while (!todo.empty()) {
    const auto [v, depth] = todo.back();
    todo.pop_back();
    if (!v->is_structured()) continue;
    if (depth >= max_depth) return DecodeError{"lists and maps nest deeper than " + std::to_string(max_depth), ""};
    for (const auto& child : *v) todo.emplace_back(&child, depth + 1);
  }
  return std::nullopt;
}

/// nlohmann's messages start with "[json.exception.parse_error.101] "; the reader needs no code.
std::string clean(std::string_view what) {
  if (!what.empty() && what.front() == '[') {
    const auto close = what.find("] ");
    if (close != std::string_view::npos) what.remove_prefix(close + 2);
  }
  return std::string(what);
}

Decoded from_tree(const Value& tree, Encoding encoding) {
  std::optional<MessageType> type;
  if (encoding == Encoding::msgpack) {
    if (!tree.is_array() || tree.empty()) {
      return DecodeError{std::string("expected a list [type, fields...], got ") +
                             (tree.is_array() ? "an empty list" : type_name(tree)),
                         "message"};
    }
    const Value& tag = tree[0];
    if (!tag.is_number_unsigned() && !(tag.is_number_integer() && tag.get<std::int64_t>() >= 0)) {
      return DecodeError{std::string("expected the message type as an unsigned integer, got ") + type_name(tag),
                         "message type (element 0)"};
    }
    const auto number = tag.get<std::uint64_t>();
    type = message_type_of_tag(number);
    if (!type) return DecodeError{"unknown message type " + std::to_string(number), "message type (element 0)"};
  } else {
    if (!tree.is_object()) {
      return DecodeError{std::string("expected a map {\"type\": ..., fields...}, got ") + type_name(tree), "message"};
    }
    const auto it = tree.find("type");
    if (it == tree.end()) return DecodeError{"missing", "message.type"};
    if (!it->is_string()) return DecodeError{std::string("expected a text, got ") + type_name(*it), "message.type"};
    type = parse_message_type(it->get_ref<const std::string&>());
    if (!type) return DecodeError{"unknown message type \"" + it->get<std::string>() + "\"", "message.type"};
  }
  Message message = make_message(*type);
  Reader reader(encoding, tree, name_of(*type));
  std::visit(
      [&](auto& m) {
        Schema<std::decay_t<decltype(m)>>::fields(m, reader);
        if (!reader.error()) check(m, reader);
      },
      message);
  if (auto& error = reader.error()) return std::move(*error);
  return message;
}

}  // namespace

Value to_json(const Message& message) {
  return std::visit(
      [&](const auto& m) {
        Writer writer(Encoding::json, name_of(message), type_of(message));
        Schema<std::decay_t<decltype(m)>>::fields(m, writer);
        return std::move(writer).take();
      },
      message);
}

std::string encode(const Message& message, Encoding encoding) {
  if (encoding == Encoding::json) {
    return to_json(message).dump(-1, ' ', false, Value::error_handler_t::replace);
  }
  const Value tree = std::visit(
      [&](const auto& m) {
        Writer writer(Encoding::msgpack, name_of(message), type_of(message));
        Schema<std::decay_t<decltype(m)>>::fields(m, writer);
        return std::move(writer).take();
      },
      message);
  std::string out;
  Value::to_msgpack(tree, out);
  return out;
}

Decoded decode(std::string_view bytes, Encoding encoding, const DecodeLimits& limits) noexcept {
  try {
    if (bytes.empty()) return byte_error("empty message", 0);
    if (bytes.size() > limits.max_bytes) {
      return DecodeError{"a message of " + std::to_string(bytes.size()) + " bytes is larger than the limit of " +
                             std::to_string(limits.max_bytes),
                         ""};
    }
    Value tree;
    if (encoding == Encoding::msgpack) {
      if (auto error = scan_msgpack(bytes, limits.max_depth)) return std::move(*error);
      tree = Value::from_msgpack(bytes.begin(), bytes.end(), /*strict=*/true, /*allow_exceptions=*/true);
    } else {
      if (auto error = scan_json(bytes, limits.max_depth)) return std::move(*error);
      tree = Value::parse(bytes.begin(), bytes.end(), nullptr, /*allow_exceptions=*/true, /*ignore_comments=*/false);
    }
    return from_tree(tree, encoding);
  } catch (const Value::parse_error& e) {
    return byte_error(clean(e.what()), e.byte);
  } catch (const std::exception& e) {
    return DecodeError{clean(e.what()), ""};
  } catch (...) {
    return DecodeError{"unknown error while decoding", ""};
  }
}

Decoded from_json(const Value& value) noexcept {
  try {
    if (auto error = check_depth(value, DecodeLimits{}.max_depth)) return std::move(*error);
    return from_tree(value, Encoding::json);
  } catch (const std::exception& e) {
    return DecodeError{clean(e.what()), ""};
  } catch (...) {
    return DecodeError{"unknown error while decoding", ""};
  }
}

}  // namespace tandem::link
