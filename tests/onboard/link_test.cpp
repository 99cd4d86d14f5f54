// The robot on a link that breaks: a connection cut through a proxy and restored (the command in
// flight applied once, attach shows where the behavior is), the link-loss policy when no operator
// is there, and a proxy that drops, delays and reorders messages without a command lost or
// applied twice.
#include "link/support/fault_proxy.hpp"

#include <map>

#include "onboard/support.hpp"

namespace tandem::onboard::testing {
namespace {

using link::StatusKind;
using link::testing::eventually;
using link::testing::FaultPlan;
using link::testing::FaultProxy;

/// Asks to proceed, then holds in a long wait: where the behavior is tells whether the
/// confirmation was applied.
const std::string kAskThenHold = R"(format: 1
name: Ask Then Hold
description: Asks the operator, then holds.
author: Tandem tests
date: "2026-01-15"
interface:
  outcomes: [finished, aborted]
root:
  container: state_machine
  initial: ask
  states:
    - name: ask
      implementation: OperatorDecision
      parameters:
        outcomes: [proceed, abort]
        suggestion: proceed
      transitions: {proceed: hold, abort: aborted}
      autonomy: {proceed: high}
      rate: 50
    - name: hold
      implementation: Wait
      parameters:
        seconds: 100000
      transitions: {done: finished}
      rate: 50
)";

[[nodiscard]] std::function<void(link::ClientOptions&)> patient_retransmission() {
  return [](link::ClientOptions& o) {
    o.retransmit_after = 150ms;
    o.handshake_timeout = 2s;
  };
}

class LinkTest : public OnboardTest {
protected:
  void SetUp() override {
    OnboardTest::SetUp();
    library.write("ask_then_hold.yaml", kAskThenHold);
  }
};

TEST_F(LinkTest, ConnectionCutAndRestoredTheCommandInFlightAppliesOnce) {
  robot();
  auto supervisor = connect(kSupervisorToken);
  const auto from = supervisor->mark();
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Ask Then Hold", Autonomy::high));
  ASSERT_TRUE(supervisor->wait_for<link::OutcomeRequest>({}, from));

  // The proxy cuts the first connection at the first frame after the handshake, either way.
  FaultProxy proxy(robot_->port(), FaultPlan{.seed = 3, .cut = 1.0, .spare = 1});
  Operator op(proxy.port(), kOperatorToken, patient_retransmission());
  ASSERT_TRUE(op.welcomed(1));
  proxy.calm();  // connections from now on pass

  const auto f = op.command(link::Confirm{0, {"/ask", "proceed"}});  // sent into the broken link
  EXPECT_TRUE(f.accepted) << f.reason;
  EXPECT_GE(proxy.counts().cuts, 1);
  EXPECT_GE(op.disconnections(), 1);
  ASSERT_TRUE(op.welcomed(2)) << "the client reconnected";

  const auto snap = op.attach();
  ASSERT_TRUE(snap);
  EXPECT_TRUE(is_active(*snap, "/hold")) << "the confirmation was applied";
  EXPECT_FALSE(is_active(*snap, "/ask"));
  EXPECT_EQ(snap->name, "Ask Then Hold");
  ASSERT_TRUE(supervisor->wait_for<link::Entered>(entered("/hold"), from));
  EXPECT_EQ(supervisor->all<link::Transition>(left("/ask"), from).size(), 1u) << "applied once";
}

TEST_F(LinkTest, AfterAReconnectAttachShowsWhatHappenedMeanwhile) {
  robot();
  auto supervisor = connect(kSupervisorToken);
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Ask Then Hold", Autonomy::high));
  ASSERT_TRUE(supervisor->wait_for<link::OutcomeRequest>());

  // Every connection is cut at the first frame after the handshake (the next heartbeat).
  FaultProxy proxy(robot_->port(), FaultPlan{.seed = 5, .cut = 1.0, .spare = 1});
  Operator op(proxy.port(), kObserverToken);
  ASSERT_TRUE(op.welcomed(1));
  ASSERT_TRUE(eventually([&] { return op.disconnections() >= 1; }, kPatience));
  // Meanwhile the behavior moves on.
  ASSERT_TRUE(supervisor->command(link::Confirm{}).accepted);
  ASSERT_TRUE(supervisor->wait_for<link::Entered>(entered("/hold")));

  proxy.calm();
  const auto snap = op.attach();  // sent again until a connection carries it
  ASSERT_TRUE(snap);
  EXPECT_TRUE(is_active(*snap, "/hold"));
  EXPECT_FALSE(is_active(*snap, "/ask"));
  EXPECT_TRUE(op.client().connected());
  EXPECT_GE(proxy.counts().connections, 2);
  EXPECT_GE(proxy.counts().cuts, 1);
}

TEST_F(LinkTest, ConnectedOperatorKeepsTheLinkAliveThoughIdle) {
  robot([](Options& o) { o.engine.link_loss = {.timeout = 500ms, .drop_to = Autonomy::low}; });
  auto supervisor = connect(kSupervisorToken);
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Waiting", Autonomy::high));
  // Thirty heartbeats are three seconds on the robot's clock, six times the link timeout.
  const auto from = supervisor->mark();
  ASSERT_TRUE(eventually([&] { return supervisor->all<link::Heartbeat>({}, from).size() >= 30; }, kPatience));
  EXPECT_TRUE(
      supervisor->all<link::Heartbeat>([](const link::Heartbeat& h) { return h.autonomy != Autonomy::high; }, from)
          .empty())
      << "every heartbeat says high";
  EXPECT_TRUE(supervisor->all<link::AutonomyChanged>({}, from).empty()) << "an open session is a live link";
  EXPECT_FALSE(robot_->log.contains("no operator heard"));
}

TEST_F(LinkTest, LinkLossDropsTheLevelAndWaitingTransitionsKeepWaiting) {
  robot([](Options& o) { o.engine.link_loss = {.timeout = 500ms, .drop_to = Autonomy::low}; });
  auto observer = connect(kObserverToken);  // watches, but is no operator
  {
    auto supervisor = connect(kSupervisorToken);
    ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Ask Then Hold", Autonomy::high));
    ASSERT_TRUE(supervisor->wait_for<link::OutcomeRequest>());
  }  // the operator goes away
  const auto dropped = observer->wait_for<link::AutonomyChanged>();
  ASSERT_TRUE(dropped) << "no operator for the link timeout: the policy applies";
  EXPECT_EQ(dropped->level, Autonomy::low);
  const auto log = observer->wait_for<link::LogLine>(
      [](const link::LogLine& l) { return l.text.find("no operator heard") != std::string::npos; });
  ASSERT_TRUE(log);
  EXPECT_NE(log->text.find("no operator heard for 0.5 s: autonomy dropped to 'low'"), std::string::npos) << log->text;
  EXPECT_NE(log->text.find("waiting transitions keep waiting"), std::string::npos) << log->text;

  auto back = connect(kOperatorToken);
  const auto snap = back->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->autonomy, Autonomy::low) << "a reconnecting operator sees the level the robot dropped to";
  EXPECT_TRUE(is_active(*snap, "/ask")) << "the request still waits";
  EXPECT_TRUE(observer->all<link::Transition>(left("/ask")).empty());
  ASSERT_TRUE(observer->wait_for<link::LogLine>(
      [](const link::LogLine& l) { return l.text.find("operator link restored") != std::string::npos; }));
  // The operator takes over again.
  ASSERT_TRUE(back->command(link::Confirm{}).accepted);
  ASSERT_TRUE(observer->wait_for<link::Entered>(entered("/hold")));
}

