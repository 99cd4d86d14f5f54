// Reading behavior documents: every field of the format, and every way of getting it wrong, with
// the place in the file and a sentence that says what is expected.
#include <gtest/gtest.h>

#include <algorithm>

#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;

namespace {

const char* const full_document = R"(format: 1
name: Full
description: Every field of the format.
author: Tests
date: "2026-01-15"
tags: [a, b]
parameters:
  - name: speed
    type: number
    label: Speed
    hint: Metres per second
    default: 0.5
    min: 0.1
    max: 2
  - name: mode
    type: enum
    options: [careful, fast]
    default: careful
  - name: extra
    type: yaml
    default: {points: [[1, 2], [3, 4]], label: x}
interface:
  outcomes: [finished, failed]
  input_keys: [target]
  output_keys: [report]
userdata:
  target: dock
  report: null
root:
  container: state_machine
  initial: start
  layout:
    outcomes:
      finished: [500, 20]
    notes:
      - text: A note
        position: [10, 20]
        size: [100, 50]
  states:
    - name: start
      implementation: Log
      parameters:
        text: !param mode
        severity: info
      transitions: {done: inner}
      autonomy: {done: low}
      rate: 20
      position: [1.5, -2]
    - name: inner
      container: concurrency
      outcomes: [ok, bad]
      input_keys: [target]
      output_keys: [report]
      userdata:
        count: 3
      transitions: {ok: finished, bad: failed}
      conditions:
        - outcome: ok
          when: {a: done, b: done}
        - outcome: bad
          when: {a: failed}
      states:
        - name: a
          implementation: Work
        - name: b
          behavior: Other Behavior
          parameters:
            speed: !param speed
          remapping: {goal: target}
)";

std::vector<std::string> codes(const std::vector<Diagnostic>& ds) {
  std::vector<std::string> out;
  for (const auto& d : ds) out.push_back(d.code);
  return out;
}

/// Line and column of the `nth` occurrence of `needle` in `text`.
Location locate(std::string_view text, std::string_view needle, int nth = 0) {
  std::size_t at = text.find(needle);
  while (nth-- > 0) at = text.find(needle, at + 1);
  Location l{1, 1};
  for (std::size_t i = 0; i < at; ++i) {
    if (text[i] == '\n') {
      ++l.line;
      l.column = 1;
    } else {
      ++l.column;
    }
  }
  return l;
}

void expect_at(Location actual, Location expected) {
  EXPECT_EQ(actual.line, expected.line);
  EXPECT_EQ(actual.column, expected.column);
}

/// Parses `text` and expects exactly one diagnostic, with this code, at this line and column.
void expect_error(const std::string& text, std::string_view code, std::uint32_t line, std::uint32_t column,
                  std::string_view says = {}) {
  const ParseResult r = parse_document(text, "doc.yaml");
  ASSERT_FALSE(r.ok()) << text;
  ASSERT_EQ(r.diagnostics.size(), 1u) << ::testing::PrintToString(codes(r.diagnostics)) << "\n"
                                      << format(r.diagnostics.front());
  const Diagnostic& d = r.diagnostics.front();
  EXPECT_EQ(d.code, code) << format(d);
  EXPECT_EQ(d.file, "doc.yaml");
  EXPECT_EQ(d.where.line, line) << format(d);
  EXPECT_EQ(d.where.column, column) << format(d);
  if (!says.empty()) {
    EXPECT_NE(d.message.find(says), std::string::npos) << d.message;
  }
}

const std::string minimal = "format: 1\nname: M\nroot:\n  container: state_machine\n  initial: a\n  states:\n";

}  // namespace

