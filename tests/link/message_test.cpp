// The message catalogue: tags, names, command ids, and the bridges to the core's commands and events.

#include <gtest/gtest.h>

#include <set>

#include "link/support/samples.hpp"
#include "tandem/link/message.hpp"

namespace tandem::link {
namespace {

TEST(Message, EveryTypeHasOneTagAndOneName) {
  std::set<std::uint8_t> tags;
  std::set<std::string_view> names;
  for (const MessageType type : all_message_types()) {
    tags.insert(static_cast<std::uint8_t>(type));
    names.insert(name_of(type));
    EXPECT_NE(name_of(type), "unknown");
    EXPECT_LT(static_cast<std::uint8_t>(type), 128) << "tags fit MessagePack's one-byte integers";
    EXPECT_EQ(parse_message_type(name_of(type)), type);
    EXPECT_EQ(message_type_of_tag(static_cast<std::uint8_t>(type)), type);
    EXPECT_EQ(type_of(make_message(type)), type);
  }
  EXPECT_EQ(tags.size(), std::variant_size_v<Message>);
  EXPECT_EQ(names.size(), std::variant_size_v<Message>);
  EXPECT_FALSE(message_type_of_tag(0).has_value());
  EXPECT_FALSE(message_type_of_tag(200).has_value());
  EXPECT_FALSE(parse_message_type("teleport").has_value());
}

TEST(Message, SamplesCoverEveryType) {
  std::set<MessageType> seen;
  for (const auto& m : testing::samples()) seen.insert(type_of(m));
  EXPECT_EQ(seen.size(), std::variant_size_v<Message>);
}

TEST(Message, DirectionFollowsTheTag) {
  EXPECT_TRUE(from_operator(MessageType::hello));
  EXPECT_TRUE(from_operator(MessageType::switch_));
  EXPECT_FALSE(from_operator(MessageType::welcome));
  EXPECT_FALSE(from_operator(MessageType::transition));
}

TEST(Message, CommandsCarryIdsAndNothingElseDoes) {
  for (const auto& m : testing::samples()) {
    const MessageType type = type_of(m);
    const bool command = from_operator(type) && type != MessageType::hello;
    EXPECT_EQ(command_id_of(m).has_value(), command) << name_of(type);
    Message copy = m;
    EXPECT_EQ(set_command_id(copy, 99), command) << name_of(type);
    if (command) {
      EXPECT_EQ(command_id_of(copy), 99u);
    } else {
      EXPECT_EQ(copy, m);
    }
  }
}

TEST(Message, CoreCommandsRoundTrip) {
  const std::vector<Command> commands{
      {1, command::SetAutonomy{Autonomy::full}},
      {2, command::Confirm{"/a", "done"}},
      {3, command::Force{"failed", "/a/b"}},
      {4, command::Lock{"/a"}},
      {5, command::Unlock{""}},
      {6, command::Pause{}},
      {7, command::Resume{}},
      {8, command::Repeat{"/a"}},
      {9, command::Preempt{}},
      {10, command::SetBreakpoint{"/a", true}},
      {11, command::AnswerInput{"/ask", Value{{"x", 3}}}},
  };
  for (const Command& c : commands) {
    const Message m = message_of(c);
    EXPECT_EQ(name_of(m), name_of(c)) << "the protocol names commands as the core does";
    const auto back = command_of(m);
    ASSERT_TRUE(back.has_value()) << name_of(c);
    EXPECT_EQ(back->id, c.id);
    EXPECT_EQ(back->action.index(), c.action.index());
    EXPECT_EQ(message_of(*back), m);
  }
  EXPECT_EQ(std::get<command::Force>(command_of(Force{3, {"failed", "/a/b"}})->action).outcome, "failed");
  EXPECT_FALSE(command_of(Message(Start{})).has_value());
  EXPECT_FALSE(command_of(Message(Transition{})).has_value());
}

TEST(Message, EventsBecomeCompactMessages) {
  Event e;
  e.kind = EventKind::exited;
  e.state = 1234;
  e.outcome = 2;
  EXPECT_EQ(message_of(e), Message(Transition{1234, 2}));
  e.outcome = -1;  // an exit that is no transition (repeat, preempt)
  EXPECT_FALSE(message_of(e).has_value());

  e = Event{};
  e.kind = EventKind::outcome_requested;
  e.state = 7;
  e.outcome = 1;
  e.autonomy = Autonomy::high;
  EXPECT_EQ(message_of(e), Message(OutcomeRequest{7, 1, Autonomy::high}));

  e = Event{};
  e.kind = EventKind::feedback;
  e.command = 55;
  e.accepted = false;
  e.message = "no such outcome";
  EXPECT_EQ(message_of(e), Message(CommandFeedback::refuse(55, FeedbackCode::rejected, "no such outcome")));

  e = Event{};
  e.kind = EventKind::behavior_failed;
  e.path = "/patrol/go";
  e.message = "motor stalled";
  const auto failed = message_of(e, 9, "patrol");
  ASSERT_TRUE(failed.has_value());
  const auto& status = std::get<Status>(*failed);
  EXPECT_EQ(status.kind, StatusKind::failed);
  EXPECT_EQ(status.behavior, 9u);
  EXPECT_EQ(status.detail, "/patrol/go: motor stalled");

  e = Event{};
  e.kind = EventKind::behavior_preempted;
  EXPECT_EQ(std::get<Status>(*message_of(e, 9, "patrol")).detail, "preempted");

  const Value request{{"prompt", "where?"}};
  e = Event{};
  e.kind = EventKind::input_requested;
  e.state = 3;
  e.data = &request;
  EXPECT_EQ(message_of(e), Message(InputRequest{3, request}));

  e = Event{};
  e.kind = EventKind::log;
  e.severity = Severity::error;
  e.state = 3;
  e.message = "boom";
  EXPECT_EQ(message_of(e), Message(LogLine{Severity::error, 3, "boom"}));
}

TEST(Message, ChecksumIgnoresOrderButNotMembership) {
  const std::vector<StateId> a{state_id_of("/a"), state_id_of("/a/b"), state_id_of("/a/c")};
  const std::vector<StateId> b{a[2], a[0], a[1]};
  EXPECT_EQ(checksum_of(a), checksum_of(b));
  const std::vector<StateId> fewer{a[0], a[1]};
  EXPECT_NE(checksum_of(a), checksum_of(fewer));
  const std::vector<StateId> other{a[0], a[1], state_id_of("/a/d")};
  EXPECT_NE(checksum_of(a), checksum_of(other));
  const std::vector<StateId> twice{a[0], a[0]};
  const std::vector<StateId> none;
  EXPECT_NE(checksum_of(twice), checksum_of(none)) << "a pair of equal ids does not cancel out";
  EXPECT_NE(checksum_of(none), checksum_of(std::vector<StateId>{0}));
}

TEST(Message, NamesOfEnumerations) {
  EXPECT_EQ(to_string(Role::operator_), "operator");
  EXPECT_EQ(parse_role("supervisor"), Role::supervisor);
  EXPECT_FALSE(parse_role("admin").has_value());
  EXPECT_EQ(parse_encoding("msgpack"), Encoding::msgpack);
  EXPECT_EQ(parse_status_kind("switched"), StatusKind::switched);
  EXPECT_TRUE(is_permanent(RefusalCode::token));
  EXPECT_FALSE(is_permanent(RefusalCode::timeout));
  EXPECT_FALSE(is_permanent(RefusalCode::busy));
}

}  // namespace
}  // namespace tandem::link
