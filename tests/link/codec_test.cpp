// The two encodings: every message survives a round trip in both, JSON reads like the protocol
// document, and MessagePack is the compact array form.

#include <gtest/gtest.h>

#include "link/support/samples.hpp"
#include "tandem/link/codec.hpp"

namespace tandem::link {
namespace {

[[nodiscard]] Message decoded(std::string_view bytes, Encoding encoding) {
  Decoded d = decode(bytes, encoding);
  if (!d) ADD_FAILURE() << "decode failed: " << d.error().message();
  return d ? std::move(d).message() : Message{};
}

class Codec : public ::testing::TestWithParam<Encoding> {};

TEST_P(Codec, EveryMessageSurvivesARoundTrip) {
  for (const Message& m : testing::samples()) {
    const std::string bytes = encode(m, GetParam());
    const Decoded d = decode(bytes, GetParam());
    ASSERT_TRUE(d.ok()) << name_of(m) << ": " << d.error().message();
    EXPECT_EQ(d.message(), m) << name_of(m);
    EXPECT_EQ(encode(d.message(), GetParam()), bytes) << name_of(m) << ": encoding is deterministic";
  }
}

TEST_P(Codec, DefaultMessagesOfCommandsNeedAnId) {
  for (const MessageType type : all_message_types()) {
    Message m = make_message(type);
    if (type == MessageType::feedback) {
      // Refused by default, without a code: which a decoder refuses (RefusalCodesAreChecked).
      m = CommandFeedback::accept(0);
    }
    const bool command = command_id_of(m).has_value();
    const Decoded d = decode(encode(m, GetParam()), GetParam());
    EXPECT_EQ(d.ok(), !command) << name_of(type);
    if (command) {
      EXPECT_NE(d.error().what.find("command id 0 is reserved"), std::string::npos) << d.error().message();
      EXPECT_EQ(d.error().where.rfind(std::string(name_of(type)) + ".id", 0), 0u) << d.error().where;
      set_command_id(m, 1);
      EXPECT_TRUE(decode(encode(m, GetParam()), GetParam()).ok()) << name_of(type);
    }
  }
}

TEST_P(Codec, CommandIdsStayBelowTwoToThe53) {
  EXPECT_TRUE(decode(encode(Pause{max_command_id, {}}, GetParam()), GetParam()).ok());
  const Decoded d = decode(encode(Pause{max_command_id + 1, {}}, GetParam()), GetParam());
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.error().where.rfind("pause.id", 0), 0u);
}

TEST_P(Codec, InvalidUtf8InTextsNeverBreaksTheEncoder) {
  const LogLine bad{Severity::error, 1, std::string("motor \xff\xfe stalled")};
  const std::string bytes = encode(bad, GetParam());
  const Decoded d = decode(bytes, GetParam());
  ASSERT_TRUE(d.ok()) << d.error().message();
  const auto& text = std::get<LogLine>(d.message()).text;
  EXPECT_NE(text.find("motor"), std::string::npos);
  EXPECT_NE(text.find("stalled"), std::string::npos);
}

TEST_P(Codec, EveryRefusalCodeSurvivesARoundTrip) {
  // Every code there is, by number: the names, the parser and the decoder's range agree.
  for (std::uint8_t n = 1; n <= static_cast<std::uint8_t>(FeedbackCode::unavailable); ++n) {
    const auto code = static_cast<FeedbackCode>(n);
    EXPECT_NE(to_string(code), "unknown") << int{n};
    EXPECT_EQ(parse_feedback_code(to_string(code)), code);
    const Message m = CommandFeedback::refuse(40 + n, code, "why, in words");
    EXPECT_EQ(decoded(encode(m, GetParam()), GetParam()), m) << to_string(code);
  }
  EXPECT_EQ(to_string(static_cast<FeedbackCode>(14)), "unknown");
  EXPECT_FALSE(parse_feedback_code("unknown").has_value());
}

TEST_P(Codec, StartedCarriesTheAutonomyLevelOtherStatusesNone) {
  for (const auto level : {Autonomy::off, Autonomy::low, Autonomy::high, Autonomy::full}) {
    const Message started = Status{StatusKind::started, 5, "patrol", "", 3, level};
    EXPECT_EQ(decoded(encode(started, GetParam()), GetParam()), started);
  }
  const Message finished = Status{StatusKind::finished, 5, "patrol", "done", 0, std::nullopt};
  EXPECT_EQ(decoded(encode(finished, GetParam()), GetParam()), finished);
}

INSTANTIATE_TEST_SUITE_P(BothEncodings, Codec, ::testing::Values(Encoding::json, Encoding::msgpack),
                         [](const auto& info) { return std::string(to_string(info.param)); });

TEST(Json, FieldsHaveReadableNames) {
  const Value t = Value::parse(encode(Transition{1234, 2}, Encoding::json));
  EXPECT_EQ(t, (Value{{"type", "transition"}, {"state", 1234}, {"outcome", 2}}));

  const Value h = Value::parse(encode(Heartbeat{5, 77, Autonomy::high}, Encoding::json));
  EXPECT_EQ(h, (Value{{"type", "heartbeat"}, {"behavior", 5}, {"checksum", 77}, {"autonomy", "high"}}));

  const Value w = Value::parse(encode(Welcome{1, Role::operator_, "rescue-1", 3}, Encoding::json));
  EXPECT_EQ(w["role"], "operator");

  const Value f = Value::parse(encode(Force{12, {"failed", "/patrol/go"}}, Encoding::json));
  EXPECT_EQ(f, (Value{{"type", "force"}, {"id", 12}, {"outcome", "failed"}, {"path", "/patrol/go"}}));
}

TEST(Json, StartCarriesAPatchOrADocumentByName) {
  const Value patch = Value::array({{{"op", "remove"}, {"path", "/states/1"}}});
  const Value with_patch = to_json(Start{7, "patrol", "h", Patch{patch}, Value::object(), Value::object(), {}});
  EXPECT_EQ(with_patch["patch"], patch);
  EXPECT_FALSE(with_patch.contains("document"));
  EXPECT_FALSE(with_patch.contains("autonomy")) << "an absent optional field is left out";

  const Value with_document = to_json(Start{7, "patrol", "h", Document{{{"name", "patrol"}}}, {}, {}, Autonomy::low});
  EXPECT_EQ(with_document["document"]["name"], "patrol");
  EXPECT_EQ(with_document["autonomy"], "low");

  const Decoded both = from_json(Value{
      {"type", "start"}, {"id", 1}, {"behavior", "patrol"}, {"patch", patch}, {"document", {{"name", "patrol"}}}});
  ASSERT_FALSE(both.ok());
  EXPECT_EQ(both.error().message(), "start.patch: give a patch or a document, not both");
}

TEST(Json, MissingFieldsTakeTheirDefaultsButIdsAreRequired) {
  const Decoded lock = decode(R"({"type": "lock", "id": 5})", Encoding::json);
  ASSERT_TRUE(lock.ok()) << lock.error().message();
  EXPECT_EQ(lock.message(), Message(Lock{5, {""}}));

  const Decoded start = decode(R"({"type": "start", "id": 5, "behavior": "patrol"})", Encoding::json);
  ASSERT_TRUE(start.ok()) << start.error().message();
  const auto& s = std::get<Start>(start.message());
  EXPECT_TRUE(std::holds_alternative<std::monostate>(s.revision));
  EXPECT_EQ(s.parameters, Value::object());
  EXPECT_FALSE(s.autonomy.has_value());

  const Decoded no_id = decode(R"({"type": "pause"})", Encoding::json);
  ASSERT_FALSE(no_id.ok());
  EXPECT_EQ(no_id.error().message(), "pause.id: missing");

  const Decoded no_version = decode(R"({"type": "hello", "token": "x"})", Encoding::json);
  ASSERT_FALSE(no_version.ok());
  EXPECT_EQ(no_version.error().message(), "hello.version: missing");
}

TEST(Json, NullParametersAndInputsAreEmpty) {
  const Decoded d =
      decode(R"({"type": "start", "id": 5, "behavior": "b", "parameters": null, "inputs": null})", Encoding::json);
  ASSERT_TRUE(d.ok()) << d.error().message();
  EXPECT_EQ(std::get<Start>(d.message()).parameters, Value::object());
  EXPECT_EQ(std::get<Start>(d.message()).inputs, Value::object());
  Start start{5, "b", "", {}, nullptr, nullptr, {}};
  const Decoded m = decode(encode(start, Encoding::msgpack), Encoding::msgpack);
  ASSERT_TRUE(m.ok()) << m.error().message();
  EXPECT_EQ(std::get<Start>(m.message()).inputs, Value::object());
}

TEST(Json, EnumerationsAreReadByNameOrNumber) {
  const Decoded by_name = decode(R"({"type": "autonomy", "id": 3, "level": "full"})", Encoding::json);
  ASSERT_TRUE(by_name.ok()) << by_name.error().message();
  EXPECT_EQ(by_name.message(), Message(SetAutonomy{3, {Autonomy::full}}));
  const Decoded by_number = decode(R"({"type": "autonomy", "id": 3, "level": 1})", Encoding::json);
  ASSERT_TRUE(by_number.ok());
  EXPECT_EQ(by_number.message(), Message(SetAutonomy{3, {Autonomy::low}}));
  const Decoded wrong = decode(R"({"type": "autonomy", "id": 3, "level": "maximal"})", Encoding::json);
  ASSERT_FALSE(wrong.ok());
  EXPECT_EQ(wrong.error().where, "autonomy.level");
  EXPECT_NE(wrong.error().what.find("off, low, high, full"), std::string::npos);
}

TEST(Json, RefusalCodesAreNames) {
  const Value j = to_json(CommandFeedback::refuse(4, FeedbackCode::switch_condition, "switch refused [locked]"));
  EXPECT_EQ(j["code"], "switch_condition");
  EXPECT_EQ(to_json(CommandFeedback::accept(4))["code"], "none");
  EXPECT_EQ(to_json(Status{StatusKind::started, 1, "b", "", 2, Autonomy::low})["autonomy"], "low");
  EXPECT_FALSE(to_json(Status{StatusKind::ready, 0, "", "", 0, std::nullopt}).contains("autonomy"));
}

TEST(MessagePack, RefusalCodeIsTheLastElementOfFeedback) {
  EXPECT_EQ(Value::from_msgpack(encode(CommandFeedback::refuse(3, FeedbackCode::version, "v"), Encoding::msgpack)),
            (Value::array({static_cast<int>(MessageType::feedback), 3, false, "v", 6})));
  EXPECT_EQ(Value::from_msgpack(encode(Status{StatusKind::started, 9, "b", "", 3, Autonomy::full}, Encoding::msgpack)),
            (Value::array({static_cast<int>(MessageType::status), 1, 9, "b", "", 3, 3})));
}

TEST(Json, UnknownFieldsAreIgnored) {
  const Decoded d = decode(R"({"type": "entered", "state": 9, "comment": "from a newer station"})", Encoding::json);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.message(), Message(Entered{9}));
}