TEST(Reading, EveryFieldOfTheFormat) {
  const ParseResult r = parse_document(full_document, "full.yaml");
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.front());
  const Document& d = r.document;
  EXPECT_EQ(d.file, "full.yaml");
  EXPECT_EQ(d.format, 1);
  EXPECT_EQ(d.name, "Full");
  EXPECT_EQ(d.description, "Every field of the format.");
  EXPECT_EQ(d.author, "Tests");
  EXPECT_EQ(d.date, "2026-01-15");
  EXPECT_EQ(d.tags, (std::vector<std::string>{"a", "b"}));

  ASSERT_EQ(d.parameters.size(), 3u);
  const BehaviorParameter& speed = d.parameters[0];
  EXPECT_EQ(speed.name, "speed");
  EXPECT_EQ(speed.type, ParameterType::number);
  EXPECT_EQ(speed.label, "Speed");
  EXPECT_EQ(speed.hint, "Metres per second");
  EXPECT_EQ(speed.default_value, Value(0.5));
  EXPECT_EQ(speed.min, 0.1);
  EXPECT_EQ(speed.max, 2.0);
  expect_at(speed.where, locate(full_document, "name: speed"));
  EXPECT_EQ(d.parameters[1].type, ParameterType::enumeration);
  EXPECT_EQ(d.parameters[1].options, (std::vector<std::string>{"careful", "fast"}));
  EXPECT_EQ(d.parameters[2].type, ParameterType::yaml);
  EXPECT_EQ(*d.parameters[2].default_value, Value::parse(R"({"points": [[1, 2], [3, 4]], "label": "x"})"));

  EXPECT_EQ(d.interface.outcomes, (std::vector<Name>{{"finished"}, {"failed"}}));
  expect_at(d.interface.outcomes[1].where, locate(full_document, "failed]"));
  EXPECT_EQ(d.interface.input_keys, (std::vector<Name>{{"target"}}));
  EXPECT_EQ(d.interface.output_keys, (std::vector<Name>{{"report"}}));
  ASSERT_EQ(d.userdata.size(), 2u);
  EXPECT_EQ(d.userdata[0].key, "target");
  EXPECT_EQ(d.userdata[0].value, Value("dock"));
  EXPECT_TRUE(d.userdata[1].value.is_null());

  const Container& root = d.root;
  EXPECT_EQ(root.kind, ContainerKind::state_machine);
  EXPECT_EQ(root.initial.text, "start");
  ASSERT_EQ(root.layout.outcomes.size(), 1u);
  EXPECT_EQ(root.layout.outcomes[0].first, "finished");
  EXPECT_EQ(root.layout.outcomes[0].second, (Position{500, 20}));
  ASSERT_EQ(root.layout.notes.size(), 1u);
  EXPECT_EQ(root.layout.notes[0].text, "A note");
  EXPECT_EQ(root.layout.notes[0].position, (Position{10, 20}));
  EXPECT_EQ(root.layout.notes[0].size, (Position{100, 50}));

  ASSERT_EQ(root.states.size(), 2u);
  const State& start = root.states[0];
  EXPECT_EQ(start.name, "start");
  EXPECT_EQ(start.kind, StateKind::implementation);
  EXPECT_EQ(start.implementation, "Log");
  expect_at(start.where, locate(full_document, "name: start"));
  ASSERT_EQ(start.parameters.size(), 2u);
  EXPECT_TRUE(start.parameters[0].is_reference());
  EXPECT_EQ(start.parameters[0].reference, "mode");
  EXPECT_FALSE(start.parameters[1].is_reference());
  EXPECT_EQ(start.parameters[1].literal, Value("info"));
  ASSERT_EQ(start.transitions.size(), 1u);
  EXPECT_EQ(start.transitions[0].outcome, "done");
  EXPECT_EQ(start.transitions[0].target, "inner");
  expect_at(start.transitions[0].where, locate(full_document, "done: inner"));
  ASSERT_EQ(start.autonomy.size(), 1u);
  EXPECT_EQ(start.autonomy[0].level, Autonomy::low);
  EXPECT_EQ(start.rate_hz, 20.0);
  EXPECT_EQ(start.position, (Position{1.5, -2}));

  const State& inner = root.states[1];
  EXPECT_EQ(inner.kind, StateKind::container);
  EXPECT_EQ(inner.container.kind, ContainerKind::concurrency);
  EXPECT_EQ(inner.container.outcomes.size(), 2u);
  EXPECT_EQ(inner.container.userdata.at(0).value, Value(3));
  ASSERT_EQ(inner.container.conditions.size(), 2u);
  EXPECT_EQ(inner.container.conditions[0].outcome, "ok");
  ASSERT_EQ(inner.container.conditions[0].when.size(), 2u);
  EXPECT_EQ(inner.container.conditions[0].when[1].outcome, "b");
  EXPECT_EQ(inner.container.conditions[0].when[1].target, "done");
  const State& b = inner.container.states[1];
  EXPECT_EQ(b.kind, StateKind::behavior);
  EXPECT_EQ(b.implementation, "Other Behavior");
  EXPECT_EQ(b.parameters.at(0).reference, "speed");
  EXPECT_EQ(b.remapping.at(0).key, "goal");
  EXPECT_EQ(b.remapping.at(0).to, "target");
  EXPECT_EQ(d.state_count(), 4u);
}

