// Who may do what on the robot: a wrong token gets no session; an observer commands nothing; an
// operator may not start, lock or switch; and a command sent twice is applied once.
#include "link/support/raw_websocket.hpp"

#include "onboard/support.hpp"
#include "tandem/link/codec.hpp"

namespace tandem::onboard::testing {
namespace {

using link::StatusKind;
using link::testing::RawWebSocket;

TEST_F(OnboardTest, WrongOrMissingTokenIsRefusedAndLogged) {
  robot();
  for (const std::string token : {"ffffffffffffffffffffffff", ""}) {
    Operator op(robot_->port(), token);
    const auto refusal = op.refused();
    ASSERT_TRUE(refusal) << "token '" << token << "'";
    EXPECT_EQ(refusal->code, link::RefusalCode::token);
    EXPECT_FALSE(op.client().connected());
  }
  EXPECT_TRUE(robot_->log.contains("refused")) << robot_->log.text();
  EXPECT_FALSE(robot_->log.contains("ffffffffffffffffffffffff")) << "the token itself is never logged";
  EXPECT_TRUE(robot_->onboard->executive().snapshot().get().behavior.empty()) << "nothing was started";
}

TEST_F(OnboardTest, ObserverSeesEverythingAndCommandsNothing) {
  robot();
  auto supervisor = connect(kSupervisorToken);
  auto observer = connect(kObserverToken);
  ASSERT_EQ(observer->welcomed()->role, link::Role::observer);
  const auto from = observer->mark();
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Asking", Autonomy::high));
  ASSERT_TRUE(observer->status(StatusKind::started, from)) << "the observer sees the start";
  ASSERT_TRUE(observer->wait_for<link::OutcomeRequest>({}, from)) << "and the request";

  const std::vector<std::pair<link::Message, std::string>> commands = {
      {link::SetAutonomy{0, {Autonomy::full}}, "autonomy"},
      {link::Confirm{}, "confirm"},
      {link::Force{0, {"abort", "/ask"}}, "force"},
      {link::Pause{}, "pause"},
      {link::Preempt{}, "preempt"},
      {link::Lock{0, {"/ask"}}, "lock"},
      {link::Start{0, "Counting", "", {}, Value::object(), Value::object(), std::nullopt}, "start"},
  };
  for (const auto& [message, name] : commands) {
    const auto f = observer->command(message);
    EXPECT_FALSE(f.accepted) << name;
    EXPECT_NE(f.reason.find("an observer commands nothing"), std::string::npos) << name << ": " << f.reason;
    EXPECT_EQ(f.code, link::FeedbackCode::role) << name;
    EXPECT_NE(f.reason.find("\"" + name + "\""), std::string::npos) << name << ": " << f.reason;
  }
  // It may look: attach, structure and userdata are its to ask.
  const auto snap = observer->attach();
  ASSERT_TRUE(snap);
  EXPECT_TRUE(is_active(*snap, "/ask"));
  EXPECT_EQ(snap->autonomy, Autonomy::high) << "its autonomy command changed nothing";
  EXPECT_FALSE(snap->paused);
  EXPECT_TRUE(snap->locked.empty());
  EXPECT_TRUE(observer->structure());
  EXPECT_TRUE(supervisor->all<link::Transition>({}, from).empty()) << "nothing moved";
  EXPECT_TRUE(supervisor->all<link::AutonomyChanged>({}, from).empty());
}

TEST_F(OnboardTest, OperatorMayNotStartLockOrSwitch) {
  robot();
  auto supervisor = connect(kSupervisorToken);
  auto op = connect(kOperatorToken);
  ASSERT_EQ(op->welcomed()->role, link::Role::operator_);

  auto f = op->start("Counting");
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("\"start\" needs the supervisor role, this session has operator"), std::string::npos)
      << f.reason;
  EXPECT_EQ(op->attach()->behavior, 0u) << "nothing started";

  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Counting"));
  const auto from = supervisor->mark();
  f = op->command(link::Lock{0, {"/count"}});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("\"lock\" needs the supervisor role"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::role);

  ASSERT_TRUE(supervisor->command(link::Lock{0, {"/count"}}).accepted);
  const auto structure = supervisor->structure();
  ASSERT_TRUE(structure);
  Value next = structure->document;
  next["root"]["states"][0]["rate"] = 20;
  f = op->command(
      link::Switch{0, structure->behavior, link::Patch{Value::diff(structure->document, next)}, hash_of(next)});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("\"switch\" needs the supervisor role, this session has operator"), std::string::npos)
      << f.reason;
  f = op->command(link::Unlock{});
  EXPECT_FALSE(f.accepted);