TEST_F(LinkTest, LinkLossPolicyKeepKeepsTheLevel) {
  robot([](Options& o) { o.engine.link_loss = {.timeout = 500ms, .drop_to = std::nullopt}; });
  auto observer = connect(kObserverToken);
  {
    auto supervisor = connect(kSupervisorToken);
    ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Waiting", Autonomy::high));
  }
  const auto log = observer->wait_for<link::LogLine>(
      [](const link::LogLine& l) { return l.text.find("no operator heard") != std::string::npos; });
  ASSERT_TRUE(log);
  EXPECT_NE(log->text.find("keeping autonomy 'high'"), std::string::npos) << log->text;
  auto back = connect(kOperatorToken);
  const auto snap = back->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->autonomy, Autonomy::high);
  EXPECT_TRUE(is_active(*snap, "/wait"));
  EXPECT_TRUE(observer->all<link::AutonomyChanged>().empty());
}

/// What went through a faulty link: the changes sent, the changes the robot applied (seen by an
/// observer on a clean link), and the feedback each command got.
struct FaultyRun {
  std::map<Autonomy, int> sent, applied;
  std::map<CommandId, std::vector<link::CommandFeedback>> answers;
  link::testing::FaultCounts faults;
  std::uint64_t retransmissions = 0;
};

