#pragma once
// The two encodings of the same messages (docs/protocol.md):
// - JSON, for browsers and debugging: an object {"type": "transition", "state": 1234, "outcome": 1}
//   with readable field names; enumerations by name ("high", "operator").
// - MessagePack, for the robot link: an array [tag, field, field, ...] in the fields' order, with
//   the small integer MessageType as tag and enumerations as integers. A transition is 8 bytes.
// Decoding never throws and never trusts its input: anything broken (truncated, wrong types, an
// unknown tag, random bytes, a size larger than the message, nesting deeper than the limit) gives
// a DecodeError saying what is wrong and where.

#include <cstddef>
#include <string>
#include <string_view>
#include <variant>

#include "tandem/link/message.hpp"

namespace tandem::link {

struct DecodeError {
  std::string what;   ///< what is wrong ("expected a text, got an integer")
  std::string where;  ///< where: "byte 12" for the bytes, "transition.outcome" for a field
  [[nodiscard]] std::string message() const { return where.empty() ? what : where + ": " + what; }
  friend bool operator==(const DecodeError&, const DecodeError&) = default;
};

struct DecodeLimits {
  std::size_t max_bytes = std::size_t{64} << 20;  ///< a larger message is refused unread
  std::size_t max_depth = 256;                    ///< arrays and maps nested deeper are refused
};

/// A decoded message, or why there is none.
class Decoded {
public:
  Decoded(Message message) : result_(std::move(message)) {}  // NOLINT(google-explicit-constructor)
  Decoded(DecodeError error) : result_(std::move(error)) {}  // NOLINT(google-explicit-constructor)

  [[nodiscard]] bool ok() const noexcept { return result_.index() == 0; }
  explicit operator bool() const noexcept { return ok(); }
  /// Precondition: ok().
  [[nodiscard]] const Message& message() const& { return std::get<Message>(result_); }
  [[nodiscard]] Message&& message() && { return std::get<Message>(std::move(result_)); }
  /// Precondition: !ok().
  [[nodiscard]] const DecodeError& error() const& { return std::get<DecodeError>(result_); }

private:
  std::variant<Message, DecodeError> result_;
};

/// The bytes of `message` (JSON: UTF-8 text, invalid UTF-8 in strings replaced; MessagePack: binary).
[[nodiscard]] std::string encode(const Message& message, Encoding encoding);
[[nodiscard]] Decoded decode(std::string_view bytes, Encoding encoding, const DecodeLimits& limits = {}) noexcept;

/// The JSON form as a value, for embedding a message in other JSON (the station's browser API).
[[nodiscard]] Value to_json(const Message& message);
/// Reads the JSON form from a value; never throws.
[[nodiscard]] Decoded from_json(const Value& value) noexcept;

}  // namespace tandem::link
