// Broken input: the decoders say what is wrong and where, and never crash nor throw, whatever
// they are given (truncated messages, wrong types, unknown tags, random bytes, huge sizes, deep
// nesting). decode() is noexcept, so an exception escaping it would end this test program.

#include <gtest/gtest.h>

#include <random>

#include "link/support/samples.hpp"
#include "tandem/link/codec.hpp"

namespace tandem::link {
namespace {

[[nodiscard]] std::string msgpack(const Value& v) {
  std::string out;
  Value::to_msgpack(v, out);
  return out;
}

[[nodiscard]] DecodeError error_of(std::string_view bytes, Encoding encoding) {
  Decoded d = decode(bytes, encoding);
  if (d.ok()) {
    ADD_FAILURE() << "decoded what should not decode: " << name_of(d.message());
    return {};
  }
  return d.error();
}

constexpr int tag(MessageType t) {
  return static_cast<int>(t);
}

TEST(DecodeErrors, EmptyInput) {
  for (const auto encoding : {Encoding::json, Encoding::msgpack}) {
    EXPECT_EQ(error_of("", encoding).message(), "byte 0: empty message");
  }
}

TEST(DecodeErrors, EveryTruncationOfEveryMessageIsRefused) {
  for (const auto encoding : {Encoding::json, Encoding::msgpack}) {
    for (const Message& m : testing::samples()) {
      const std::string bytes = encode(m, encoding);
      for (std::size_t n = 1; n < bytes.size(); ++n) {
        const Decoded d = decode(std::string_view(bytes).substr(0, n), encoding);
        ASSERT_FALSE(d.ok()) << name_of(m) << " cut to " << n << " of " << bytes.size() << " bytes";
        EXPECT_FALSE(d.error().what.empty());
        EXPECT_FALSE(d.error().where.empty());
      }
    }
  }
}

TEST(DecodeErrors, TruncationSaysWhere) {
  const std::string bytes = encode(Transition{0x89abcdefu, 2}, Encoding::msgpack);
  const DecodeError e = error_of(std::string_view(bytes).substr(0, 5), Encoding::msgpack);
  EXPECT_EQ(e.where, "byte 2");
  EXPECT_NE(e.what.find("announces 4 bytes but only 2 remain"), std::string::npos) << e.what;
  const DecodeError j = error_of(R"({"type": "transition", "state": 1)", Encoding::json);
  EXPECT_EQ(j.where.rfind("byte ", 0), 0u);
  EXPECT_NE(j.what.find("unexpected end of input"), std::string::npos) << j.what;
}

TEST(DecodeErrors, WrongTypesNameTheField) {
  const DecodeError state = error_of(msgpack(Value::array({tag(MessageType::transition), "x", 1})), Encoding::msgpack);
  EXPECT_EQ(state.message(), "transition.state (element 1): expected an unsigned integer, got a text");
  const DecodeError outcome =
      error_of(msgpack(Value::array({tag(MessageType::transition), 1, 70000})), Encoding::msgpack);
  EXPECT_EQ(outcome.message(),
            "transition.outcome (element 2): expected an unsigned integer of at most 65535, got 70000");
  const DecodeError negative =
      error_of(msgpack(Value::array({tag(MessageType::transition), -1, 0})), Encoding::msgpack);
  EXPECT_EQ(negative.where, "transition.state (element 1)");
  const DecodeError fraction = error_of(R"({"type": "transition", "state": 1.5})", Encoding::json);
  EXPECT_EQ(fraction.message(), "transition.state: expected an unsigned integer, got a number");
  const DecodeError flag =
      error_of(msgpack(Value::array({tag(MessageType::feedback), 3, "yes", "", 0})), Encoding::msgpack);
  EXPECT_EQ(flag.message(), "feedback.accepted (element 2): expected a bool, got a text");
  const DecodeError level = error_of(msgpack(Value::array({tag(MessageType::autonomy), 3, 9})), Encoding::msgpack);
  EXPECT_EQ(level.message(), "autonomy.level (element 2): expected an autonomy level (off, low, high, full), got 9");
  const DecodeError ids = error_of(R"({"type": "snapshot", "active": [1, "two"]})", Encoding::json);
  EXPECT_EQ(ids.where, "snapshot.active[1]");
  const DecodeError parameters = error_of(R"({"type": "start", "id": 1, "parameters": [1, 2]})", Encoding::json);
  EXPECT_EQ(parameters.message(), "start.parameters: expected a map of parameter values, got a list");
}

TEST(DecodeErrors, RefusalCodesAreChecked) {
  const auto feedback = [](const Value& code, bool accepted = false) {
    return msgpack(Value::array({tag(MessageType::feedback), 3, accepted, "why", code}));
  };
  EXPECT_EQ(error_of(feedback(14), Encoding::msgpack).message(),
            "feedback.code (element 4): expected a refusal code (none, malformed, unexpected, role, unknown_behavior, "
            "patch, version, invalid, parameters, busy, not_running, switch_condition, rejected, unavailable), got 14");
  EXPECT_EQ(error_of(feedback("sometimes"), Encoding::msgpack).where, "feedback.code (element 4)");
  EXPECT_EQ(error_of(feedback(-1), Encoding::msgpack).where, "feedback.code (element 4)");
  EXPECT_EQ(error_of(feedback(Value::array()), Encoding::msgpack).message(),
            "feedback.code (element 4): expected a refusal code (none, malformed, unexpected, role, unknown_behavior, "
            "patch, version, invalid, parameters, busy, not_running, switch_condition, rejected, unavailable), got a "
            "list");
  EXPECT_EQ(error_of(feedback(0), Encoding::msgpack).message(),
            "feedback.code: a refused command needs a refusal code (docs/protocol.md, \"Refusal codes\")");
  EXPECT_EQ(error_of(feedback(6, true), Encoding::msgpack).message(),
            "feedback.code: an accepted command has no refusal code, got \"version\"");
  EXPECT_EQ(error_of(msgpack(Value::array({tag(MessageType::feedback), 3, false, "why"})), Encoding::msgpack).message(),
            "feedback.code (element 4): missing")
      << "a robot of protocol version 1 sends no code";
  EXPECT_EQ(
      error_of(R"({"type": "feedback", "command": 3, "accepted": false, "code": "whole_document"})", Encoding::json)
          .message(),
      "feedback.code: expected a refusal code (none, malformed, unexpected, role, unknown_behavior, patch, "
      "version, invalid, parameters, busy, not_running, switch_condition, rejected, unavailable), got "
      "\"whole_document\"");
  EXPECT_EQ(error_of(R"({"type": "feedback", "command": 3, "accepted": false, "reason": "r"})", Encoding::json).where,
            "feedback.code");
  EXPECT_EQ(error_of(R"({"type": "status", "status": "started", "autonomy": "most"})", Encoding::json).message(),
            "status.autonomy: expected an autonomy level (off, low, high, full), got \"most\"");
}

TEST(DecodeErrors, MissingElements) {
  const DecodeError e = error_of(msgpack(Value::array({tag(MessageType::transition), 1})), Encoding::msgpack);
  EXPECT_EQ(e.message(), "transition.outcome (element 2): missing");
}

TEST(DecodeErrors, UnknownTagsAndShapes) {
  EXPECT_EQ(error_of(msgpack(Value::array({99, 1})), Encoding::msgpack).message(),
            "message type (element 0): unknown message type 99");
  EXPECT_EQ(error_of(msgpack(Value::array({"transition", 1})), Encoding::msgpack).message(),
            "message type (element 0): expected the message type as an unsigned integer, got a text");
  EXPECT_EQ(error_of(msgpack(Value::array()), Encoding::msgpack).message(),
            "message: expected a list [type, fields...], got an empty list");
  EXPECT_EQ(error_of(msgpack(Value{{"type", 36}}), Encoding::msgpack).where, "message");
  EXPECT_EQ(error_of(msgpack(Value(7)), Encoding::msgpack).where, "message");
  EXPECT_EQ(error_of(R"({"type": "teleport"})", Encoding::json).message(),
            "message.type: unknown message type \"teleport\"");
  EXPECT_EQ(error_of(R"({"state": 1})", Encoding::json).message(), "message.type: missing");
  EXPECT_EQ(error_of(R"([36, 1, 2])", Encoding::json).where, "message");
  EXPECT_EQ(error_of(R"({"type": 36})", Encoding::json).message(), "message.type: expected a text, got an integer");
}

TEST(DecodeErrors, HugeSizesAreRefusedBeforeAnythingIsAllocated) {
  const auto refused = [](std::string bytes, std::string_view what) {
    const DecodeError e = error_of(bytes, Encoding::msgpack);
    EXPECT_NE(e.what.find(what), std::string::npos) << e.message();
    EXPECT_EQ(e.where, "byte 0");
  };
  refused("\xdd\xff\xff\xff\xff", "a list announces 4294967295 elements but only 0 bytes remain");
  refused("\xdf\xff\xff\xff\xff\x01\x02", "a map announces 8589934590 elements but only 2 bytes remain");
  refused(
      "\xdb\xff\xff\xff\xff"
      "abc",
      "a value announces 4294967295 bytes but only 3 remain");
  refused("\xc6\x7f\xff\xff\xff", "announces 2147483647 bytes");
  refused(std::string("\xc9\xff\xff\xff\xf0\x01", 6), "announces 4294967281 bytes");
  // Inside a valid-looking message too.
  std::string inner = "\x93\x24";
  inner += "\xdb\x7f\xff\xff\xff";
  const DecodeError e = error_of(inner, Encoding::msgpack);
  EXPECT_EQ(e.where, "byte 2");
}

TEST(DecodeErrors, DeepNestingIsRefusedWithoutRecursing) {
  std::string lists(200000, '\x91');
  lists += '\x90';
  const DecodeError e = error_of(lists, Encoding::msgpack);
  EXPECT_NE(e.what.find("nest deeper than 256"), std::string::npos) << e.message();

  std::string json = R"({"type": "input", "id": 1, "value": )";
  json += std::string(200000, '[');
  json += std::string(200000, ']');
  json += "}";
  const DecodeError j = error_of(json, Encoding::json);
  EXPECT_NE(j.what.find("nest deeper than 256"), std::string::npos) << j.message();

  // Brackets inside strings do not count.
  std::string quoted = R"({"type": "log", "text": ")" + std::string(1000, '[') + R"("})";
  EXPECT_TRUE(decode(quoted, Encoding::json).ok());

  // Nesting below the limit is fine.
  Value deep = 1;
  for (int i = 0; i < 200; ++i) deep = Value::array({deep});
  const InputRequest request{1, deep};
  for (const auto encoding : {Encoding::json, Encoding::msgpack}) {
    const Decoded d = decode(encode(request, encoding), encoding);
    ASSERT_TRUE(d.ok()) << d.error().message();
    EXPECT_EQ(d.message(), Message(request));
  }
}

TEST(DecodeErrors, TrailingBytesAndInvalidBytes) {
  const std::string bytes = encode(Entered{9}, Encoding::msgpack) + "xy";
  EXPECT_EQ(error_of(bytes, Encoding::msgpack).message(), "byte 3: 2 bytes after the end of the message");
  EXPECT_EQ(error_of("\x92\x24\xc1", Encoding::msgpack).message(), "byte 2: 0xc1 is no MessagePack type");
  EXPECT_EQ(error_of(R"({"type": "entered", "state": 9} x)", Encoding::json).where.rfind("byte ", 0), 0u);
  const DecodeError utf8 = error_of("{\"type\": \"log\", \"text\": \"\xff\"}", Encoding::json);
  EXPECT_EQ(utf8.where.rfind("byte ", 0), 0u);
}

TEST(DecodeErrors, TheSizeLimitHolds) {
  const std::string bytes = encode(LogLine{Severity::info, 1, std::string(1000, 'x')}, Encoding::msgpack);
  DecodeLimits limits;
  limits.max_bytes = 100;
  const Decoded d = decode(bytes, Encoding::msgpack, limits);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.error().what.find("larger than the limit of 100"), std::string::npos);
}

TEST(DecodeErrors, PatchesAndRevisionsAreChecked) {
  const DecodeError op =
      error_of(R"({"type": "start", "id": 1, "patch": [{"op": "delete", "path": "/a"}]})", Encoding::json);
  EXPECT_EQ(op.where, "start.patch[0]");
  EXPECT_NE(op.what.find("unknown JSON Patch operation \"delete\""), std::string::npos);
  const DecodeError value =
      error_of(R"({"type": "switch", "id": 1, "patch": [{"op": "add", "path": "/a"}]})", Encoding::json);
  EXPECT_EQ(value.message(), "switch.patch[0]: JSON Patch \"add\" needs a \"value\"");
  const DecodeError none = error_of(R"({"type": "switch", "id": 1})", Encoding::json);
  EXPECT_EQ(none.message(), "switch.patch: a switch needs a patch or a whole document");
  const DecodeError nil =
      error_of(msgpack(Value::array({tag(MessageType::switch_), 1, 0, nullptr, ""})), Encoding::msgpack);
  EXPECT_EQ(nil.message(), "switch.revision (element 3): a switch needs a patch or a whole document");
  const DecodeError number =
      error_of(msgpack(Value::array({tag(MessageType::switch_), 1, 0, 5, ""})), Encoding::msgpack);
  EXPECT_EQ(number.where, "switch.revision (element 3)");
  const DecodeError document = error_of(R"({"type": "start", "id": 1, "document": "name: patrol"})", Encoding::json);
  EXPECT_EQ(document.message(), "start.document: expected a behavior document (a map), got a text");
}

/// Random buffers and mutations of valid messages: whatever comes out is a message or an error
/// with words in it, and a message decoded from garbage encodes and decodes again.
void fuzz(Encoding encoding, std::uint32_t seed, int rounds) {
  std::mt19937 random(seed);
  const auto samples = testing::samples();
  std::vector<std::string> valid;
  for (const auto& m : samples) valid.push_back(encode(m, encoding));
  const auto byte = [&] { return static_cast<char>(random() & 0xffu); };
  int decoded = 0;
  for (int round = 0; round < rounds; ++round) {
    std::string bytes;
    const auto kind = random() % 6;
    if (kind == 0) {
      bytes.resize(random() % 48);
      for (char& c : bytes) c = byte();
    } else {
      bytes = valid[random() % valid.size()];
      const auto edits = 1 + random() % 4;
      for (std::uint32_t e = 0; e < edits && !bytes.empty(); ++e) {
        const std::size_t at = random() % bytes.size();
        switch (kind) {
          case 1: bytes[at] = byte(); break;                                                     // flip
          case 2: bytes.insert(bytes.begin() + static_cast<std::ptrdiff_t>(at), byte()); break;  // insert
          case 3: bytes.erase(bytes.begin() + static_cast<std::ptrdiff_t>(at)); break;           // delete
          case 4: bytes.resize(at); break;                                                       // truncate
          default: bytes[at] = static_cast<char>(bytes[at] ^ (1 << (random() % 8)));             // one bit
        }
      }
    }
    const Decoded d = decode(bytes, encoding);
    if (d.ok()) {
      ++decoded;
      // Compared by encoding: a NaN from random bytes is a valid number that equals nothing.
      const std::string once = encode(d.message(), encoding);
      const Decoded again = decode(once, encoding);
      ASSERT_TRUE(again.ok()) << "round " << round << ": " << again.error().message();
      ASSERT_EQ(encode(again.message(), encoding), once) << "round " << round;
    } else {
      ASSERT_FALSE(d.error().what.empty()) << "round " << round;
    }
  }
  // Some mutations keep a message valid (a changed id or text); most do not.
  EXPECT_GT(decoded, 0);
  EXPECT_LT(decoded, rounds);
}

TEST(DecodeErrors, FuzzMessagePack) {
  fuzz(Encoding::msgpack, 1, 30000);
}
TEST(DecodeErrors, FuzzJson) {
  fuzz(Encoding::json, 2, 30000);
}

}  // namespace
}  // namespace tandem::link
