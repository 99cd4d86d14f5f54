// Document -> runtime behavior: what the document says is what runs (transitions, autonomy,
// remapping, defaults, parameter references, containers, embedded behaviors), and what cannot be
// built is refused with the state's path and the place in the file.
#include <gtest/gtest.h>

#include "support/recorder.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/generate.hpp"
#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;

namespace {

/// Writes parameter `value` to output key `out`, then ends with outcome `done` (or `failed` when
/// `fail` is true).
class Put final : public tandem::State {
 public:
  explicit Put(const Parameters& p) : value_(p.at("value")), fail_(p.get<bool>("fail")) {}
  static StateSpec spec() {
    return {.description = "puts a value",
            .outcomes = {"done", "failed"},
            .output_keys = {{"out", ""}},
            .parameters = {{.name = "value",
                            .type = ParamType::any,
                            .default_value = {},
                            .doc = "",
                            .min = {},
                            .max = {},
                            .options = {}},
                           {.name = "fail",
                            .type = ParamType::boolean,
                            .default_value = Value(false),
                            .doc = "",
                            .min = {},
                            .max = {},
                            .options = {}}}};
  }
  Outcome execute(Context& ctx) override {
    ctx.set("out", value_);
    return ctx.outcome(fail_ ? "failed" : "done");
  }

 private:
  Value value_;
  bool fail_;
};

/// Adds input key `in` and parameter `add` (a number) and writes the sum to `out`.
class Add final : public tandem::State {
 public:
  explicit Add(const Parameters& p) : add_(p.get<double>("add")) {}
  static StateSpec spec() {
    return {.description = "adds",
            .outcomes = {"done"},
            .input_keys = {{"in", ""}},
            .output_keys = {{"out", ""}},
            .parameters = {{.name = "add",
                            .type = ParamType::number,
                            .default_value = Value(1.0),
                            .doc = "",
                            .min = {},
                            .max = {},
                            .options = {}}}};
  }
  Outcome execute(Context& ctx) override {
    ctx.set("out", ctx.input<double>("in") + add_);
    return ctx.outcome("done");
  }

 private:
  double add_;
};

StateRegistry registry() {
  StateRegistry r;
  r.add<Put>("Put");
  r.add<Add>("Add");
  r.add(generated_step_implementation());
  return r;
}

Document parse(const std::string& text, const std::string& file = "build.yaml") {
  ParseResult r = parse_document(text, file);
  EXPECT_TRUE(r.ok()) << (r.diagnostics.empty() ? "" : format(r.diagnostics.front()));
  return std::move(r.document);
}

const char* const adder = R"(format: 1
name: Adder
description: Adds twice.
author: Tests
parameters:
  - name: first
    type: number
    default: 1
interface:
  outcomes: [finished, failed]
  input_keys: [start]
  output_keys: [total]
userdata:
  start: 10
  total: 0
root:
  container: state_machine
  initial: one
  states:
    - name: one
      implementation: Add
      parameters:
        add: !param first
      transitions: {done: two}
      remapping: {in: start, out: middle}
    - name: two
      implementation: Add
      parameters:
        add: 100
      transitions: {done: finished}
      autonomy: {done: high}
      remapping: {in: middle, out: total}
      rate: 50
)";

double output(const Behavior& b, std::string_view key) {
  for (const auto& [k, v] : b.outputs()) {
    if (k == key) return v.get<double>();
  }
  ADD_FAILURE() << "no output " << key;
  return 0;
}

}  // namespace

TEST(Build, TheDocumentRunsAsWritten) {
  const Document d = parse(adder);
  const StateRegistry r = registry();
  ASSERT_FALSE(has_errors(check(d, r)));
  auto b = build_behavior(d, r, no_behaviors(), {.parameters = {{"first", 5}}, .autonomy = Autonomy::full});
  EXPECT_EQ(b->name(), "Adder");
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::seconds(5)), BehaviorStatus::finished);
  EXPECT_EQ(b->outcome(), "finished");
  EXPECT_EQ(output(*b, "total"), 115.0);  // 10 + 5 + 100
  const Node* two = b->find("/two");
  ASSERT_NE(two, nullptr);
  EXPECT_EQ(two->period(), period_of(50));
  EXPECT_EQ(two->required_autonomy(0), Autonomy::high);
}

TEST(Build, DefaultsInputsAndTheAutonomyGateComeFromTheDocument) {
  const Document d = parse(adder);
  auto b = build_behavior(d, registry(), no_behaviors(), {.inputs = {{"start", 1}}, .autonomy = Autonomy::high});
  tandem::testing::Recorder rec;
  b->add_observer(rec);
  SimulatedClock clock;
  (void)run(*b, clock, clock.now() + std::chrono::seconds(5));
  // 'two' requires high: at high it waits for the operator.
  EXPECT_EQ(b->status(), BehaviorStatus::running);
  ASSERT_FALSE(rec.of(EventKind::outcome_requested).empty());
  EXPECT_EQ(rec.of(EventKind::outcome_requested).back().path, "/two");
  EXPECT_EQ(b->userdata_of("/two", "in")->get<double>(), 2.0);  // input 1 + default parameter 1
}

