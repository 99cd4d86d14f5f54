// Reading test files: every field of the format, event patterns, discovery of test files, and bad
// test files, each with the diagnostic it gets and where.

#include <gtest/gtest.h>

#include "testing_support.hpp"

namespace tandem::testing {
namespace {

using support::located;
using support::parsed;
using support::Scratch;

TEST(TestFileFormat, ReadsEveryFieldOfABehaviorTest) {
  const TestFile t = parsed(R"(format: 1
name: the whole format
description: every key once
run:
  behavior: ../mission.yaml
parameters: {speed: 2.5, mode: fast}
inputs: {battery: 40}
autonomy: low
time_limit: 90
library: [../more, ../others]
substitutes:
  - path: /drive
    outcome: arrived
    after: 2.5
    outputs: {battery: 55}
  - implementation: Navigate
    returns:
      - {outcome: blocked, after: 1}
      - {outputs: {pose: [1, 2]}}
operator:
  - {at: 1.5, do: lock, path: /drive}
  - {after: 2, do: autonomy, level: full}
  - {on: requested /drive arrived, after: 0.5, do: confirm, outcome: arrived, path: /drive}
  - {do: force, outcome: failed, refused: not active}
  - {do: answer, value: ~, path: /ask}
  - {do: switch, file: v2.yaml, parameters: {speed: 3}}
  - {do: breakpoint, path: /drive, enabled: false}
  - {do: pause}
  - {do: resume, refused: true}
  - {do: preempt}
  - {do: repeat}
  - {do: unlock}
expect:
  outcome: done
  outputs: {battery: 55, pose: {x: 1, y: 2}}
  tolerance: {pose: 0.01}
  events:
    - entered /drive
    - {event: log, severity: warning, message: low battery}
)",
                            "/work/tests/site/mission.test.yaml");
  EXPECT_EQ(t.name, "the whole format");
  EXPECT_EQ(t.description, "every key once");
  EXPECT_EQ(t.target.kind, TargetKind::behavior);
  EXPECT_EQ(t.target.name, "../mission.yaml");
  EXPECT_EQ(t.target.file, std::filesystem::path("/work/tests/mission.yaml"));
  ASSERT_EQ(t.parameters.size(), 2u);
  EXPECT_EQ(t.parameters[0].name, "speed");
  EXPECT_EQ(t.parameters[0].value, Value(2.5));
  EXPECT_EQ(t.parameters[1].value, Value("fast"));
  EXPECT_EQ(t.parameters[1].where.line, 6u);
  ASSERT_EQ(t.inputs.size(), 1u);
  EXPECT_EQ(t.inputs[0].value, Value(40));
  EXPECT_EQ(t.autonomy, Autonomy::low);
  EXPECT_EQ(t.time_limit, std::chrono::seconds(90));
  ASSERT_EQ(t.library.size(), 2u);
  EXPECT_EQ(t.library[1], std::filesystem::path("/work/tests/others"));

  ASSERT_EQ(t.substitutes.size(), 2u);
  EXPECT_EQ(t.substitutes[0].path, "/drive");
  ASSERT_EQ(t.substitutes[0].entries.size(), 1u);
  EXPECT_EQ(t.substitutes[0].entries[0].outcome, "arrived");
  EXPECT_EQ(t.substitutes[0].entries[0].after, std::chrono::milliseconds(2500));
  ASSERT_EQ(t.substitutes[0].entries[0].outputs.size(), 1u);
  EXPECT_EQ(t.substitutes[0].entries[0].outputs[0].value, Value(55));
  EXPECT_EQ(t.substitutes[1].implementation, "Navigate");
  ASSERT_EQ(t.substitutes[1].entries.size(), 2u);
  EXPECT_EQ(t.substitutes[1].entries[0].outcome, "blocked");
  EXPECT_FALSE(t.substitutes[1].entries[1].outcome.has_value());  // returns nothing
  EXPECT_EQ(t.substitutes[1].entries[1].outputs[0].value, Value::parse("[1, 2]"));