TEST(Reading, ScalarsFollowTheYaml12CoreSchema) {
  const ParseResult r = parse_document(minimal + R"(    - name: a
      implementation: X
      parameters:
        i: 42
        neg: -7
        hex: 0x1F
        f: 2.5
        e: 1e3
        t: true
        no: no
        y: yes
        n: ~
        s: "42"
        date: 2026-01-15
        inf: .inf
        big: 123456789012345678901234567890
        text: hello world
)");
  ASSERT_TRUE(r.ok()) << format(r.diagnostics.front());
  const State& s = r.document.root.states.at(0);
  const auto v = [&](std::string_view name) { return s.parameter(name)->literal; };
  EXPECT_TRUE(v("i").is_number_integer());
  EXPECT_EQ(v("i"), 42);
  EXPECT_EQ(v("neg"), -7);
  EXPECT_EQ(v("hex"), 31);
  EXPECT_TRUE(v("f").is_number_float());
  EXPECT_EQ(v("e"), 1000.0);
  EXPECT_EQ(v("t"), true);
  EXPECT_EQ(v("no"), "no");  // YAML 1.2: only true/false are booleans
  EXPECT_EQ(v("y"), "yes");
  EXPECT_TRUE(v("n").is_null());
  EXPECT_EQ(v("s"), "42");
  EXPECT_EQ(v("date"), "2026-01-15");
  EXPECT_TRUE(std::isinf(v("inf").get<double>()));
  EXPECT_TRUE(v("big").is_number_float());
  EXPECT_EQ(v("text"), "hello world");
}

TEST(Reading, UnknownKeySuggestsTheClosestOne) {
  expect_error(minimal + "    - name: a\n      implementation: X\n      transitons: {done: a}\n", "unknown-key", 9, 7,
               "did you mean 'transitions'?");
  expect_error("format: 1\nnme: x\nroot:\n  container: state_machine\n  states: []\n", "unknown-key", 2, 1,
               "did you mean 'name'?");
}

TEST(Reading, WrongTypesSayWhatIsExpected) {
  expect_error(minimal + "    - name: a\n      implementation: X\n      transitions: [a, b]\n", "wrong-type", 9, 20,
               "transitions must be a mapping, not a list");
  expect_error("format: 1\ntags: {a: 1}\nroot:\n  container: state_machine\n  states: []\n", "wrong-type", 2, 7,
               "tags must be a list");
  expect_error(minimal + "    - name: a\n      implementation: X\n      rate: fast\n", "wrong-type", 9, 13,
               "rate must be a number");
  expect_error(minimal + "    - name: a\n      implementation: X\n      position: [1, 2, 3]\n", "wrong-type", 9, 17,
               "two numbers");
  expect_error("- a\n- b\n", "wrong-type", 1, 1, "a behavior document must be a mapping");
  expect_error("format: 1\nroot:\n  container: state_machine\n  states: {a: 1}\n", "wrong-type", 4, 11,
               "states must be a list");
}

TEST(Reading, FormatVersion) {
  expect_error("name: x\nroot:\n  container: state_machine\n  states: []\n", "format-missing", 1, 1, "format: 1");
  // A newer format may have anything: only the version is reported.
  expect_error("format: 7\nname: x\nwhatever: 1\nroot: {new: thing}\n", "format-unsupported", 1, 9,
               "reads formats up to 1");
  expect_error("format: one\nroot:\n  container: state_machine\n  states: []\n", "format-unsupported", 1, 9,
               "positive whole number");
  EXPECT_TRUE(parse_document("format: 1\nroot:\n  container: state_machine\n  states: []\n").ok());
}

TEST(Reading, DuplicateKeysAreErrors) {
  expect_error(minimal + "    - name: a\n      implementation: X\n      transitions: {done: a, done: b}\n",
               "duplicate-key", 9, 30, "'done' appears twice");
  expect_error("format: 1\nname: a\nname: b\nroot:\n  container: state_machine\n  states: []\n", "duplicate-key", 3, 1);
}

TEST(Reading, StatesAreExactlyOneKind) {
  expect_error(minimal + "    - name: a\n      transitions: {done: a}\n", "state-kind", 7, 7, "neither");
  expect_error(minimal + "    - name: a\n      implementation: X\n      behavior: Y\n", "state-kind", 7, 7,
               "more than one");
}

TEST(Reading, KeysThatDoNotApplyToTheKindOfState) {
  expect_error(minimal + "    - name: a\n      implementation: X\n      states: []\n", "key-not-allowed", 9, 7,
               "'states' does not apply to a state of an implementation");
  expect_error(minimal + "    - name: a\n      container: concurrency\n      initial: x\n      states: []\n",
               "key-not-allowed", 9, 7, "concurrency");
  expect_error(minimal + "    - name: a\n      container: state_machine\n      rate: 5\n      states: []\n",
               "key-not-allowed", 9, 7);
  expect_error("format: 1\nroot:\n  container: state_machine\n  outcomes: [x]\n  states: []\n", "key-not-allowed", 4, 3,
               "interface");
  expect_error("format: 1\nroot:\n  container: state_machine\n  name: r\n  states: []\n", "key-not-allowed", 4, 3,
               "root");
}

