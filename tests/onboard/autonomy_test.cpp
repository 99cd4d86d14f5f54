// The autonomy gate over the link: a blocked outcome becomes an outcome request; the operator
// confirms it (the transition follows), forces another outcome, or raises the level.
#include "onboard/support.hpp"

namespace tandem::onboard::testing {
namespace {

using link::StatusKind;

constexpr std::uint16_t kProceed = 0, kAbort = 1;  // outcome indices of /ask

TEST_F(OnboardTest, BlockedOutcomeIsRequestedAndConfirmationTakesIt) {
  robot();
  auto op = connect(kOperatorToken);
  auto supervisor = connect(kSupervisorToken);
  const auto from = op->mark();
  start_running(*supervisor, "Asking", Autonomy::high);

  const auto request = op->wait_for<link::OutcomeRequest>({}, from);
  ASSERT_TRUE(request) << "proceed needs more than high: the robot asks";
  EXPECT_EQ(request->state, state_id_of("/ask"));
  EXPECT_EQ(request->outcome, kProceed);
  EXPECT_EQ(request->required, Autonomy::high);
  // The request stands: the state is still active and nothing left it.
  auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_TRUE(is_active(*snap, "/ask"));
  EXPECT_TRUE(op->all<link::Transition>(left("/ask"), from).empty());

  // A confirmation for another outcome than the requested one is refused and changes nothing.
  auto f = op->command(link::Confirm{0, {"/ask", "abort"}});
  EXPECT_FALSE(f.accepted);
  EXPECT_FALSE(f.reason.empty());
  snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_TRUE(is_active(*snap, "/ask"));

  f = op->command(link::Confirm{0, {"", "proceed"}});
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto transition = op->wait_for<link::Transition>(left("/ask"), from);
  ASSERT_TRUE(transition);
  EXPECT_EQ(transition->outcome, kProceed);
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/wait"), from));
  const auto finished = op->status(StatusKind::finished, from);
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->detail, "finished");
  EXPECT_EQ(op->all<link::Transition>(left("/ask"), from).size(), 1u);

  // Nothing is requested any more.
  f = op->command(link::Confirm{});
  EXPECT_FALSE(f.accepted);
}

TEST_F(OnboardTest, ForcedOutcomeBypassesTheGate) {
  robot();
  auto op = connect(kOperatorToken);
  auto supervisor = connect(kSupervisorToken);
  const auto from = op->mark();
  start_running(*supervisor, "Asking", Autonomy::high);
  ASSERT_TRUE(op->wait_for<link::OutcomeRequest>({}, from));

  const auto f = op->command(link::Force{0, {"abort", "/ask"}});
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto transition = op->wait_for<link::Transition>(left("/ask"), from);
  ASSERT_TRUE(transition);
  EXPECT_EQ(transition->outcome, kAbort);
  const auto finished = op->status(StatusKind::finished, from);
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->detail, "aborted");
  EXPECT_TRUE(op->all<link::Entered>(entered("/wait"), from).empty()) << "abort leads out, not to /wait";
}

TEST_F(OnboardTest, ForceWorksWithoutRequestAndRefusesUnknownOutcomes) {
  robot();
  auto op = connect(kOperatorToken);
  auto supervisor = connect(kSupervisorToken);
  const auto from = op->mark();
  start_running(*supervisor, "Waiting");
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/wait"), from));

  auto f = op->command(link::Force{0, {"no_such_outcome", ""}});
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("no_such_outcome"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::rejected) << "the behavior's own refusal";
  f = op->command(link::Force{0, {"done", "/nowhere"}});
  EXPECT_FALSE(f.accepted);

  f = op->command(link::Force{0, {"done", ""}});  // the active state
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto finished = op->status(StatusKind::finished, from);
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->detail, "finished");
  EXPECT_EQ(op->all<link::Transition>(left("/wait"), from).size(), 1u);
}

TEST_F(OnboardTest, RaisingTheLevelLetsTheRequestedOutcomeGoAlone) {
  robot();
  auto op = connect(kOperatorToken);
  auto supervisor = connect(kSupervisorToken);
  const auto from = op->mark();
  start_running(*supervisor, "Asking", Autonomy::high);
  ASSERT_TRUE(op->wait_for<link::OutcomeRequest>({}, from));

  const auto f = op->command(link::SetAutonomy{0, {Autonomy::full}});
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto changed = op->wait_for<link::AutonomyChanged>({}, from);
  ASSERT_TRUE(changed);
  EXPECT_EQ(changed->level, Autonomy::full);
  const auto transition = op->wait_for<link::Transition>(left("/ask"), from);
  ASSERT_TRUE(transition);
  EXPECT_EQ(transition->outcome, kProceed);
  ASSERT_TRUE(op->status(StatusKind::finished, from));
}

TEST_F(OnboardTest, AtFullAutonomyNothingIsAsked) {
  robot();
  auto op = connect();
  const auto from = op->mark();
  start_running(*op, "Asking", Autonomy::full);
  const auto finished = op->status(StatusKind::finished, from);
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->detail, "finished");
  EXPECT_TRUE(op->all<link::OutcomeRequest>({}, from).empty());
  const auto transition = op->wait_for<link::Transition>(left("/ask"), from);
  ASSERT_TRUE(transition);
  EXPECT_EQ(transition->outcome, kProceed);
}

TEST_F(OnboardTest, AttachShowsThePendingRequest) {
  robot();
  auto supervisor = connect();
  start_running(*supervisor, "Asking", Autonomy::low);
  ASSERT_TRUE(supervisor->wait_for<link::OutcomeRequest>());
  // A client that joins late learns of the request from its attach.
  auto late = connect(kObserverToken);
  const auto from = late->mark();
  const auto snap = late->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->autonomy, Autonomy::low);
  EXPECT_TRUE(is_active(*snap, "/ask"));
  const auto request = late->wait_for<link::OutcomeRequest>({}, from);
  ASSERT_TRUE(request);
  EXPECT_EQ(request->state, state_id_of("/ask"));
  EXPECT_EQ(request->outcome, kProceed);
}

}  // namespace
}  // namespace tandem::onboard::testing