  ASSERT_EQ(t.script.size(), 12u);
  const auto& s = t.script;
  EXPECT_EQ(s[0].action, ActionKind::lock);
  EXPECT_EQ(s[0].at, std::chrono::milliseconds(1500));
  EXPECT_EQ(s[0].path, "/drive");
  EXPECT_EQ(s[1].action, ActionKind::autonomy);
  EXPECT_EQ(s[1].after, std::chrono::seconds(2));
  EXPECT_EQ(s[1].level, Autonomy::full);
  EXPECT_EQ(s[2].action, ActionKind::confirm);
  ASSERT_TRUE(s[2].on.has_value());
  EXPECT_EQ(s[2].on->kind, EventKind::outcome_requested);
  EXPECT_EQ(s[2].on->path, "/drive");
  EXPECT_EQ(s[2].on->outcome, "arrived");
  EXPECT_EQ(s[2].after, std::chrono::milliseconds(500));
  EXPECT_EQ(s[2].outcome, "arrived");
  EXPECT_EQ(s[3].action, ActionKind::force);
  EXPECT_EQ(s[3].refused, std::optional<std::string>("not active"));
  EXPECT_FALSE(s[3].at || s[3].after || s[3].on);  // no trigger: at once
  EXPECT_EQ(s[4].action, ActionKind::answer);
  EXPECT_TRUE(s[4].value.is_null());
  EXPECT_EQ(s[5].action, ActionKind::switch_to);
  EXPECT_EQ(s[5].file, std::filesystem::path("/work/tests/site/v2.yaml"));
  ASSERT_EQ(s[5].parameters.size(), 1u);
  EXPECT_EQ(s[6].action, ActionKind::breakpoint);
  EXPECT_FALSE(s[6].enabled);
  EXPECT_EQ(s[7].action, ActionKind::pause);
  EXPECT_EQ(s[8].refused, std::optional<std::string>(""));  // refused: true, for any reason
  EXPECT_EQ(s[9].action, ActionKind::preempt);
  EXPECT_EQ(s[10].action, ActionKind::repeat);
  EXPECT_EQ(s[11].action, ActionKind::unlock);
  EXPECT_EQ(s[11].where.line, 32u);

  EXPECT_EQ(t.expect.status, ExpectedStatus::finished);
  EXPECT_EQ(t.expect.outcome, "done");
  ASSERT_EQ(t.expect.outputs.size(), 2u);
  EXPECT_EQ(t.expect.outputs[0].tolerance, 0);
  EXPECT_EQ(t.expect.outputs[1].tolerance, 0.01);
  EXPECT_EQ(t.expect.outputs[1].value, Value::parse(R"({"x": 1, "y": 2})"));
  ASSERT_EQ(t.expect.events.size(), 2u);
  EXPECT_EQ(t.expect.events[0].kind, EventKind::entered);
  EXPECT_EQ(t.expect.events[1].severity, Severity::warning);
  EXPECT_EQ(t.expect.events[1].message, "low battery");
  EXPECT_EQ(t.expect.events[1].where.line, 39u);
}

TEST(TestFileFormat, ReadsAStateTestWithItsGuardsAndRate) {
  const TestFile t = parsed(R"(format: 1
run:
  state: Decision
  autonomy: {far: high}
  rate: 50
parameters: {outcomes: [near, far], expression: "'far'"}
expect: {outcome: far}
)",
                            "tests/decision.test.yaml");
  EXPECT_EQ(t.name, "decision");  // the file's name without .test.yaml
  EXPECT_EQ(t.target.kind, TargetKind::state);
  EXPECT_EQ(t.target.name, "Decision");
  ASSERT_EQ(t.target.guards.size(), 1u);
  EXPECT_EQ(t.target.guards[0].outcome, "far");
  EXPECT_EQ(t.target.guards[0].level, Autonomy::high);
  EXPECT_EQ(t.target.rate_hz, 50.0);
  EXPECT_EQ(t.autonomy, Autonomy::high);              // the default level
  EXPECT_EQ(t.time_limit, std::chrono::minutes(10));  // the default limit
}

TEST(TestFileFormat, StatusAndFailureExpectations) {
  EXPECT_EQ(parsed("format: 1\nrun: {behavior: b.yaml}\nexpect: {status: preempted}\n").expect.status,
            ExpectedStatus::preempted);
  EXPECT_EQ(parsed("format: 1\nrun: {behavior: b.yaml}\nexpect: {status: running}\n").expect.status,
            ExpectedStatus::running);
  const TestFile failing = parsed("format: 1\nrun: {behavior: b.yaml}\nexpect: {failure: division}\n");
  EXPECT_EQ(failing.expect.status, ExpectedStatus::failed);  // failure: implies status failed
  EXPECT_EQ(failing.expect.failure, "division");
  const TestFile tolerant =
      parsed("format: 1\nrun: {behavior: b.yaml}\nexpect: {outcome: ok, outputs: {a: 1, b: 2}, tolerance: 0.5}\n");
  EXPECT_EQ(tolerant.expect.outputs[0].tolerance, 0.5);  // one tolerance for every output
  EXPECT_EQ(tolerant.expect.outputs[1].tolerance, 0.5);
}