class FaultyLinkTest : public LinkTest, public ::testing::WithParamInterface<FaultPlan> {
protected:
  static constexpr int kCommands = 60;

  /// Sends kCommands autonomy changes through a proxy with `plan` and waits for every feedback.
  void run_through(const FaultPlan& plan, bool deduplicate, FaultyRun& run) {
    robot([&](Options& o) { o.server.deduplicate = deduplicate; });
    auto observer = connect(kObserverToken);  // a clean link: sees what the robot did
    auto supervisor = connect(kSupervisorToken);
    ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Waiting", Autonomy::full));
    const auto from = observer->mark();

    FaultProxy proxy(robot_->port(), plan);
    Operator op(proxy.port(), kOperatorToken, patient_retransmission());
    ASSERT_TRUE(op.welcomed(1));
    std::mutex mutex;
    for (int i = 0; i < kCommands; ++i) {
      const Autonomy level = std::array{Autonomy::off, Autonomy::low, Autonomy::high}[i % 3];
      ++run.sent[level];
      op.client().send(link::SetAutonomy{0, {level}}, [&](const link::CommandFeedback& f) {
        const std::lock_guard lock(mutex);
        run.answers[f.command].push_back(f);
      });
    }
    ASSERT_TRUE(eventually(
        [&] {
          const std::lock_guard lock(mutex);
          return run.answers.size() == kCommands;
        },
        std::chrono::milliseconds(120000)))
        << "every command was answered";
    ASSERT_TRUE(eventually([&] { return op.client().outstanding() == 0; }, kPatience));
    ASSERT_TRUE(observer->attach());  // after every change
    for (const auto& c : observer->all<link::AutonomyChanged>({}, from)) ++run.applied[c.level];
    run.faults = proxy.counts();
    run.retransmissions = op.client().stats().retransmissions;
    op.stop();
    std::cout << "[ faults   ] dropped " << run.faults.dropped << ", reordered " << run.faults.reordered << ", delayed "
              << run.faults.delayed << ", cuts " << run.faults.cuts << ", connections " << run.faults.connections
              << ", retransmissions " << run.retransmissions << "\n";
  }
};

TEST_P(FaultyLinkTest, NoCommandIsLostOrAppliedTwice) {
  FaultyRun run;
  ASSERT_NO_FATAL_FAILURE(run_through(GetParam(), true, run));
  for (const auto& [id, feedback] : run.answers) {
    ASSERT_EQ(feedback.size(), 1u) << "command " << id;
    EXPECT_TRUE(feedback.front().accepted) << feedback.front().reason;
  }
  EXPECT_EQ(run.applied, run.sent) << "each change applied exactly once";
  EXPECT_GT(run.faults.dropped, 0);
  EXPECT_GT(run.faults.reordered, 0);
  EXPECT_GT(run.faults.delayed, 0);
  EXPECT_GT(run.retransmissions, 0u) << "commands or their feedback were lost, and sent again";
}

// The control: the same link without the robot's deduplication applies copies again, so the test
// above would see it.
TEST_F(FaultyLinkTest, WithoutDeduplicationCopiesWouldApplyAgain) {
  FaultyRun run;
  ASSERT_NO_FATAL_FAILURE(run_through(
      FaultPlan{.seed = 21, .drop = 0.1, .reorder = 0.1, .delay = 0.1, .max_delay = 20ms, .cut = 0.03, .spare = 1},
      false, run));
  int applied = 0;
  for (const auto& [level, n] : run.applied) applied += n;
  EXPECT_GT(applied, kCommands);
}

INSTANTIATE_TEST_SUITE_P(
    Plans, FaultyLinkTest,
    ::testing::Values(
        FaultPlan{.seed = 7, .drop = 0.15, .reorder = 0.15, .delay = 0.15, .max_delay = 30ms, .cut = 0, .spare = 1},
        FaultPlan{.seed = 21, .drop = 0.1, .reorder = 0.1, .delay = 0.1, .max_delay = 20ms, .cut = 0.03, .spare = 1}),
    [](const ::testing::TestParamInfo<FaultPlan>& info) {
      return info.param.cut > 0 ? std::string("WithCuts") : std::string("WithoutCuts");
    });

}  // namespace
}  // namespace tandem::onboard::testing