TEST(Build, BehaviorParametersAreCheckedAgainstTheirDeclarations) {
  const Document d = parse(adder);
  try {
    (void)build_behavior(d, registry(), no_behaviors(), {.parameters = {{"first", "five"}}});
    FAIL() << "a text for a number parameter was accepted";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("'first' expects a number"), std::string::npos) << e.what();
  }
  try {
    (void)build_behavior(d, registry(), no_behaviors(), {.parameters = {{"second", 1}}});
    FAIL() << "an unknown parameter was accepted";
  } catch (const LogicError& e) {
    EXPECT_NE(std::string(e.what()).find("has no parameter 'second' (its parameters: first)"), std::string::npos)
        << e.what();
  }
}

TEST(Build, WhatCannotBeBuiltNamesTheStateAndThePlace) {
  std::string text = adder;
  text.replace(text.find("add: 100"), 8, "add: lots");
  const Document d = parse(text, "bad.yaml");
  try {
    (void)build_behavior(d, registry());
    FAIL() << "built a state with a bad parameter";
  } catch (const LogicError& e) {
    EXPECT_EQ(e.path(), "/two");
    const std::string what = e.what();
    EXPECT_NE(what.find("bad.yaml:26:7:"), std::string::npos) << what;
    EXPECT_NE(what.find("'add'"), std::string::npos) << what;
  }
  std::string unknown = adder;
  unknown.replace(unknown.find("implementation: Add"), 19, "implementation: Sub");
  try {
    (void)build_behavior(parse(unknown), registry());
    FAIL();
  } catch (const LogicError& e) {
    EXPECT_EQ(e.path(), "/one");
    EXPECT_NE(std::string(e.what()).find("unknown state implementation 'Sub'"), std::string::npos) << e.what();
  }
}

TEST(Build, ContainersOfEveryKind) {
  const Document d = parse(R"(format: 1
name: Kinds
interface:
  outcomes: [finished, failed]
root:
  container: state_machine
  initial: both
  states:
    - name: both
      container: concurrency
      outcomes: [ok, bad]
      output_keys: [a, b]
      transitions: {ok: urgent, bad: failed}
      conditions:
        - outcome: bad
          when: {x: failed}
        - outcome: ok
          when: {x: done, y: done}
      states:
        - name: x
          implementation: Put
          parameters: {value: 1}
          remapping: {out: a}
        - name: y
          implementation: Put
          parameters: {value: 2}
          remapping: {out: b}
    - name: urgent
      container: priority
      outcomes: [ok]
      transitions: {ok: finished}
      initial: p
      states:
        - name: p
          implementation: Put
          parameters: {value: 3}
          transitions: {done: ok, failed: ok}
)");
  auto b = build_behavior(d, registry());
  EXPECT_EQ(b->find("/both")->kind(), NodeKind::concurrency);
  EXPECT_EQ(b->find("/urgent")->kind(), NodeKind::priority);
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::seconds(5)), BehaviorStatus::finished);
  EXPECT_EQ(b->outcome(), "finished");
  EXPECT_EQ(b->userdata_of("/both", "a")->get<int>(), 1);
}

TEST(Build, EmbeddedBehaviorsGetTheirParametersAndRemapping) {
  BehaviorSet set;
  set.add(parse(adder, "adder.yaml"));
  const Document outer = parse(R"(format: 1
name: Outer
parameters:
  - name: base
    type: number
    default: 7
interface:
  outcomes: [done]
  output_keys: [result]
userdata:
  seed: 1000
  result: 0
root:
  container: state_machine
  initial: inner
  states:
    - name: inner
      behavior: Adder
      parameters:
        first: !param base
      transitions: {finished: done, failed: done}
      remapping: {start: seed, total: result}
)");
  const StateRegistry r = registry();
  EXPECT_FALSE(has_errors(check(outer, r, set.resolver())));
  auto b = build_behavior(outer, r, set.resolver(), {.parameters = {{"base", 3}}, .autonomy = Autonomy::full});
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::seconds(5)), BehaviorStatus::finished);
  EXPECT_EQ(output(*b, "result"), 1103.0);  // 1000 + 3 + 100
  EXPECT_NE(b->find("/inner/two"), nullptr);
  // A missing embedded behavior is refused.
  try {
    (void)build_behavior(outer, r);
    FAIL();
  } catch (const LogicError& e) {
    EXPECT_EQ(e.path(), "/inner");
    EXPECT_NE(std::string(e.what()).find("cannot be found"), std::string::npos);
  }
}

TEST(Build, ABehaviorThatEmbedsItselfIsRefused) {
  auto self = std::make_shared<Document>(parse(R"(format: 1
name: Self
interface:
  outcomes: [done]
root:
  container: state_machine
  initial: again
  states:
    - name: again
      behavior: Self
      transitions: {done: done}
)"));
  const BehaviorResolver resolver = [&](std::string_view) { return self; };
  EXPECT_THROW((void)build_behavior(*self, registry(), resolver), LogicError);
}

TEST(Build, AGeneratedThousandStateDocumentRuns) {
  const Document d = generate_document(1000);
  EXPECT_EQ(d.state_count(), 1000u);
  const StateRegistry r = registry();
  auto b = build_behavior(d, r, no_behaviors(), {.autonomy = Autonomy::full});
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::hours(1)), BehaviorStatus::finished);
  EXPECT_EQ(b->outcome(), "finished");
  // Every group of nine steps adds 0.5 + 2.5 + 4.5 + 6.5 + 8.5 and four times the parameter 1.
  EXPECT_EQ(output(*b, "counter"), 100 * 26.5);
}