TEST(TestFileFormat, ScalarsReadAsInBehaviorDocuments) {
  const TestFile t = parsed(R"(format: 1
run: {behavior: b.yaml}
inputs: {a: 3, b: 3.0, c: "3", d: true, e: ~, f: 0x10, g: .inf, h: yes}
expect: {outcome: ok}
)");
  ASSERT_EQ(t.inputs.size(), 8u);
  EXPECT_TRUE(t.inputs[0].value.is_number_integer());
  EXPECT_TRUE(t.inputs[1].value.is_number_float());
  EXPECT_EQ(t.inputs[2].value, Value("3"));  // quoted: a text
  EXPECT_EQ(t.inputs[3].value, Value(true));
  EXPECT_TRUE(t.inputs[4].value.is_null());
  EXPECT_EQ(t.inputs[5].value, Value(16));
  EXPECT_TRUE(t.inputs[6].value.is_number_float());
  EXPECT_EQ(t.inputs[7].value, Value("yes"));  // YAML 1.2: not a boolean
}

TEST(TestFileFormat, EnvironmentTextsAndFilesFromTheTestFilesDirectory) {
  const TestFile t = parsed(R"(format: 1
run: {state: Wait}
environment:
  ROBOT_NAME: scout
  EMPTY: ""
  SITE: {file: ../sites/quiet.yaml}
expect: {outcome: done}
)",
                            "/missions/tests/site.test.yaml");
  ASSERT_EQ(t.environment.size(), 3u);
  EXPECT_EQ(t.environment[0].name, "ROBOT_NAME");
  EXPECT_EQ(t.environment[0].value, "scout");
  EXPECT_EQ(t.environment[0].where.line, 4);
  EXPECT_EQ(t.environment[1].value, "");
  EXPECT_EQ(t.environment[2].name, "SITE");
  EXPECT_EQ(t.environment[2].value, "/missions/sites/quiet.yaml");
}

TEST(EventPatterns, LineFormOfEveryKind) {
  struct Case {
    const char* text;
    EventKind kind;
    const char* path;
    const char* outcome;
  };
  const Case cases[] = {
      {"started", EventKind::behavior_started, "", ""},
      {"finished done", EventKind::behavior_finished, "", "done"},
      {"behavior_finished", EventKind::behavior_finished, "", ""},
      {"failed /a", EventKind::behavior_failed, "/a", ""},
      {"preempted", EventKind::behavior_preempted, "", ""},
      {"entered /a/b", EventKind::entered, "/a/b", ""},
      {"exited /a done", EventKind::exited, "/a", "done"},
      {"exited", EventKind::exited, "", ""},
      {"requested /a go", EventKind::outcome_requested, "/a", "go"},
      {"outcome_requested /a", EventKind::outcome_requested, "/a", ""},
      {"withdrawn /a", EventKind::request_withdrawn, "/a", ""},
      {"held /a done", EventKind::outcome_held, "/a", "done"},
      {"paused", EventKind::paused, "", ""},
      {"resumed", EventKind::resumed, "", ""},
      {"locked /a", EventKind::locked, "/a", ""},
      {"unlocked /a", EventKind::unlocked, "/a", ""},
      {"input /ask", EventKind::input_requested, "/ask", ""},
      {"feedback lock", EventKind::feedback, "", "lock"},
  };
  for (const auto& c : cases) {
    std::string error;
    const auto p = parse_event_pattern(c.text, error);
    ASSERT_TRUE(p.has_value()) << c.text << ": " << error;
    EXPECT_EQ(p->kind, c.kind) << c.text;
    EXPECT_EQ(p->path, c.path) << c.text;
    EXPECT_EQ(p->outcome, c.outcome) << c.text;
    EXPECT_EQ(p->text, c.text);
  }
  std::string error;
  const auto log = parse_event_pattern("log /greet Hello,  operator! ", error);
  ASSERT_TRUE(log.has_value());
  EXPECT_EQ(log->path, "/greet");
  EXPECT_EQ(log->message, "Hello,  operator!");  // the rest of the line, inner spaces kept
  const auto anywhere = parse_event_pattern("log Battery low", error);
  ASSERT_TRUE(anywhere.has_value());
  EXPECT_EQ(anywhere->path, "");
  EXPECT_EQ(anywhere->message, "Battery low");
  EXPECT_EQ(parse_event_pattern("autonomy full", error)->level, Autonomy::full);
  EXPECT_EQ(parse_event_pattern("feedback lock refused", error)->accepted, false);
  const auto telemetry = parse_event_pattern("telemetry sim/robot", error);
  ASSERT_TRUE(telemetry.has_value()) << error;
  EXPECT_EQ(telemetry->kind, EventKind::telemetry);
  EXPECT_EQ(telemetry->message, "sim/robot");
  EXPECT_FALSE(parse_event_pattern("telemetry sim/robot now", error).has_value());
}

