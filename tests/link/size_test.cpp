// The bandwidth targets of the robot link (issue 4, DESIGN.md section 6): a transition costs at
// most 8 bytes of MessagePack payload, a heartbeat at most 16. These are the exact sizes that
// docs/protocol.md lists; a change to the wire format that grows them fails here.

#include <gtest/gtest.h>

#include <cstdio>
#include <limits>
#include <random>
#include <set>

#include "tandem/link/codec.hpp"

namespace tandem::link {
namespace {

[[nodiscard]] std::size_t size_of(const Message& m) {
  return encode(m, Encoding::msgpack).size();
}

[[nodiscard]] std::string hex(std::string_view bytes) {
  std::string out;
  for (const char c : bytes) {
    char two[4];
    std::snprintf(two, sizeof two, "%02x ", static_cast<unsigned char>(c));
    out += two;
  }
  if (!out.empty()) out.pop_back();
  return out;
}

constexpr StateId kWorstId = std::numeric_limits<StateId>::max();

TEST(Bandwidth, ATransitionIsEightBytes) {
  const std::string bytes = encode(Transition{0x89abcdefu, 2}, Encoding::msgpack);
  EXPECT_EQ(hex(bytes), "93 24 ce 89 ab cd ef 02") << "fixarray(3), tag 36, uint32 state id, fixint outcome";
  EXPECT_EQ(size_of(Transition{kWorstId, 127}), 8u) << "the largest id with the largest one-byte outcome";
  EXPECT_EQ(size_of(Transition{state_id_of("/patrol/checkpoint_2/move"), 0}), 8u);
  EXPECT_EQ(size_of(Transition{100, 1}), 4u) << "small ids cost less";
  EXPECT_EQ(size_of(Transition{kWorstId, 128}), 9u) << "outcome 128 and above take one more byte";
}

TEST(Bandwidth, NoTransitionOfARealStateExceedsEightBytes) {
  std::mt19937 random(4);  // NOLINT(cert-msc32-c,cert-msc51-cpp): fixed seed, reproducible
  for (int i = 0; i < 10000; ++i) {
    const auto id = static_cast<StateId>(random());
    const auto outcome = static_cast<std::uint16_t>(random() % 128);
    ASSERT_LE(size_of(Transition{id, outcome}), 8u) << id << " " << outcome;
  }
}

TEST(Bandwidth, AHeartbeatIsThirteenBytes) {
  const std::string bytes = encode(Heartbeat{0x01020304u, 0xa1b2c3d4u, Autonomy::high}, Encoding::msgpack);
  EXPECT_EQ(hex(bytes), "94 23 ce 01 02 03 04 ce a1 b2 c3 d4 02");
  EXPECT_EQ(size_of(Heartbeat{kWorstId, kWorstId, Autonomy::full}), 13u);
  EXPECT_LE(size_of(Heartbeat{kWorstId, kWorstId, Autonomy::full}), 16u) << "the target";
  EXPECT_EQ(checksum_of({}), 0u);
  EXPECT_EQ(size_of(Heartbeat{0, checksum_of({}), Autonomy::off}), 5u) << "no behavior running";
}

TEST(Bandwidth, EveryEventMessageHasAFixedWorstCase) {
  // The table of docs/protocol.md, worst cases: state ids of 32 bits, outcome indices below 128,
  // command ids as WebSocketClient makes them (above 2^32).
  const CommandId client_id = (CommandId{0x1fffff} << 32) | 0xffffffffu;
  EXPECT_EQ(size_of(Entered{kWorstId}), 7u);
  EXPECT_EQ(size_of(OutcomeRequest{kWorstId, 127, Autonomy::full}), 9u);
  EXPECT_EQ(size_of(RequestWithdrawn{kWorstId}), 7u);
  EXPECT_EQ(size_of(OutcomeHeld{kWorstId, 127}), 8u);
  EXPECT_EQ(size_of(Locked{kWorstId}), 7u);
  EXPECT_EQ(size_of(Unlocked{kWorstId}), 7u);
  EXPECT_EQ(size_of(Paused{}), 2u);
  EXPECT_EQ(size_of(Resumed{}), 2u);
  EXPECT_EQ(size_of(AutonomyChanged{Autonomy::full}), 3u);
  EXPECT_EQ(size_of(CommandFeedback::accept(client_id)), 14u) << "accepted: no reason, code none";
  EXPECT_EQ(size_of(CommandFeedback::accept(7)), 6u);
  EXPECT_EQ(size_of(CommandFeedback::refuse(7, FeedbackCode::unavailable, "")), 6u) << "every code: one byte";
  EXPECT_EQ(size_of(LogLine{Severity::info, kWorstId, ""}), 9u) << "plus the text";
  EXPECT_EQ(size_of(Status{StatusKind::running, kWorstId, "", "", 0, std::nullopt}), 12u) << "plus name and detail";
  EXPECT_EQ(size_of(Status{StatusKind::started, kWorstId, "", "", 0, Autonomy::full}), 12u)
      << "started: the level in the byte others leave nil";
  // Operator -> robot: commands are rare, but small too.
  EXPECT_EQ(size_of(SetAutonomy{client_id, {Autonomy::high}}), 12u);
  EXPECT_EQ(size_of(Confirm{client_id, {"", ""}}), 13u) << "plus the path and outcome";
  EXPECT_EQ(size_of(Pause{client_id, {}}), 11u);
}

TEST(Bandwidth, TheTableOfTheProtocolDocument) {
  // docs/protocol.md lists these fixed parts; texts, values and documents come on top.
  const CommandId id = (CommandId{0x1fffff} << 32) | 0xffffffffu;  // as a client makes them: 9 bytes
  const struct {
    Message message;
    std::size_t bytes;
  } table[] = {
      {Hello{protocol_version, "", "", Encoding::msgpack}, 6},
      {Start{id, "", "", {}, Value::object(), Value::object(), {}}, 17},
      {SetAutonomy{id, {Autonomy::full}}, 12},
      {Confirm{id, {"", ""}}, 13},
      {Force{id, {"", ""}}, 13},
      {Lock{id, {""}}, 12},
      {Unlock{id, {""}}, 12},
      {Pause{id, {}}, 11},
      {Resume{id, {}}, 11},
      {Repeat{id, {""}}, 12},
      {Preempt{id, {}}, 11},
      {SetBreakpoint{id, {"", true}}, 13},
      {AnswerInput{id, {"", nullptr}}, 13},
      {Attach{id}, 11},
      {Sync{id}, 11},
      {StructureRequest{id}, 11},
      {UserdataRequest{id, "", ""}, 13},
      {Switch{id, kWorstId, Document{Value::object()}, ""}, 18},
      {Welcome{protocol_version, Role::supervisor, "", 1}, 6},
      {Refusal{RefusalCode::token, ""}, 4},
      {Status{StatusKind::finished, kWorstId, "", "", 0, std::nullopt}, 12},
      {Heartbeat{kWorstId, kWorstId, Autonomy::full}, 13},
      {Transition{kWorstId, 127}, 8},
      {Entered{kWorstId}, 7},
      {OutcomeRequest{kWorstId, 127, Autonomy::full}, 9},
      {RequestWithdrawn{kWorstId}, 7},
      {OutcomeHeld{kWorstId, 127}, 8},
      {CommandFeedback::accept(id), 14},
      {LogLine{Severity::info, kWorstId, ""}, 9},
      {InputRequest{kWorstId, nullptr}, 8},
      {Structure{id, kWorstId, nullptr}, 17},
      {UserdataValue{id, "", "", false, nullptr}, 15},
      {Locked{kWorstId}, 7},
      {Unlocked{kWorstId}, 7},
      {Paused{}, 2},
      {Resumed{}, 2},
      {AutonomyChanged{Autonomy::full}, 3},
      {Snapshot{id, kWorstId, "", "", Autonomy::full, false, {}, {}}, 22},
      {Telemetry{"", nullptr}, 4},  // 2 + text + value
  };
  std::set<MessageType> covered;
  for (const auto& row : table) {
    EXPECT_EQ(size_of(row.message), row.bytes) << name_of(row.message);
    covered.insert(type_of(row.message));
  }
  EXPECT_EQ(covered.size(), all_message_types().size()) << "every message type is in the table";
  // What texts and lists add.
  EXPECT_EQ(size_of(LogLine{Severity::info, kWorstId, std::string(31, 'x')}), 9u + 31u) << "up to 31 bytes: +length";
  EXPECT_EQ(size_of(LogLine{Severity::info, kWorstId, std::string(32, 'x')}), 9u + 32u + 1u) << "up to 255: +1";
  EXPECT_EQ(size_of(Snapshot{id, kWorstId, "", "", Autonomy::full, false, {kWorstId, kWorstId}, {}}), 22u + 10u)
      << "5 bytes per state id";
}

TEST(Bandwidth, JsonIsReadableAndLarger) {
  const auto json = encode(Transition{kWorstId, 2}, Encoding::json).size();
  EXPECT_GT(json, 3 * size_of(Transition{kWorstId, 2}));
}

}  // namespace
}  // namespace tandem::link
