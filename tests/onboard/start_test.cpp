// Starts over the link: the robot's own version by name, a JSON Patch against it with the hash of
// the result, a whole document the robot does not have, and versions the robot must refuse.
#include "onboard/support.hpp"

namespace tandem::onboard::testing {
namespace {

using link::StatusKind;

/// The "Counting" document with the Counter's rate changed: another version of the same behavior.
Value counting_variant() {
  Value json = json_of(kCounting);
  json["root"]["states"][0]["rate"] = 40;
  return json;
}

TEST_F(OnboardTest, StartsItsOwnVersionByName) {
  robot();
  auto op = connect();
  const auto hash = hash_of(json_of(kCounting));
  const auto library = robot_->onboard->library();
  EXPECT_NE(std::find(library.begin(), library.end(), std::pair<std::string, std::string>{"Counting", hash}),
            library.end())
      << "the library lists the behavior with the hash of its document";

  const auto from = op->mark();
  link::Start start;
  start.behavior = "Counting";
  start.hash = hash;
  const auto f = op->command(start);
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto started = op->status(StatusKind::started, from);
  ASSERT_TRUE(started);
  EXPECT_EQ(started->name, "Counting");
  EXPECT_EQ(started->behavior, model::behavior_id_of(hash));
  EXPECT_EQ(started->command, f.command);
  EXPECT_EQ(started->autonomy, Autonomy::high) << "the level it starts with: the robot's default";
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/count"), from));

  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->name, "Counting");
  EXPECT_EQ(snap->hash, hash);
  EXPECT_EQ(snap->behavior, model::behavior_id_of(hash));
  EXPECT_TRUE(is_active(*snap, "/count"));
  EXPECT_EQ(snap->autonomy, Autonomy::high) << "the robot's default level";
}

TEST_F(OnboardTest, StartsByNameWithoutHashWithParametersAndAutonomy) {
  robot();
  auto op = connect();
  const auto from = op->mark();
  link::Start start;
  start.behavior = "Hello World";
  start.parameters = {{"greeting", "Hi from the test"}, {"pause", 0.05}};
  start.autonomy = Autonomy::low;
  const auto f = op->command(start);
  ASSERT_TRUE(f.accepted) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::none);
  const auto began = op->status(StatusKind::started, from);
  ASSERT_TRUE(began);
  EXPECT_EQ(began->autonomy, Autonomy::low) << "the level the start asked for";
  const auto log = op->wait_for<link::LogLine>(
      [](const link::LogLine& l) { return l.text.find("Hi from the test") != std::string::npos; }, from);
  ASSERT_TRUE(log) << "the parameter reached the Log state";
  EXPECT_EQ(log->state, state_id_of("/greet"));
  const auto finished = op->status(StatusKind::finished, from);
  ASSERT_TRUE(finished);
  EXPECT_EQ(finished->detail, "finished");
  EXPECT_EQ(finished->name, "Hello World");
}

TEST_F(OnboardTest, StartsWithPatchAgainstItsOwnVersionAndVerifiesTheResultingHash) {
  robot();
  auto op = connect();
  const Value own = json_of(kCounting);
  const Value wanted = counting_variant();
  const auto wanted_hash = hash_of(wanted);
  ASSERT_NE(wanted_hash, hash_of(own));

  const auto from = op->mark();
  link::Start start;
  start.behavior = "Counting";
  start.hash = wanted_hash;
  start.revision = link::Patch{Value::diff(own, wanted)};
  const auto f = op->command(start);
  ASSERT_TRUE(f.accepted) << f.reason;
  const auto started = op->status(StatusKind::started, from);
  ASSERT_TRUE(started);
  EXPECT_EQ(started->behavior, model::behavior_id_of(wanted_hash)) << "the patched version runs, not the library's";

  const auto structure = op->structure();
  ASSERT_TRUE(structure);
  EXPECT_EQ(structure->behavior, model::behavior_id_of(wanted_hash));
  EXPECT_EQ(structure->document["root"]["states"][0]["rate"], 40);
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->hash, wanted_hash);
}