TEST(EventPatterns, BadLinesSayWhatIsWrong) {
  const std::pair<const char*, const char*> cases[] = {
      {"", "names the event first"},
      {"entred /a", "the event 'entred' does not exist: use started, finished"},
      {"entered a", "'a' in 'entered a' is not a state path: paths start at the root, as in '/a'"},
      {"entered /a done", "says more than this event has: write it as 'entered [PATH]'"},
      {"paused now", "write it as 'paused'"},
      {"autonomy medium", "the autonomy level 'medium' does not exist"},
      {"feedback lock maybe", "a feedback is 'accepted' or 'refused', not 'maybe'"},
  };
  for (const auto& [text, message] : cases) {
    std::string error;
    EXPECT_FALSE(parse_event_pattern(text, error).has_value()) << text;
    EXPECT_NE(error.find(message), std::string::npos) << text << " -> " << error;
  }
}

/// The diagnostics of `text`, located, in file order.
std::vector<std::string> problems(const std::string& text) {
  return located(parse_test(text, "bad.test.yaml").diagnostics);
}

TEST(BadTestFiles, BrokenYamlIsOneSyntaxErrorWhereTheParserGaveUp) {
  const auto p = problems("format: 1\nrun:\n  behavior: [a.yaml\nexpect: {outcome: done}\n");
  ASSERT_EQ(p.size(), 1u);
  // The parser gives up at the end of the text (line 5, after the last newline), still looking for the ']'.
  EXPECT_EQ(p[0], "5:1: yaml-syntax: the YAML is malformed: flow sequence without a closing bracket");
}

TEST(BadTestFiles, EachMistakeIsReportedWhereItIsWritten) {
  const auto p = problems(R"(format: 1
run:
  behaviour: mission.yaml
autonomy: medium
time_limit: -3
operator:
  - {at: 1, do: jump}
  - {do: force}
  - {do: lock, level: high}
  - {at: 1, after: 2, do: pause}
  - {do: lock, path: drive}
expect:
  outcom: done
)");
  const std::vector<std::string> expected = {
      "3:3: unknown-key: 'behaviour' is not a key of run: did you mean 'behavior'?",
      "3:3: missing-field: run: says neither 'state:' (an implementation), 'behavior:' (a document) nor "
      "'compiled:' (a generated behavior): give it exactly one",
      "4:11: bad-value: the autonomy level 'medium' does not exist: use off, low, high or full",
      "5:13: bad-value: time_limit must be a number of seconds from 0 to 1e9, not '-3'",
      "7:17: bad-value: the operator action 'jump' does not exist: use confirm, force, autonomy, lock, unlock, pause, "
      "resume, preempt, repeat, answer, switch, breakpoint",
      "8:5: missing-field: 'force' needs 'outcome:' (the outcome to force)",
      "9:16: key-not-allowed: 'level' does not apply to 'lock'",
      "10:5: bad-value: an operator step has both 'at:' and 'after:': keep one",
      "11:22: bad-value: the path 'drive' is not a state path: paths start at the root, as in '/drive'",
      "13:3: unknown-key: 'outcom' is not a key of expect: did you mean 'outcome'?",
      "13:3: missing-field: expect: says neither 'outcome:' nor 'status:' (finished, failed, preempted or running): "
      "say how the run ends",
  };
  EXPECT_EQ(p, expected);
}