  EXPECT_TRUE(supervisor->all<link::Status>({}, from).empty()) << "no switching, no switched";
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->behavior, structure->behavior);
  EXPECT_EQ(snap->locked, std::vector<StateId>{state_id_of("/count")}) << "still locked by the supervisor";

  // What an operator may do, it does.
  f = op->command(link::SetAutonomy{0, {Autonomy::low}});
  EXPECT_TRUE(f.accepted) << f.reason;
  ASSERT_TRUE(supervisor->wait_for<link::AutonomyChanged>({}, from));
}

// ---- duplicates, sent raw so that the copies are exact ----

/// A session on a raw socket, speaking MessagePack; keeps every feedback it receives.
class RawSession {
public:
  RawSession(std::uint16_t port, const std::string& token) : ws_(port) {
    ok_ = ws_.upgraded() &&
          ws_.send_binary(link::encode(link::Hello{link::protocol_version, token, "raw", link::Encoding::msgpack},
                                       link::Encoding::msgpack)) &&
          next<link::Welcome>().has_value();
  }
  [[nodiscard]] bool ok() const noexcept { return ok_; }
  bool send(const link::Message& m) { return ws_.send_binary(link::encode(m, link::Encoding::msgpack)); }
  /// The next message of type T that satisfies `match`, reading frames as needed.
  template <class T>
  std::optional<T> next(const std::function<bool(const T&)>& match = {}) {
    const auto deadline = std::chrono::steady_clock::now() + kPatience;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto frame = ws_.receive(kPatience);
      if (!frame) return std::nullopt;
      auto decoded = link::decode(frame->payload, link::Encoding::msgpack);
      if (!decoded) continue;
      if (const auto* f = std::get_if<link::CommandFeedback>(&decoded.message())) feedback_.push_back(*f);
      if (const T* m = std::get_if<T>(&decoded.message()); m && (!match || match(*m))) return *m;
    }
    return std::nullopt;
  }
  std::optional<link::CommandFeedback> feedback(CommandId id) {
    return next<link::CommandFeedback>([id](const link::CommandFeedback& f) { return f.command == id; });
  }
  [[nodiscard]] const std::vector<link::CommandFeedback>& all_feedback() const noexcept { return feedback_; }
  /// How many feedbacks for `id` came so far.
  [[nodiscard]] std::size_t feedbacks(CommandId id) const {
    return static_cast<std::size_t>(
        std::count_if(feedback_.begin(), feedback_.end(), [id](const auto& f) { return f.command == id; }));
  }

private:
  RawWebSocket ws_;
  bool ok_ = false;
  std::vector<link::CommandFeedback> feedback_;
};

TEST_F(OnboardTest, DuplicateCommandIdsAreAppliedOnceWithTheSameFeedback) {
  robot();
  auto supervisor = connect(kSupervisorToken);
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Counting"));
  ASSERT_TRUE(supervisor->wait_for<link::Entered>(entered("/count")));
  const auto from = supervisor->mark();

  RawSession raw(robot_->port(), kOperatorToken);
  ASSERT_TRUE(raw.ok());
  // Repeat is not idempotent: each one applied exits and enters the Counter again.
  const link::Message repeat = link::Repeat{1001, {"/count"}};
  ASSERT_TRUE(raw.send(repeat));
  ASSERT_TRUE(raw.send(repeat));  // a copy while the first is being applied
  const auto first = raw.feedback(1001);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->accepted) << first->reason;
  ASSERT_TRUE(raw.send(repeat));  // a copy after the feedback: answered again, not applied
  const auto second = raw.feedback(1001);
  ASSERT_TRUE(second);
  EXPECT_EQ(*second, *first);

  // The same id from another connection (a client that reconnected): still once.
  RawSession again(robot_->port(), kOperatorToken);
  ASSERT_TRUE(again.ok());
  ASSERT_TRUE(again.send(repeat));
  const auto third = again.feedback(1001);
  ASSERT_TRUE(third);
  EXPECT_EQ(*third, *first);

  // A fresh id is applied: it also shows that the copies above had the time to do harm.
  ASSERT_TRUE(again.send(link::Repeat{1002, {"/count"}}));
  const auto fresh = again.feedback(1002);
  ASSERT_TRUE(fresh);
  EXPECT_TRUE(fresh->accepted);
  // Two round trips through the tick thread: any feedback of a copy of 1001 has come before.
  for (const CommandId id : {1003u, 1004u}) {
    ASSERT_TRUE(raw.send(link::Attach{id}));
    ASSERT_TRUE(raw.feedback(id));
  }
  // The copy sent at once got no feedback when it came while the first was applied, or the same one.
  EXPECT_GE(raw.feedbacks(1001), 2u);
  EXPECT_LE(raw.feedbacks(1001), 3u);
  for (const auto& f : raw.all_feedback()) {
    if (f.command == 1001) {
      EXPECT_EQ(f, *first);
    }
  }
  ASSERT_TRUE(link::testing::eventually(
      [&] { return supervisor->all<link::Entered>(entered("/count"), from).size() >= 2; }, kPatience));
  ASSERT_TRUE(supervisor->attach());  // a round trip through the tick thread after the repeats
  EXPECT_EQ(counter_log.enters, 3) << "entered at the start and once for each of the two ids";
  EXPECT_EQ(counter_log.exits, 2);
  EXPECT_EQ(supervisor->all<link::Entered>(entered("/count"), from).size(), 2u);
}

