// `run: compiled: NAME`: a behavior compiled by code generation, loaded from its behavior plugin
// (the tutorial's Patrol, built by the project's CMake with tandem_add_behavior), tested like a
// document: parameters, inputs, autonomy, its manual sections running, substitutes by implementation
// and by path put into its compiled tree, the scripted operator with a switch to a document, and
// the errors of a test that names no compiled behavior.

#include <gtest/gtest.h>

#include <algorithm>

#include "tandem/model/yaml.hpp"
#include "testing_support.hpp"

namespace tandem::testing {
namespace {

using support::differences;
using support::located;
using support::run_file;
using support::Scratch;
using support::with_compiled;

TestResult run_compiled(const std::string& text, const RunOptions& options = with_compiled()) {
  const Scratch dir;
  return run_file(dir, "patrol.test.yaml", text, options);
}

bool has_event(const TestResult& r, const std::string& line) {
  return std::any_of(r.events.begin(), r.events.end(), [&](const EventRecord& e) { return e.line == line; });
}

std::size_t count_events(const TestResult& r, const std::string& part) {
  return static_cast<std::size_t>(std::count_if(
      r.events.begin(), r.events.end(), [&](const EventRecord& e) { return e.line.find(part) != std::string::npos; }));
}

TEST(CompiledTests, TheExamplesHaveTheCompiledPatrol) {
  ASSERT_NE(support::compiled(), nullptr);
  ASSERT_NE(support::compiled()->find("Patrol"), nullptr)
      << "the tutorial's patrol plugin (TANDEM_EXAMPLE_BEHAVIORS) is not loaded";
}

TEST(CompiledTests, ACompiledBehaviorRunsWithItsManualSectionsParametersAndInputs) {
  const TestResult r = run_compiled(R"(format: 1
name: patrol
run:
  compiled: Patrol
parameters: {checkpoints: 3, survey_ticks: 4}
inputs: {surveyed: 1}
expect:
  outcome: done
  outputs: {surveyed: 3}
  events:
    - log /survey checkpoint 2 surveyed in 4 ticks
    - {event: log, path: /report, message: Surveyed 3 checkpoints., at: 1.6}
    - finished done
)");
  ASSERT_TRUE(r.passed()) << format_result(r);
  EXPECT_EQ(r.events.front().line, "started Patrol");
  // Survey is a state class of the plugin's manual section: its code ran, twice (from 1 to 3).
  EXPECT_EQ(count_events(r, "log info /survey: checkpoint"), 2u);
  EXPECT_FALSE(has_event(r, "log info /survey: checkpoint 1 surveyed in 4 ticks"));
  EXPECT_EQ(r.ended, std::chrono::milliseconds(1600));
}

TEST(CompiledTests, TheSameFileGivesTheSameEvents) {
  const std::string text = "format: 1\nrun: {compiled: Patrol}\nexpect: {outcome: done}\n";
  const TestResult a = run_compiled(text), b = run_compiled(text);
  ASSERT_TRUE(a.passed()) << format_result(a);
  ASSERT_EQ(a.events.size(), b.events.size());
  for (std::size_t i = 0; i < a.events.size(); ++i) EXPECT_EQ(event_line(a.events[i]), event_line(b.events[i]));
}

TEST(CompiledTests, AFailingCompiledTestSaysWhatDiffered) {
  const TestResult r = run_compiled(R"(format: 1
name: patrol
run: {compiled: Patrol}
parameters: {checkpoints: 3}
expect:
  outcome: done
  outputs: {surveyed: 4}
  events: [log /report Surveyed 4 checkpoints.]
)");
  ASSERT_EQ(r.verdict, Verdict::failed) << format_result(r);
  EXPECT_EQ(differences(r), (std::vector<std::string>{
                                "output 'surveyed': expected 4, got 3",
                                "event 1 of 1: expected 'log /report Surveyed 4 checkpoints.', got no such event",
                            }));
  const std::string report = format_result(r);
  EXPECT_NE(report.find("patrol.test.yaml:7:13: output 'surveyed': expected 4, got 3"), std::string::npos) << report;
  EXPECT_NE(report.find("log info /report: Surveyed 3 checkpoints."), std::string::npos) << report;
}

TEST(CompiledTests, ASubstituteByImplementationReplacesAManualSectionsState) {
  const TestResult r = run_compiled(R"(format: 1
run: {compiled: Patrol}
parameters: {checkpoints: 3}
substitutes:
  - implementation: Survey
    returns:
      - {outcome: next, after: 1}
      - {outcome: complete, after: 2, outputs: {count: 9}}
expect:
  outcome: done
  outputs: {surveyed: 9}
  events:
    - {event: log, path: /survey, message: 'substitute for Survey, entered the 1st time', at: 0.5}
    - {event: exited, path: /survey, outcome: next, at: 1.5}
    - {event: exited, path: /survey, outcome: complete, at: 4}
)");
  ASSERT_TRUE(r.passed()) << format_result(r);
  // The Survey of the manual section never ran.
  EXPECT_EQ(count_events(r, "log info /survey: checkpoint"), 0u);

  const TestResult unused = run_compiled(R"(format: 1
run: {compiled: Patrol}
substitutes:
  - implementation: Surveys
    outcome: complete
expect: {outcome: done}
)");
  ASSERT_EQ(unused.verdict, Verdict::error);
  EXPECT_EQ(located(unused.diagnostics),
            (std::vector<std::string>{
                "4:5: substitute-unused: no state uses implementation 'Surveys', so nothing is substituted"}));
}

TEST(CompiledTests, ASubstituteByPathReplacesAStateOfTheCompiledTree) {
  const TestResult r = run_compiled(R"(format: 1
run: {compiled: Patrol}
parameters: {checkpoints: 1, survey_ticks: 1}
substitutes:
  - path: /drive
    outcome: done
    after: 30
expect:
  outcome: done
  outputs: {surveyed: 1}
  events:
    - {event: exited, path: /drive, outcome: done, at: 30}
    - log /survey checkpoint 1 surveyed in 1 ticks
)");
  ASSERT_TRUE(r.passed()) << format_result(r);

  const TestResult mismatch = run_compiled(R"(format: 1
run: {compiled: Patrol}
substitutes:
  - path: /survey
    outcome: finished
  - path: /drvie
    outcome: done
expect: {outcome: done}
)");
  ASSERT_EQ(mismatch.verdict, Verdict::error);
  const auto diagnostics = located(mismatch.diagnostics);
  ASSERT_EQ(diagnostics.size(), 2u) << ::testing::PrintToString(diagnostics);
  EXPECT_EQ(diagnostics[0],
            "4:5: substitute-mismatch: the substitute for /survey returns 'finished', which /survey does not have "
            "(its outcomes: next, complete)");
  EXPECT_EQ(diagnostics[1], "6:5: substitute-unused: there is no state at /drvie to substitute: did you mean /drive?");
}

TEST(CompiledTests, TheManualCreationSectionRunsAndMayRefuseTheParameters) {
  const TestResult r = run_compiled(R"(format: 1
run:
  compiled: Patrol
parameters: {checkpoints: 20, survey_ticks: 1000}
expect: {outcome: done}
)");
  ASSERT_EQ(r.verdict, Verdict::error) << format_result(r);
  ASSERT_EQ(r.diagnostics.size(), 1u) << format_result(r);
  EXPECT_EQ(r.diagnostics[0].code, "build-failed");
  EXPECT_EQ(r.diagnostics[0].where.line, 3u);
  EXPECT_NE(r.diagnostics[0].message.find("a patrol of more than ten minutes of surveys"), std::string::npos)
      << r.diagnostics[0].message;
}

TEST(CompiledTests, TheScriptedOperatorSwitchesACompiledBehaviorToADocument) {
  const Scratch dir;
  const std::string v2 =
      (std::filesystem::path(TANDEM_SOURCE_DIR) / "tests/codegen/data/patrol_v2/patrol.yaml").string();
  const TestResult r = run_file(dir, "switch.test.yaml", R"(format: 1
run: {compiled: Patrol}
parameters: {checkpoints: 2, survey_ticks: 10}
operator:
  - on: entered /survey
    do: switch
    file: )" + v2 + R"(
    parameters: {checkpoints: 2, survey_ticks: 10}
    refused: lock
  - do: lock
    path: /survey
  - do: switch
    file: )" + v2 + R"(
    parameters: {checkpoints: 2, survey_ticks: 10}
  - do: force
    outcome: complete
  - do: unlock
expect:
  outcome: done
  outputs: {surveyed: 0}
  events:
    - exited /survey complete
    - 'log /report Patrol complete: 0 checkpoints surveyed.'
    - log /home Returning to the dock.
)",
                                with_compiled());
  ASSERT_TRUE(r.passed()) << format_result(r);
  EXPECT_TRUE(has_event(r, "switched to 'Patrol' (" + v2 + ")")) << format_result(r);
}

TEST(CompiledTests, AnUnknownNameListsTheCompiledBehaviorsWithTheClosest) {
  const TestResult r = run_compiled("format: 1\nrun:\n  compiled: Patroll\nexpect: {outcome: done}\n");
  ASSERT_EQ(r.verdict, Verdict::error);
  EXPECT_EQ(located(r.diagnostics),
            (std::vector<std::string>{"3:3: behavior-unknown: there is no compiled behavior 'Patroll': did you mean "
                                      "'Patrol'? (compiled behaviors on the behavior path: Patrol)"}));
  EXPECT_NE(format_result(r).find("patrol.test.yaml:3:3: error: there is no compiled behavior 'Patroll'"),
            std::string::npos)
      << format_result(r);

  // Without a behavior plugin, it says where compiled behaviors come from.
  const TestResult none = run_compiled("format: 1\nrun: {compiled: Patrol}\nexpect: {outcome: done}\n", {});
  ASSERT_EQ(none.diagnostics.size(), 1u);
  EXPECT_EQ(none.diagnostics[0].code, "behavior-unknown");
  EXPECT_NE(none.diagnostics[0].message.find("no behavior plugin is loaded"), std::string::npos);
  EXPECT_NE(none.diagnostics[0].message.find("--behavior-path"), std::string::npos);
}

TEST(CompiledTests, ParametersInputsAndExpectationsAreCheckedAgainstItsModel) {
  const TestResult parameters = run_compiled(R"(format: 1
run: {compiled: Patrol}
parameters: {checkpoint: 3, survey_ticks: 0}
expect: {outcome: done}
)");
  ASSERT_EQ(parameters.verdict, Verdict::error);
  EXPECT_EQ(located(parameters.diagnostics),
            (std::vector<std::string>{
                "3:14: parameter-unknown: behavior 'Patrol' has no parameter 'checkpoint': did you mean 'checkpoints'?",
                "3:29: parameter-mismatch: behavior 'Patrol': parameter 'survey_ticks' 0 is below the minimum 1.0"}));

  const TestResult rest = run_compiled(R"(format: 1
run: {compiled: Patrol}
inputs: {surveyd: 1}
expect: {outcome: finished, outputs: {count: 1}}
)");
  ASSERT_EQ(rest.verdict, Verdict::error);
  const auto diagnostics = located(rest.diagnostics);
  ASSERT_EQ(diagnostics.size(), 1u) << ::testing::PrintToString(diagnostics);
  EXPECT_EQ(diagnostics[0],
            "3:10: input-unknown: behavior 'Patrol' has no input key 'surveyd': inputs are its input keys and the "
            "keys of its default userdata");

  const TestResult expectations =
      run_compiled("format: 1\nrun: {compiled: Patrol}\nexpect: {outcome: finished, outputs: {count: 1}}\n");
  EXPECT_EQ(located(expectations.diagnostics),
            (std::vector<std::string>{
                "3:19: bad-value: 'finished' is not an outcome of behavior 'Patrol' (its outcomes: done)",
                "3:39: bad-value: 'count' is not an output key of behavior 'Patrol' (its output keys: surveyed)"}));
}

#ifdef TANDEM_COMPILED_EXAMPLES
// Every test file of the example behaviors, run on the behavior compiled from its document instead
// of the document: the same verdict and the same events, so that what a test says of a document
// holds for the code generated from it (autonomy levels, every operator action, switches,
// substitutes, embedded behaviors).
TEST(CompiledTests, EveryExampleTestGivesTheSameEventsOnTheCompiledBehavior) {
  auto compiled = std::make_shared<codegen::CompiledLibrary>();
  const codegen::BehaviorReport report = compiled->load({std::filesystem::path(TANDEM_COMPILED_EXAMPLES)});
  ASSERT_TRUE(report.ok()) << report.summary();
  const RunOptions options{.compiled = compiled};
  std::size_t compared = 0;
  for (const auto& file : find_test_files({support::examples() / "behaviors"}).files) {
    const TestParse p = load_test(file);
    ASSERT_TRUE(p.ok()) << file;
    if (p.test.target.kind != TargetKind::behavior) continue;
    const TestResult interpreted = run_test(p.test, support::library(), options);
    TestFile as_compiled = p.test;
    as_compiled.target.kind = TargetKind::compiled;
    as_compiled.target.name = model::load_document(p.test.target.file).document.name;
    const TestResult r = run_test(as_compiled, support::library(), options);
    ASSERT_EQ(r.verdict, interpreted.verdict) << file << "\n" << format_result(r);
    ASSERT_EQ(r.events.size(), interpreted.events.size()) << file << "\n" << format_result(r);
    for (std::size_t i = 0; i < r.events.size(); ++i) {
      ASSERT_EQ(event_line(r.events[i]), event_line(interpreted.events[i])) << file << ", event " << i + 1;
    }
    ++compared;
  }
  EXPECT_GE(compared, 20u);
}
#endif

}  // namespace
}  // namespace tandem::testing