TEST(BadTestFiles, EnvironmentIsNamesWithTextsOrFiles) {
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait}\nenvironment: [SITE]\nexpect: {outcome: done}\n"),
            std::vector<std::string>{"3:14: wrong-type: environment must be a mapping, not a list"});
  EXPECT_EQ(problems(R"(format: 1
run: {state: Wait}
environment:
  SITE: {path: site.yaml}
  "A=B": x
  LIST: [1, 2]
  FILE: {file: ""}
expect: {outcome: done}
)"),
            (std::vector<std::string>{
                "4:9: wrong-type: environment: SITE must be a text or {file: PATH}, not a mapping",
                "5:4: bad-value: 'A=B' is not an environment variable's name",
                "6:9: wrong-type: environment: LIST must be a text, not a list",
                "7:17: bad-value: environment: FILE: file must not be empty",
            }));
}

TEST(BadTestFiles, FormatRunAndExpectAreRequired) {
  EXPECT_EQ(problems("name: nothing\n"),
            (std::vector<std::string>{
                "1:1: format-missing: the test file does not say its format version: add 'format: 1' as its first "
                "line",
                "1:1: missing-field: the test does not say what it runs: add 'run:' with 'behavior: FILE' or 'state: "
                "IMPLEMENTATION'",
                "1:1: missing-field: the test expects nothing: add 'expect:' with at least 'outcome:' or 'status:'"}));
  EXPECT_EQ(problems(""),
            (std::vector<std::string>{"1:1: missing-field: the file is empty: a test file starts with 'format: 1'"}));
  EXPECT_EQ(problems("- a list\n"),
            (std::vector<std::string>{"1:1: wrong-type: a test file must be a mapping starting with 'format: 1', not "
                                      "a list"}));
  EXPECT_EQ(problems("format: 2\nrun: {behavior: b.yaml}\nexpect: {outcome: ok}\n"),
            (std::vector<std::string>{"1:9: format-unsupported: the test file is written in format 2, but this Tandem "
                                      "reads test formats up to 1: update Tandem to read it"}));
}

TEST(BadTestFiles, TargetsMustBeOneAndFitTheirKind) {
  EXPECT_EQ(problems("format: 1\nrun: {behavior: b.yaml, state: Wait}\nexpect: {outcome: ok}\n"),
            (std::vector<std::string>{"2:6: state-kind: run: has more than one of 'state:', 'behavior:' and "
                                      "'compiled:': keep one"}));
  EXPECT_EQ(problems("format: 1\nrun: {behavior: b.yaml, rate: 5}\nexpect: {outcome: ok}\n"),
            (std::vector<std::string>{"2:25: key-not-allowed: 'rate' applies to a state test only: a behavior's "
                                      "states say their own in its document"}));
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait, rate: 0}\nexpect: {outcome: ok}\n"),
            (std::vector<std::string>{"2:26: bad-value: run: rate must be a number of ticks per second above 0"}));
}

TEST(BadTestFiles, ExpectationsThatContradictThemselves) {
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait}\nexpect: {outcome: done, status: failed}\n"),
            (std::vector<std::string>{"3:9: bad-value: an expected outcome goes with 'status: finished' only: a "
                                      "behavior that is failed has no outcome"}));
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait}\nexpect: {status: finished, failure: boom}\n"),
            (std::vector<std::string>{"3:28: bad-value: 'failure:' goes with 'status: failed' only"}));
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait}\nexpect: {outcome: done, outputs: {a: 1}, tolerance: {b: 1}}\n"),
            (std::vector<std::string>{"3:54: bad-value: tolerance for 'b', which expect: outputs: does not list"}));
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait}\nexpect: {status: done}\n"),
            (std::vector<std::string>{
                "3:18: bad-value: the status 'done' does not exist: use finished, failed, preempted or running"}));
}

TEST(BadTestFiles, SubstitutesNeedOneTargetAndOneForm) {
  EXPECT_EQ(problems(R"(format: 1
run: {behavior: b.yaml}
substitutes:
  - {outcome: done}
  - {path: /a, implementation: Wait, outcome: done}
  - {path: /a, outcome: done, returns: [{outcome: done}]}
  - {path: /, outcome: done}
  - {path: /a, returns: [{outcome: done, outputs: [1]}, {result: x}]}
expect: {outcome: ok}
)"),
            (std::vector<std::string>{
                "4:5: missing-field: a substitute says neither 'path:' (a state) nor 'implementation:' (every state "
                "of one): give it one",
                "5:5: bad-value: a substitute has both 'path:' and 'implementation:': keep one",
                "6:16: key-not-allowed: 'outcome' and 'returns:' do not go together: put it in an entry of "
                "'returns:'",
                "7:12: bad-value: the root cannot be substituted: substitute its states",
                "8:51: wrong-type: outputs must be a mapping, not a list",
                "8:58: unknown-key: 'result' is not a key of an entry of returns (known: outcome, after, outputs)",
            }));
}