/// Sends Repeat of the Counter with one id `copies` times, each after the feedback of the one
/// before; returns how often the Counter was entered in all (once at the start).
int enters_after_copies(Operator& watcher, std::uint16_t port, int copies) {
  RawSession raw(port, kOperatorToken);
  EXPECT_TRUE(raw.ok());
  std::optional<link::CommandFeedback> first;
  for (int i = 0; i < copies; ++i) {
    EXPECT_TRUE(raw.send(link::Repeat{3001, {"/count"}}));
    const auto f = raw.feedback(3001);
    EXPECT_TRUE(f);
    if (!f) return -1;
    if (!first) first = f;
    EXPECT_EQ(*f, *first) << "every copy gets the same feedback";
  }
  for (const CommandId id : {3002u, 3003u}) {  // two round trips through the tick thread
    EXPECT_TRUE(raw.send(link::Attach{id}));
    EXPECT_TRUE(raw.feedback(id));
  }
  (void)watcher.attach();
  return counter_log.enters;
}

TEST_F(OnboardTest, CopiesOfACommandAnsweredAlreadyAreNotAppliedAgain) {
  robot();
  auto supervisor = connect(kSupervisorToken);
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Counting"));
  ASSERT_TRUE(link::testing::eventually([] { return counter_log.enters == 1; }, kPatience));
  EXPECT_EQ(enters_after_copies(*supervisor, robot_->port(), 3), 2);
}

// The control: without the robot's deduplication the same copies apply each time, so the tests
// above would see it.
TEST_F(OnboardTest, WithoutDeduplicationCopiesWouldApplyAgain) {
  robot([](Options& o) { o.server.deduplicate = false; });
  auto supervisor = connect(kSupervisorToken);
  ASSERT_NO_FATAL_FAILURE(start_running(*supervisor, "Counting"));
  ASSERT_TRUE(link::testing::eventually([] { return counter_log.enters == 1; }, kPatience));
  EXPECT_EQ(enters_after_copies(*supervisor, robot_->port(), 3), 4);
}

TEST_F(OnboardTest, DuplicateStartIsPreparedOnce) {
  robot();
  auto observer = connect(kObserverToken);
  const auto from = observer->mark();
  RawSession raw(robot_->port(), kSupervisorToken);
  ASSERT_TRUE(raw.ok());
  const link::Message start = link::Start{2001, "Counting", "", {}, Value::object(), Value::object(), std::nullopt};
  ASSERT_TRUE(raw.send(start));
  ASSERT_TRUE(raw.send(start));
  const auto first = raw.feedback(2001);
  ASSERT_TRUE(first);
  EXPECT_TRUE(first->accepted) << first->reason;
  ASSERT_TRUE(raw.send(start));
  const auto second = raw.feedback(2001);
  ASSERT_TRUE(second);
  EXPECT_EQ(*second, *first) << "not 'is running; preempt it first'";
  ASSERT_TRUE(observer->attach());
  EXPECT_EQ(
      observer->all<link::Status>([](const link::Status& s) { return s.kind == StatusKind::started; }, from).size(),
      1u);
  EXPECT_EQ(observer->all<link::Status>([](const link::Status& s) { return s.kind == StatusKind::error; }, from).size(),
            0u);
  EXPECT_EQ(counter_log.instances, 1) << "built once";
}

}  // namespace
}  // namespace tandem::onboard::testing