TEST(MessagePack, IsAnArrayWithTheTagFirst) {
  const std::string bytes = encode(Force{12, {"failed", "/a"}}, Encoding::msgpack);
  const Value tree = Value::from_msgpack(bytes);
  ASSERT_TRUE(tree.is_array());
  EXPECT_EQ(tree, (Value::array({static_cast<int>(MessageType::force), 12, "failed", "/a"})));
  EXPECT_EQ(Value::from_msgpack(encode(Heartbeat{5, 77, Autonomy::high}, Encoding::msgpack)),
            (Value::array({static_cast<int>(MessageType::heartbeat), 5, 77, 2})));
}

TEST(MessagePack, RevisionIsOneElementTellingItsKindByType) {
  const auto element = [](const Message& m) { return Value::from_msgpack(encode(m, Encoding::msgpack))[4]; };
  EXPECT_TRUE(element(Start{1, "b", "", std::monostate{}, {}, {}, {}}).is_null());
  EXPECT_TRUE(element(Start{1, "b", "", Patch{Value::array()}, {}, {}, {}}).is_array());
  EXPECT_TRUE(element(Start{1, "b", "", Document{{{"a", 1}}}, {}, {}, {}}).is_object());
}

TEST(MessagePack, TrailingElementsFromANewerVersionAreIgnored) {
  std::string bytes;
  Value::to_msgpack(Value::array({static_cast<int>(MessageType::entered), 9, "extra"}), bytes);
  EXPECT_EQ(decoded(bytes, Encoding::msgpack), Message(Entered{9}));
}

}  // namespace
}  // namespace tandem::link
