// Telemetry on the link: its two encodings, and the coalescer that keeps each topic to one value
// per period while never losing the latest one. Times are given, never measured.
#include <gtest/gtest.h>

#include "tandem/link/auth.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/link/telemetry.hpp"

namespace tandem::link {
namespace {

using namespace std::chrono_literals;
using C = TelemetryCoalescer;

Telemetry value(const std::string& topic, int n) {
  return {topic, Value{{"n", n}}};
}

}  // namespace

TEST(Telemetry, JsonIsTheAgreedShape) {
  const Telemetry t{"sim/site", Value{{"name", "earthquake site"}, {"time", 12.5}}};
  EXPECT_EQ(to_json(t), Value::parse(R"({"type": "telemetry", "topic": "sim/site",
                                         "data": {"name": "earthquake site", "time": 12.5}})"));
  const Decoded d = from_json(Value::parse(R"({"type": "telemetry", "topic": "sim/robot", "data": {"x": 1}})"));
  ASSERT_TRUE(d.ok()) << d.error().message();
  EXPECT_EQ(d.message(), Message(Telemetry{"sim/robot", Value{{"x", 1}}}));
}

TEST(Telemetry, MessagePackIsTagTopicAndData) {
  const std::string bytes = encode(Telemetry{"t", Value{{"x", 1}}}, Encoding::msgpack);
  // fixarray 3, tag 52, fixstr "t", fixmap {"x": 1}
  EXPECT_EQ(bytes, std::string("\x93\x34\xa1t\x81\xa1x\x01", 8));
  const Decoded d = decode(bytes, Encoding::msgpack);
  ASSERT_TRUE(d.ok()) << d.error().message();
  EXPECT_EQ(std::get<Telemetry>(d.message()).data["x"], 1);
}

TEST(Telemetry, OnlyRobotsSendIt) {
  EXPECT_FALSE(from_operator(MessageType::telemetry));
  EXPECT_FALSE(authorize(Role::supervisor, MessageType::telemetry).allowed);
}

TEST(Telemetry, TheFirstValueGoesAtOnceAndLaterOnesWaitForThePeriod) {
  C c(500ms);
  const C::Clock::time_point t0{};
  EXPECT_EQ(c.offer(value("a", 1), t0), value("a", 1));
  EXPECT_EQ(c.offer(value("a", 2), t0 + 100ms), std::nullopt);
  EXPECT_EQ(c.offer(value("a", 3), t0 + 200ms), std::nullopt);  // replaces 2
  EXPECT_EQ(c.coalesced(), 1u);
  EXPECT_EQ(c.next_due(), t0 + 500ms);
  EXPECT_TRUE(c.due(t0 + 499ms).empty());
  EXPECT_EQ(c.due(t0 + 500ms), (std::vector<Telemetry>{value("a", 3)}));
  EXPECT_EQ(c.next_due(), std::nullopt);
  // The period counts from the last value sent.
  EXPECT_EQ(c.offer(value("a", 4), t0 + 900ms), std::nullopt);
  EXPECT_EQ(c.next_due(), t0 + 1000ms);
  EXPECT_EQ(c.offer(value("a", 5), t0 + 2000ms), std::nullopt) << "a waiting value goes first";
  EXPECT_EQ(c.due(t0 + 2000ms), (std::vector<Telemetry>{value("a", 5)}));
}

TEST(Telemetry, TopicsHaveAPeriodEach) {
  C c(500ms);
  const C::Clock::time_point t0{};
  EXPECT_TRUE(c.offer(value("robot", 1), t0));
  EXPECT_TRUE(c.offer(value("site", 1), t0 + 10ms));
  EXPECT_FALSE(c.offer(value("robot", 2), t0 + 20ms));
  EXPECT_FALSE(c.offer(value("site", 2), t0 + 30ms));
  EXPECT_EQ(c.due(t0 + 505ms), (std::vector<Telemetry>{value("robot", 2)}));
  EXPECT_EQ(c.due(t0 + 510ms), (std::vector<Telemetry>{value("site", 2)}));
}

TEST(Telemetry, WithoutAPeriodEveryValueGoes) {
  C c(0ms);
  const C::Clock::time_point t0{};
  for (int i = 0; i < 5; ++i) EXPECT_TRUE(c.offer(value("a", i), t0));
  EXPECT_EQ(c.next_due(), std::nullopt);
}

}  // namespace tandem::link
