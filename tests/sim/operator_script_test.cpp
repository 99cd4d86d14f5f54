// Operator scripts: the examples read, paths are relative to the script, and mistakes say where.
#include <gtest/gtest.h>

#include "tandem/sim/operator_script.hpp"

using namespace tandem::sim;

namespace {

const std::filesystem::path examples = TANDEM_SOURCE_DIR "/examples/sim";

std::string error_of(const std::string& text) {
  try {
    (void)parse_operator_script(text, "/scripts/op.yaml");
  } catch (const SiteError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(OperatorScript, TheOperatorOfFig5Reads) {
  const OperatorScript s = load_operator_script(examples / "fig5_operator.yaml");
  EXPECT_EQ(s.name, "Fig. 5 operator");
  EXPECT_EQ(s.mission, examples / "../behaviors/site_patrol.yaml");
  EXPECT_EQ(s.site, examples / "earthquake_site.yaml");
  EXPECT_EQ(s.timeline, examples / "fig5_timeline.yaml");
  EXPECT_EQ(s.autonomy, tandem::Autonomy::full);
  EXPECT_EQ(s.time_scale, 20.0);
  ASSERT_EQ(s.steps.size(), 4u);
  const Step& b = s.steps[1];
  EXPECT_EQ(b.label, "b");
  EXPECT_EQ(b.when.kind, Trigger::Kind::request);
  EXPECT_EQ(b.when.state, "/cp3/go");
  EXPECT_EQ(b.when.outcome, "unreachable");
  ASSERT_EQ(b.actions.size(), 3u);
  EXPECT_EQ(b.actions[0].kind, Action::Kind::lock);
  EXPECT_EQ(b.actions[1].kind, Action::Kind::switch_);
  EXPECT_EQ(b.actions[1].file, examples / "site_patrol_b1.yaml");
  EXPECT_EQ(b.actions[2].kind, Action::Kind::unlock);
  EXPECT_EQ(s.steps[0].actions[0].level, tandem::Autonomy::high);
  EXPECT_EQ(s.steps[3].when.kind, Trigger::Kind::finished);
  EXPECT_EQ(s.expect.outcome, "done");
  EXPECT_EQ(s.expect.switches, 2);
  EXPECT_EQ(s.expect.checkpoints.at("cp3"), "skipped");
  EXPECT_EQ(load_operator_script(examples / "fig5_no_operator.yaml").expect.outcome, "failed");
}

TEST(OperatorScript, MistakesSayWhereAndWhat) {
  const std::string head = "format: 1\nmission: m.yaml\n";
  EXPECT_EQ(error_of("format: 1\n"), "/scripts/op.yaml:1:1: an operator script needs 'mission'");
  EXPECT_EQ(error_of(head + "steps:\n  - when: {entered: go}\n"),
            "/scripts/op.yaml:4:21: 'entered' is a state's path, starting with '/' (/cp3/go), not 'go'");
  EXPECT_EQ(error_of(head + "steps:\n  - when: {entered: /a, log: x}\n"),
            "/scripts/op.yaml:4:11: 'when' waits for one thing: entered: PATH, request: PATH, transition: PATH "
            "(each with an optional outcome: NAME), log: TEXT, time: SECONDS or finished: OUTCOME");
  EXPECT_EQ(error_of(head + "steps:\n  - when: {time: 3}\n    do: [{jump: high}]\n"),
            "/scripts/op.yaml:5:11: unknown action 'jump' (autonomy, confirm, force, lock, unlock, switch, wait, "
            "pause, resume, preempt)");
  EXPECT_EQ(error_of(head + "steps:\n  - when: {time: 3}\n    do: [{autonomy: most}]\n"),
            "/scripts/op.yaml:5:21: 'autonomy' is off, low, high or full, not 'most'");
  EXPECT_EQ(error_of(head + "expect: {checkpoints: {cp1: done}}\n"),
            "/scripts/op.yaml:3:29: a checkpoint's status is pending, measured, skipped or failed, not 'done'");
}

TEST(OperatorScript, ForceNeedsAnOutcomeAndPlainWordsAreActions) {
  const std::string head = "format: 1\nmission: m.yaml\nsteps:\n  - when: {time: 1}\n    do:\n";
  EXPECT_EQ(error_of(head + "      - {force: /a}\n"), "/scripts/op.yaml:6:9: 'force' needs 'outcome: NAME'");
  const OperatorScript s =
      parse_operator_script(head + "      - {force: /a, outcome: done}\n      - pause\n      - {wait: 2}\n", "op.yaml");
  ASSERT_EQ(s.steps[0].actions.size(), 3u);
  EXPECT_EQ(s.steps[0].actions[0].outcome, "done");
  EXPECT_EQ(s.steps[0].actions[1].kind, Action::Kind::pause);
  EXPECT_EQ(s.steps[0].actions[2].seconds, 2.0);
}
