// An unreliable link: through a proxy that loses, delays and reorders messages and cuts
// connections, every command of a client still reaches the robot exactly once and every feedback
// comes back, thanks to retransmission on the client and deduplication on the robot.

#include "link/support/fault_proxy.hpp"

#include <gtest/gtest.h>

#include <iostream>
#include <map>
#include <mutex>

#include "link/support/probes.hpp"
#include "tandem/link/websocket.hpp"

namespace tandem::link {
namespace {

using namespace std::chrono_literals;
using testing::ClientProbe;
using testing::eventually;
using testing::FaultAction;
using testing::FaultDice;
using testing::FaultPlan;
using testing::FaultProxy;
using testing::ServerProbe;

TEST(FaultDice, TheSameSeedMakesTheSameDecisions) {
  const FaultPlan plan{42, 0.2, 0.2, 0.2, 10ms, 0.05, 1};
  FaultDice a(plan, 3, 0), b(plan, 3, 0), other_direction(plan, 3, 1),
      other_seed({43, 0.2, 0.2, 0.2, 10ms, 0.05, 1}, 3, 0);
  EXPECT_EQ(a.next().action, FaultAction::forward) << "the first frame is spared";
  (void)b.next();
  (void)other_direction.next();
  (void)other_seed.next();
  int differences = 0, seed_differences = 0, faults = 0;
  for (int i = 0; i < 1000; ++i) {
    const auto x = a.next();
    const auto y = b.next();
    ASSERT_EQ(x.action, y.action) << i;
    ASSERT_EQ(x.delay, y.delay) << i;
    differences += x.action != other_direction.next().action;
    seed_differences += x.action != other_seed.next().action;
    faults += x.action != FaultAction::forward;
  }
  EXPECT_GT(differences, 0);
  EXPECT_GT(seed_differences, 0);
  EXPECT_GT(faults, 300) << "about 1 - 0.95 * 0.8 * 0.8 * 0.8 of the frames";
  EXPECT_LT(faults, 700);
}

TEST(FaultProxy, PassesEverythingWhenCalm) {
  ServerProbe server_probe;
  WebSocketServer* server_ptr = nullptr;
  server_probe.on_message = [&](const SessionInfo& s, const Message& m) {
    server_ptr->send(s.id, CommandFeedback::accept(*command_id_of(m)));
  };
  WebSocketServer server(testing::server_options(), server_probe.callbacks());
  server_ptr = &server;
  FaultProxy proxy(server.port(), FaultPlan{});
  ClientProbe probe;
  WebSocketClient client(testing::client_options(proxy.port(), testing::kOperatorToken), probe.callbacks());
  client.start();
  std::atomic<int> answered{0};
  for (int i = 0; i < 20; ++i) client.send(Pause{}, [&](const CommandFeedback&) { ++answered; });
  ASSERT_TRUE(eventually([&] { return answered == 20; }));
  const auto counts = proxy.counts();
  EXPECT_EQ(counts.connections, 1);
  EXPECT_EQ(counts.forwarded, 42) << "hello, welcome, 20 commands, 20 feedbacks";
  EXPECT_EQ(counts.dropped + counts.reordered + counts.cuts, 0);
  EXPECT_EQ(client.stats().retransmissions, 0u);
}

TEST(FaultProxy, NoCommandIsLostOrAppliedTwice) {
  constexpr int kCommands = 200;
  std::mutex mutex;
  std::map<CommandId, int> applied;  // by the robot
  ServerProbe server_probe;
  WebSocketServer* server_ptr = nullptr;
  server_probe.on_message = [&](const SessionInfo& s, const Message& m) {
    const CommandId id = *command_id_of(m);
    {
      const std::lock_guard lock(mutex);
      ++applied[id];
    }
    server_ptr->send(s.id, CommandFeedback::accept(id, "applied " + std::to_string(id)));
  };
  auto server_options = testing::server_options();
  server_options.hello_timeout = 2s;
  WebSocketServer server(server_options, server_probe.callbacks());
  server_ptr = &server;

  FaultProxy proxy(server.port(), FaultPlan{7, 0.10, 0.10, 0.10, 20ms, 0.02, 1});
  ClientProbe probe;
  auto options = testing::client_options(proxy.port(), testing::kSupervisorToken);
  options.retransmit_after = 150ms;
  options.handshake_timeout = 2s;
  WebSocketClient client(options, probe.callbacks());
  client.start();

  std::map<CommandId, std::vector<CommandFeedback>> answers;  // by the client
  std::vector<CommandId> ids;
  for (int i = 0; i < kCommands; ++i) {
    const Message m = i % 2 == 0 ? Message(SetAutonomy{0, {Autonomy::high}}) : Message(Confirm{0, {"/a", "done"}});
    ids.push_back(client.send(m, [&](const CommandFeedback& f) {
      const std::lock_guard lock(mutex);
      answers[f.command].push_back(f);
    }));
  }
  ASSERT_TRUE(eventually(
      [&] {
        const std::lock_guard lock(mutex);
        return answers.size() == kCommands;
      },
      120s))
      << "answered " << answers.size() << " of " << kCommands;
  EXPECT_TRUE(eventually([&] { return client.outstanding() == 0; }));

  const std::lock_guard lock(mutex);
  for (const CommandId id : ids) {
    EXPECT_EQ(applied[id], 1) << "command " << id << " applied once";
    ASSERT_EQ(answers[id].size(), 1u) << "command " << id << ": its feedback handler runs once";
    EXPECT_EQ(answers[id][0].reason, "applied " + std::to_string(id)) << "the robot's own feedback, even when repeated";
  }
  EXPECT_EQ(applied.size(), static_cast<std::size_t>(kCommands)) << "nothing else was applied";

  // The faults did happen, and the link got over them.
  const auto counts = proxy.counts();
  EXPECT_GT(counts.dropped, 0);
  EXPECT_GT(counts.reordered, 0);
  EXPECT_GT(counts.delayed, 0);
  EXPECT_GT(counts.cuts, 0);
  EXPECT_GT(counts.connections, 1);
  EXPECT_GT(client.stats().connections, 1u) << "the client reconnected";
  EXPECT_GT(client.stats().retransmissions, 0u);
  const auto stats = server.stats();
  EXPECT_GT(stats.duplicates_answered + stats.duplicates_dropped, 0u) << "copies reached the robot and were caught";
  std::cout << "[ faults   ] connections " << counts.connections << ", forwarded " << counts.forwarded << ", dropped "
            << counts.dropped << ", reordered " << counts.reordered << ", delayed " << counts.delayed << ", cuts "
            << counts.cuts << "; retransmissions " << client.stats().retransmissions << ", duplicates answered "
            << stats.duplicates_answered << ", dropped " << stats.duplicates_dropped << "\n";
}

}  // namespace
}  // namespace tandem::link