TEST_F(OnboardTest, StartsWholeDocumentItDoesNotHaveAndKeepsIt) {
  robot();
  auto op = connect();
  Value json = json_of(kCounting);
  json["name"] = "Counting Elsewhere";
  const auto hash = hash_of(json);

  auto from = op->mark();
  link::Start start;
  start.behavior = "Counting Elsewhere";
  start.hash = hash;
  start.revision = link::Document{json};
  auto f = op->command(start);
  ASSERT_TRUE(f.accepted) << f.reason;
  auto started = op->status(StatusKind::started, from);
  ASSERT_TRUE(started);
  EXPECT_EQ(started->name, "Counting Elsewhere");
  EXPECT_EQ(started->behavior, model::behavior_id_of(hash));
  ASSERT_TRUE(op->wait_for<link::Entered>(entered("/count"), from));

  // The robot keeps the version it ran: the next start costs only the name.
  from = op->mark();
  ASSERT_TRUE(op->command(link::Preempt{}).accepted);
  ASSERT_TRUE(op->status(StatusKind::finished, from));
  from = op->mark();
  f = op->start("Counting Elsewhere");
  ASSERT_TRUE(f.accepted) << f.reason;
  started = op->status(StatusKind::started, from);
  ASSERT_TRUE(started);
  EXPECT_EQ(started->behavior, model::behavior_id_of(hash));
}

TEST_F(OnboardTest, WrongHashIsRefusedAndNothingStarts) {
  robot();
  auto op = connect();
  const Value own = json_of(kCounting);
  const auto from = op->mark();

  link::Start by_name;
  by_name.behavior = "Counting";
  by_name.hash = "0123456789abcdef";
  auto f = op->command(by_name);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("version mismatch"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::version);
  EXPECT_NE(f.reason.find("0123456789abcdef"), std::string::npos) << "names the hash wanted: " << f.reason;
  EXPECT_NE(f.reason.find(hash_of(own)), std::string::npos) << "names the robot's version: " << f.reason;

  // A patch whose result is not the version the sender meant.
  link::Start patched;
  patched.behavior = "Counting";
  patched.hash = hash_of(own);  // the hash of the base, not of the result
  patched.revision = link::Patch{Value::diff(own, counting_variant())};
  f = op->command(patched);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("version mismatch"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::version);

  // A whole document that is not the one the hash names.
  link::Start whole;
  whole.behavior = "Counting";
  whole.hash = hash_of(own);
  whole.revision = link::Document{counting_variant()};
  f = op->command(whole);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("version mismatch"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::version);

  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->behavior, 0u) << "nothing runs";
  EXPECT_TRUE(op->all<link::Status>({}, from).empty()) << "no status: nothing started, nothing was prepared";
  EXPECT_TRUE(op->all<link::Entered>({}, from).empty());
}

TEST_F(OnboardTest, StartsTheRobotCannotServeAreRefusedWithTheReason) {
  robot();
  auto op = connect();

  link::Start unknown;
  unknown.behavior = "No Such Behavior";
  auto f = op->command(unknown);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("send the whole document"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::unknown_behavior);

  link::Start bad_patch;
  bad_patch.behavior = "Counting";
  bad_patch.revision = link::Patch{Value::array({{{"op", "remove"}, {"path", "/root/states/7"}}})};  // no such state
  f = op->command(bad_patch);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("the patch does not apply"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::patch);

  link::Start inconsistent;
  inconsistent.behavior = "Counting";
  Value json = json_of(kCounting);
  json["root"]["states"][0]["transitions"]["done"] = "nowhere";
  inconsistent.revision = link::Document{json};
  f = op->command(inconsistent);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("consistency check"), std::string::npos) << f.reason;
  EXPECT_NE(f.reason.find("nowhere"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::invalid) << "found by the worker's check, reported by the executive";

  Value unreadable = json_of(kCounting);
  unreadable["root"] = 7;
  inconsistent.revision = link::Document{unreadable};
  f = op->command(inconsistent);
  EXPECT_FALSE(f.accepted);
  EXPECT_EQ(f.code, link::FeedbackCode::invalid) << f.reason;

  link::Start bad_parameter;
  bad_parameter.behavior = "Hello World";
  bad_parameter.parameters = {{"no_such_parameter", 1}};
  f = op->command(bad_parameter);
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("no_such_parameter"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::parameters);

  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->behavior, 0u) << "nothing runs";
}

TEST_F(OnboardTest, SecondStartWhileOneRunsIsRefusedAndTheFirstGoesOn) {
  robot();
  auto op = connect();
  start_running(*op, "Counting");
  const auto f = op->start("Waiting");
  EXPECT_FALSE(f.accepted);
  EXPECT_NE(f.reason.find("preempt it first"), std::string::npos) << f.reason;
  EXPECT_EQ(f.code, link::FeedbackCode::busy);
  const auto snap = op->attach();
  ASSERT_TRUE(snap);
  EXPECT_EQ(snap->name, "Counting");
  EXPECT_TRUE(is_active(*snap, "/count"));
}

}  // namespace
}  // namespace tandem::onboard::testing