TEST(Reading, BadValues) {
  expect_error(minimal + "    - name: a\n      container: sequence\n      states: []\n", "bad-value", 8, 18,
               "state_machine, concurrency or priority");
  expect_error(minimal + "    - name: a\n      implementation: X\n      autonomy: {done: medium}\n", "bad-value", 9, 24,
               "off, low, high or full");
  expect_error(
      "format: 1\nparameters:\n  - name: p\n    type: float\nroot:\n  container: state_machine\n  states: []\n",
      "bad-value", 4, 11, "enum, number, integer, bool, text or yaml");
}

TEST(Reading, MissingFields) {
  expect_error("format: 1\nname: x\n", "missing-field", 1, 1, "'root'");
  expect_error("format: 1\nparameters:\n  - name: p\nroot:\n  container: state_machine\n  states: []\n",
               "missing-field", 3, 5, "no type");
  expect_error("format: 1\nroot:\n  states: []\n", "missing-field", 3, 3, "container: state_machine");
  expect_error("", "missing-field", 1, 1, "empty");
}

TEST(Reading, YamlFeaturesTheFormatDoesNotUse) {
  // At the '&' and the '*', where the anchor and the alias are written.
  expect_error("format: 1\nname: &n x\nroot:\n  container: state_machine\n  states: []\n", "yaml-unsupported", 2, 7,
               "anchors");
  expect_error("format: 1\nuserdata: {b: *x}\nroot:\n  container: state_machine\n  states: []\n", "yaml-unsupported", 2,
               15, "aliases");
  expect_error(minimal + "    - name: a\n      implementation: !!str X\n", "yaml-unsupported", 8, 23, "tag");
  expect_error(minimal + "    - name: !param a\n      implementation: X\n", "yaml-unsupported", 7, 20, "!param");
  expect_error("format: 1\nroot:\n  container: state_machine\n  states: []\n---\nformat: 1\n", "yaml-unsupported", 5, 1,
               "more than one YAML document");
}

TEST(Reading, BrokenYamlNamesThePlace) {
  const ParseResult r = parse_document("format: 1\nname: [unclosed\nroot: x\n", "broken.yaml");
  ASSERT_FALSE(r.ok());
  ASSERT_EQ(r.diagnostics.size(), 1u);
  EXPECT_EQ(r.diagnostics[0].code, "yaml-syntax");
  EXPECT_GE(r.diagnostics[0].where.line, 2u);
  EXPECT_NE(r.diagnostics[0].message.find("malformed"), std::string::npos);
  EXPECT_EQ(format(r.diagnostics[0]).rfind("broken.yaml:", 0), 0u);
}

TEST(Reading, InvalidUtf8IsRejectedWithItsPlace) {
  expect_error("format: 1\nname: caf\xe9\nroot:\n  container: state_machine\n  states: []\n", "encoding-invalid", 2, 10,
               "UTF-8");
}

TEST(Reading, SeveralMistakesAreReportedInOnePass) {
  const ParseResult r = parse_document(minimal + R"(    - name: a
      implementation: X
      transitons: {done: a}
      rate: fast
    - name: b
      container: nope
      states: []
)");
  EXPECT_EQ(codes(r.diagnostics), (std::vector<std::string>{"unknown-key", "wrong-type", "bad-value"}));
}

TEST(Reading, UnreadableFiles) {
  const ParseResult missing = load_document("/nonexistent/dir/behavior.yaml");
  ASSERT_EQ(missing.diagnostics.size(), 1u);
  EXPECT_EQ(missing.diagnostics[0].code, "file-unreadable");
  EXPECT_EQ(missing.diagnostics[0].file, "/nonexistent/dir/behavior.yaml");
  const ParseResult dir = load_document("/tmp");
  ASSERT_EQ(dir.diagnostics.size(), 1u);
  EXPECT_EQ(dir.diagnostics[0].code, "file-unreadable");
  EXPECT_NE(dir.diagnostics[0].message.find("directory"), std::string::npos);
}

TEST(Diagnostics, FormatLikeACompiler) {
  const Diagnostic d{Severity::error, "unknown-key", "'x' is not a key", "/a/b", "f.yaml", {3, 7}};
  EXPECT_EQ(format(d), "f.yaml:3:7: error: /a/b: 'x' is not a key [unknown-key]");
  const Diagnostic w{Severity::warning, "author-missing", "no author", "", "", {}};
  EXPECT_EQ(format(w), "warning: no author [author-missing]");
  const Value j = to_json(std::vector<Diagnostic>{d});
  EXPECT_EQ(j[0]["line"], 3);
  EXPECT_EQ(j[0]["code"], "unknown-key");
  EXPECT_EQ(j[0]["severity"], "error");
}