TEST(BadTestFiles, YamlFeaturesTheFormatDoesNotUse) {
  EXPECT_EQ(problems(R"(format: 1
run: {behavior: b.yaml}
inputs: {a: &x 1, b: *x, c: !!str 3}
expect: {outcome: ok, outcome: again}
)"),
            (std::vector<std::string>{
                "3:13: yaml-unsupported: anchors (&name) are not supported in test files: write the value out",
                "3:22: yaml-unsupported: aliases (*name) are not supported in test files: write the value out",
                "3:29: yaml-unsupported: the tag '!!str' is not supported: test files use no tags",
                "4:23: duplicate-key: 'outcome' appears twice in one mapping: keep one",
            }));
  EXPECT_EQ(problems("format: 1\nrun: {behavior: b.yaml}\nexpect: {outcome: ok}\n---\nformat: 1\n"),
            (std::vector<std::string>{"4:1: yaml-unsupported: the file holds more than one YAML document: put each "
                                      "test in its own file"}));
}

TEST(BadTestFiles, AnEventLineWithAColonIsAMappingToYaml) {
  // `- log /report Payload: 2 kg` reads as {"log /report Payload": "2 kg"}: the message says to quote it.
  const auto p =
      problems("format: 1\nrun: {state: Wait}\nexpect:\n  outcome: done\n  events:\n    - log /w Payload: 2\n");
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(
      p[0],
      "6:7: missing-field: an event pattern needs 'event:'; if this is meant as an event line, quote it: the ': ' "
      "in it makes it a mapping to YAML");
  EXPECT_EQ(problems("format: 1\nrun: {state: Wait}\nexpect:\n  outcome: done\n  events: [{event: jumped}]\n"),
            (std::vector<std::string>{"5:20: bad-value: the event 'jumped' does not exist: use started, finished, "
                                      "failed, preempted, entered, exited, requested, withdrawn, held, paused, "
                                      "resumed, locked, unlocked, autonomy, feedback, log, input, telemetry"}));
}

TEST(BadTestFiles, UnreadableFilesAndInvalidText) {
  const Scratch dir;
  const TestParse missing = load_test(dir.path() / "missing.test.yaml");
  ASSERT_EQ(missing.diagnostics.size(), 1u);
  EXPECT_EQ(missing.diagnostics[0].code, "file-unreadable");
  EXPECT_EQ(missing.test.name, "missing");
  const TestParse directory = load_test(dir.path());
  ASSERT_EQ(directory.diagnostics.size(), 1u);
  EXPECT_EQ(directory.diagnostics[0].message, "it is a directory, not a test file");
  const TestParse latin1 = parse_test("format: 1\nname: caf\xe9\n", "x.test.yaml");
  ASSERT_EQ(latin1.diagnostics.size(), 1u);
  EXPECT_EQ(latin1.diagnostics[0].code, "encoding-invalid");
  EXPECT_EQ(latin1.diagnostics[0].where.line, 2u);
  EXPECT_EQ(latin1.diagnostics[0].file, "x.test.yaml");
}

TEST(Discovery, FindsTestFilesRecursivelyAndSaysWhatIsMissing) {
  const Scratch dir;
  dir.write("a.test.yaml", "");
  dir.write("nested/deeper/b.test.yaml", "");
  dir.write("nested/c.yaml", "");                            // a behavior document, not a test
  dir.write("nested/d.test.yaml.bak", "");                   // not a test either
  const auto explicit_file = dir.write("other/e.yaml", "");  // named explicitly: taken whatever its name
  const Discovery found = find_test_files({dir.path(), dir.path() / "nested", explicit_file, dir.path() / "absent"});
  EXPECT_EQ(found.files,
            (std::vector<std::filesystem::path>{dir.path() / "a.test.yaml", dir.path() / "nested/deeper/b.test.yaml",
                                                dir.path() / "other/e.yaml"}));
  ASSERT_EQ(found.diagnostics.size(), 1u);
  EXPECT_EQ(found.diagnostics[0].code, "file-unreadable");
  EXPECT_EQ(found.diagnostics[0].file, (dir.path() / "absent").string());
}

}  // namespace
}  // namespace tandem::testing
