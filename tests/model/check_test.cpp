// The consistency checker: for every diagnostic code, a small document that triggers it and a
// corrected one on which it does not fire; and the data-flow analysis in detail.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <set>
#include <sstream>

#include "stand_ins.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/generate.hpp"
#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;
namespace fs = std::filesystem;

namespace {

/// The stand-ins of the generic states plus a few states made for these tests.
StateRegistry test_registry() {
  StateRegistry r = fixtures::generic_stand_ins();
  using fixtures::param;
  using fixtures::stand_in;
  r.add(stand_in("Work", {.description = "works", .outcomes = {"done", "failed"}}));
  r.add(stand_in("Reader", {.description = "reads x", .outcomes = {"done"}, .input_keys = {{"x", ""}}}));
  r.add(stand_in("Writer", {.description = "writes x", .outcomes = {"done"}, .output_keys = {{"x", ""}}}));
  auto n = param("n", ParamType::number);
  n.min = 0.0;
  n.max = 10.0;
  r.add(stand_in("Needs", {.description = "needs n", .outcomes = {"done"}, .parameters = {n}}));
  return r;
}

const StateRegistry& registry() {
  static const StateRegistry r = test_registry();
  return r;
}

const std::string head = "format: 1\nname: T\ndescription: A test behavior.\nauthor: Tests\n";
const std::string done_interface = "interface:\n  outcomes: [done]\n";

/// A document of the test behavior T: the header, `top` (the interface and more, or none), and a
/// root state machine starting at 'a' with `states`.
std::string doc(const std::string& states, const std::string& top = done_interface) {
  return head + top + "root:\n  container: state_machine\n  initial: a\n  states:\n" + states;
}

/// `text` with the first occurrence of `from` replaced by `to`.
std::string replaced(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("no '" + from + "' in the test document");
  return text.replace(at, from.size(), to);
}

const std::string work_a = "    - name: a\n      implementation: Work\n      transitions: {done: done, failed: done}\n";

std::string sub_doc() {
  return "format: 1\nname: Sub\ndescription: Embedded.\nauthor: Tests\ninterface:\n  outcomes: [finished]\n"
         "  input_keys: [goal]\nuserdata:\n  goal: 1\nparameters:\n  - name: speed\n    type: number\n"
         "    default: 1\nroot:\n  container: state_machine\n  initial: w\n  states:\n"
         "    - name: w\n      implementation: Work\n      transitions: {done: finished, failed: finished}\n";
}

std::string loop_doc() {
  return "format: 1\nname: Loop\ndescription: Embeds T.\nauthor: Tests\ninterface:\n  outcomes: [finished]\n"
         "root:\n  container: state_machine\n  initial: t\n  states:\n"
         "    - name: t\n      behavior: T\n      transitions: {done: finished}\n";
}

struct Case {
  std::string code;
  std::string bad;
  std::string good;
};

std::vector<Case> cases() {
  const std::string conc_head =
      "    - name: a\n      container: concurrency\n      outcomes: [ok]\n      transitions: {ok: done}\n";
  return {
      // ---- reading ----
      {"encoding-invalid", head + "description: caf\xe9\n" + done_interface + "root:\n  container: state_machine\n",
       doc(work_a)},
      {"yaml-syntax", doc(work_a) + "    - [\n", doc(work_a)},
      {"yaml-unsupported", head + "tags: &t [x]\n" + doc(work_a).substr(head.size()), doc(work_a)},
      {"format-missing", doc(work_a).substr(10), doc(work_a)},
      {"format-unsupported", "format: 2\n" + doc(work_a).substr(10), doc(work_a)},
      {"unknown-key", doc(work_a) + "      rat: 5\n", doc(work_a) + "      rate: 5\n"},
      {"key-not-allowed", doc(work_a + "    - name: c\n      container: state_machine\n      rate: 5\n"), doc(work_a)},
      {"duplicate-key", doc(work_a) + "      implementation: Work\n", doc(work_a)},
      {"wrong-type", head + "tags: x\n" + doc(work_a).substr(head.size()),
       head + "tags: [x]\n" + doc(work_a).substr(head.size())},
      {"missing-field", head + done_interface, doc(work_a)},
      {"bad-value", doc(work_a) + "      autonomy: {done: sometimes}\n", doc(work_a) + "      autonomy: {done: low}\n"},
      {"state-kind", doc("    - name: a\n      transitions: {done: done}\n"), doc(work_a)},
      // ---- the behavior ----
      {"name-missing", replaced(doc(work_a), "name: T\n", ""), doc(work_a)},
      {"name-invalid", replaced(doc(work_a), "name: T\n", "name: T!\n"),
       replaced(doc(work_a), "name: T\n", "name: T 2-b_c\n")},
      {"description-missing", replaced(doc(work_a), "description: A test behavior.\n", ""), doc(work_a)},
      {"author-missing", replaced(doc(work_a), "author: Tests\n", ""), doc(work_a)},
      // ---- behavior parameters ----
      {"parameter-name-missing", doc(work_a, done_interface + "parameters:\n  - type: number\n    default: 1\n"),
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: number\n    default: 1\n")},
      {"parameter-duplicate",
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: text\n  - name: p\n    type: text\n"),
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: text\n  - name: q\n    type: text\n")},
      {"parameter-enum-without-options", doc(work_a, done_interface + "parameters:\n  - name: p\n    type: enum\n"),
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: enum\n    options: [x]\n    default: x\n")},
      {"parameter-default-invalid",
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: number\n    default: 5\n    max: 2\n"),
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: number\n    default: 1\n    max: 2\n")},
      {"parameter-limits-invalid",
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: number\n    min: 5\n    max: 1\n"),
       doc(work_a, done_interface + "parameters:\n  - name: p\n    type: number\n    min: 1\n    max: 5\n")},
      // ---- interface and names ----
      {"interface-no-outcome",
       doc("    - name: a\n      implementation: Work\n      transitions: {done: a, failed: a}\n", ""), doc(work_a)},
      {"interface-key-without-default", doc(work_a, done_interface + "  input_keys: [x]\n"),
       doc(work_a, done_interface + "  input_keys: [x]\nuserdata:\n  x: 0\n")},
      {"identifier-invalid", replaced(replaced(doc(work_a), "initial: a", "initial: a-b"), "name: a\n", "name: a-b\n"),
       doc(work_a)},
      {"outcome-reserved",
       doc(work_a + "    - name: b\n      implementation: Work\n      transitions: {done: preempted, failed: done}\n",
           "interface:\n  outcomes: [done, preempted]\n"),
       doc(work_a)},
      {"duplicate-name", doc(work_a, "interface:\n  outcomes: [done, done]\n"), doc(work_a)},
      {"state-duplicate", doc(work_a + work_a), doc(work_a)},
      // ---- containers ----
      {"container-empty",
       doc("    - name: a\n      container: state_machine\n      outcomes: [x]\n      transitions: {x: done}\n"
           "      states: []\n"),
       doc("    - name: a\n      container: state_machine\n      outcomes: [x]\n      transitions: {x: done}\n"
           "      initial: w\n      states:\n        - name: w\n          implementation: Work\n"
           "          transitions: {done: x, failed: x}\n")},
      {"container-no-outcome",
       doc("    - name: a\n      container: state_machine\n      transitions: {}\n      initial: w\n"
           "      states:\n        - name: w\n          implementation: Work\n          transitions: {done: w, "
           "failed: w}\n"),
       doc("    - name: a\n      container: state_machine\n      outcomes: [x]\n      transitions: {x: done}\n"
           "      initial: w\n      states:\n        - name: w\n          implementation: Work\n"
           "          transitions: {done: x, failed: x}\n")},
      {"initial-missing", head + done_interface + "root:\n  container: state_machine\n  states:\n" + work_a,
       doc(work_a)},
      {"initial-unknown", replaced(doc(work_a), "initial: a", "initial: z"), doc(work_a)},
      {"concurrency-no-condition",
       doc(conc_head + "      states:\n        - name: w\n          implementation: Writer\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n")},
      {"condition-empty",
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n")},
      {"condition-outcome-unknown",
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "        - outcome: nope\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n")},
      {"condition-child-unknown",
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done, z: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n")},
      {"condition-child-outcome-unknown",
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: finished}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n")},
      {"concurrency-transition",
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n"
                       "          transitions: {done: ok}\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Writer\n")},
      {"outcome-unused", doc(work_a, "interface:\n  outcomes: [done, other]\n"), doc(work_a)},
      {"concurrency-outcome-unused",
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "      states:\n        - name: w\n          implementation: Work\n"),
       doc(conc_head + "      conditions:\n        - outcome: ok\n          when: {w: done}\n"
                       "        - outcome: ok\n          when: {w: failed}\n"
                       "      states:\n        - name: w\n          implementation: Work\n")},
      // ---- states ----
      {"implementation-unknown",
       doc("    - name: a\n      implementation: Wrok\n      transitions: {done: done, failed: done}\n"), doc(work_a)},
      {"parameter-unknown",
       doc("    - name: a\n      implementation: Work\n      parameters:\n        speed: 1\n"
           "      transitions: {done: done, failed: done}\n"),
       doc(work_a)},
      {"parameter-mismatch",
       doc("    - name: a\n      implementation: Wait\n      parameters:\n        seconds: long\n"
           "      transitions: {done: done}\n"),
       doc("    - name: a\n      implementation: Wait\n      parameters:\n        seconds: 2\n"
           "      transitions: {done: done}\n")},
      {"parameter-missing", doc("    - name: a\n      implementation: Needs\n      transitions: {done: done}\n"),
       doc("    - name: a\n      implementation: Needs\n      parameters:\n        n: 3\n"
           "      transitions: {done: done}\n")},
      {"parameter-reference-unknown",
       doc("    - name: a\n      implementation: Needs\n      parameters:\n        n: !param m\n"
           "      transitions: {done: done}\n",
           done_interface + "parameters:\n  - name: p\n    type: number\n    default: 1\n"),
       doc("    - name: a\n      implementation: Needs\n      parameters:\n        n: !param p\n"
           "      transitions: {done: done}\n",
           done_interface + "parameters:\n  - name: p\n    type: number\n    default: 1\n")},
      {"parameter-reference-mismatch",
       doc("    - name: a\n      implementation: Needs\n      parameters:\n        n: !param p\n"
           "      transitions: {done: done}\n",
           done_interface + "parameters:\n  - name: p\n    type: text\n    default: one\n"),
       doc("    - name: a\n      implementation: Needs\n      parameters:\n        n: !param p\n"
           "      transitions: {done: done}\n",
           done_interface + "parameters:\n  - name: p\n    type: integer\n    default: 1\n")},
      {"instance-rejected",
       doc("    - name: a\n      implementation: OperatorDecision\n      parameters:\n        outcomes: []\n"
           "      transitions: {yes: done}\n"),
       doc("    - name: a\n      implementation: OperatorDecision\n      parameters:\n        outcomes: [yes, no]\n"
           "      transitions: {yes: done, no: done}\n")},
      {"outcome-unconnected", doc("    - name: a\n      implementation: Work\n      transitions: {done: done}\n"),
       doc(work_a)},
      {"transition-outcome-unknown", replaced(doc(work_a), "failed: done}", "failed: done, nope: done}"), doc(work_a)},
      {"transition-target-unknown",
       doc("    - name: a\n      implementation: Work\n      transitions: {done: done, failed: nowhere}\n"),
       doc(work_a)},
      {"transition-ambiguous",
       doc(work_a + "    - name: done\n      implementation: Work\n      transitions: {done: done, failed: done}\n"),
       doc(work_a)},
      {"autonomy-outcome-unknown", doc(work_a + "      autonomy: {nope: low}\n"),
       doc(work_a + "      autonomy: {failed: low}\n")},
      {"remapping-invalid", doc(work_a + "      remapping: {x: y}\n"),
       doc("    - name: a\n      implementation: Writer\n      transitions: {done: b}\n      remapping: {x: y}\n"
           "    - name: b\n      implementation: Reader\n      transitions: {done: done}\n      remapping: {x: y}\n")},
      {"rate-invalid", doc(work_a + "      rate: 0\n"), doc(work_a + "      rate: 25\n")},
      {"state-unreachable",
       doc(work_a + "    - name: b\n      implementation: Work\n      transitions: {done: done, "
                    "failed: done}\n"),
       doc("    - name: a\n      implementation: Work\n      transitions: {done: b, failed: done}\n"
           "    - name: b\n      implementation: Work\n      transitions: {done: done, failed: done}\n")},
      {"key-may-be-undefined", doc("    - name: a\n      implementation: Reader\n      transitions: {done: done}\n"),
       doc("    - name: a\n      implementation: Writer\n      transitions: {done: b}\n"
           "    - name: b\n      implementation: Reader\n      transitions: {done: done}\n")},
      {"output-may-be-undefined", doc(work_a, done_interface + "  output_keys: [x]\n"),
       doc("    - name: a\n      implementation: Writer\n      transitions: {done: done}\n",
           done_interface + "  output_keys: [x]\n")},
      // ---- embedded behaviors ----
      {"behavior-unknown", doc("    - name: a\n      behavior: Nope\n      transitions: {finished: done}\n"),
       doc("    - name: a\n      behavior: Sub\n      transitions: {finished: done}\n")},
      {"behavior-cycle", doc("    - name: a\n      behavior: Loop\n      transitions: {finished: done}\n"),
       doc("    - name: a\n      behavior: Sub\n      transitions: {finished: done}\n")},
  };
}

/// Codes tested elsewhere because they need the file system.
const std::set<std::string> special_codes{"file-unreadable", "behavior-duplicate"};

std::vector<Diagnostic> diagnose(const std::string& text) {
  ParseResult r = parse_document(text, "case.yaml");
  if (!r.ok()) return r.diagnostics;
  BehaviorSet set;
  set.add(parse_document(sub_doc(), "sub.yaml").document);
  set.add(parse_document(loop_doc(), "loop.yaml").document);
  auto self = std::make_shared<const Document>(r.document);
  const BehaviorResolver resolver = [&](std::string_view name) -> std::shared_ptr<const Document> {
    return name == "T" ? self : set.find(name);
  };
  auto out = r.diagnostics;
  const auto checked = check(r.document, registry(), resolver);
  out.insert(out.end(), checked.begin(), checked.end());
  return out;
}

std::string dump(const std::vector<Diagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) out += "  " + format(d) + "\n";
  return out.empty() ? "  (none)\n" : out;
}

Severity severity_of(std::string_view code) {
  for (const auto& c : diagnostic_codes()) {
    if (c.code == code) return c.severity;
  }
  ADD_FAILURE() << "unknown code " << code;
  return Severity::error;
}

}  // namespace

TEST(Checks, EveryCodeFiresOnItsMistakeAndNotOnTheCorrection) {
  std::set<std::string> tested;
  for (const auto& c : cases()) {
    SCOPED_TRACE(c.code);
    tested.insert(c.code);
    const auto bad = diagnose(c.bad);
    const auto hit = std::find_if(bad.begin(), bad.end(), [&](const Diagnostic& d) { return d.code == c.code; });
    ASSERT_NE(hit, bad.end()) << "the mistake did not trigger " << c.code << "; got:\n"
                              << dump(bad) << "document:\n"
                              << c.bad;
    EXPECT_EQ(hit->severity, severity_of(c.code)) << format(*hit);
    EXPECT_FALSE(hit->message.empty());
    EXPECT_TRUE(hit->where.known() || c.code == "interface-no-outcome") << format(*hit);
    EXPECT_TRUE(hit->file == "case.yaml" || hit->file == "loop.yaml") << format(*hit);
    const auto good = diagnose(c.good);
    EXPECT_TRUE(good.empty()) << "the correction is not clean:\n" << dump(good) << "document:\n" << c.good;
  }
  for (const auto& info : diagnostic_codes()) {
    if (special_codes.count(std::string(info.code))) continue;
    EXPECT_TRUE(tested.count(std::string(info.code))) << "no test case for " << info.code;
  }
}

TEST(Checks, EveryCodeIsDocumented) {
  std::ifstream in(fs::path(TANDEM_SOURCE_DIR) / "docs" / "checks.md");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  std::set<std::string> documented;
  const std::regex heading("\\n### `([a-z0-9-]+)`");
  for (std::sregex_iterator it(text.begin(), text.end(), heading), end; it != end; ++it) documented.insert((*it)[1]);
  std::set<std::string> known;
  for (const auto& info : diagnostic_codes()) known.insert(std::string(info.code));
  EXPECT_EQ(documented, known);
}

TEST(Checks, UnknownImplementationSuggestsTheClosestName) {
  const auto ds = diagnose(doc("    - name: a\n      implementation: Wrok\n      transitions: {done: done}\n"));
  ASSERT_FALSE(ds.empty());
  EXPECT_NE(ds[0].message.find("did you mean 'Work'?"), std::string::npos) << ds[0].message;
  EXPECT_EQ(ds[0].path, "/a");
  EXPECT_EQ(ds[0].where.line, 11u);
}

TEST(Checks, InstanceSpecificInterfacesAreCheckedPerInstantiation) {
  // Decision's outcomes come from its parameter: 'maybe' is an outcome of this instance only.
  const auto ds = diagnose(doc(R"(    - name: a
      implementation: Decision
      parameters:
        outcomes: [yes, no, maybe]
        expression: "'yes'"
      transitions: {yes: b, no: done}
      remapping: {input_value: v}
    - name: b
      implementation: FlexibleCalculation
      parameters:
        expression: p + q
        input_keys: [p, q]
      transitions: {done: done}
)",
                               done_interface + "userdata:\n  v: 1\n  p: 1\n"));
  std::vector<std::string> got;
  for (const auto& d : ds) got.push_back(d.code + " " + d.path);
  EXPECT_EQ(got, (std::vector<std::string>{"outcome-unconnected /a", "key-may-be-undefined /b"})) << dump(ds);
  EXPECT_NE(ds[0].message.find("'maybe'"), std::string::npos);
  EXPECT_NE(ds[1].message.find("'q'"), std::string::npos);
}

TEST(DataFlow, NamesThePathThatLeavesTheKeyUndefined) {
  // a -> b -> c reads x; a -> w -> c writes it first. The path through b leaves x undefined.
  const auto ds = diagnose(doc(R"(    - name: a
      implementation: CheckCondition
      parameters: {predicate: x}
      transitions: {"true": w, "false": b}
      remapping: {input_value: v}
    - name: w
      implementation: Writer
      transitions: {done: c}
    - name: b
      implementation: Work
      transitions: {done: c, failed: done}
    - name: c
      implementation: Reader
      transitions: {done: done}
)",
                               done_interface + "userdata:\n  v: 0\n"));
  ASSERT_EQ(ds.size(), 1u) << dump(ds);
  EXPECT_EQ(ds[0].code, "key-may-be-undefined");
  EXPECT_EQ(ds[0].path, "/c");
  EXPECT_NE(ds[0].message.find("a -> b -> c"), std::string::npos) << ds[0].message;
}

TEST(DataFlow, DefaultsInputKeysLoopsAndRemapping) {
  // A default makes the read safe; so does an input key of the container.
  EXPECT_TRUE(diagnose(doc("    - name: a\n      implementation: Reader\n      transitions: {done: done}\n",
                           done_interface + "userdata:\n  x: 0\n"))
                  .empty());
  EXPECT_TRUE(diagnose(doc("    - name: a\n      implementation: Reader\n      transitions: {done: done}\n",
                           done_interface + "  input_keys: [x]\nuserdata:\n  x: 0\n"))
                  .empty());
  // A loop: the reader comes back to itself after the writer, but its first visit is unwritten.
  const auto loop = diagnose(doc(R"(    - name: a
      implementation: Reader
      transitions: {done: b}
    - name: b
      implementation: Writer
      transitions: {done: a}
)"));
  EXPECT_TRUE(std::any_of(loop.begin(), loop.end(), [](const Diagnostic& d) {
    return d.code == "key-may-be-undefined" && d.path == "/a";
  })) << dump(loop);
  // Remapping: the writer's x lands in key y, which the reader reads as its x.
  EXPECT_TRUE(diagnose(doc(R"(    - name: a
      implementation: Writer
      transitions: {done: b}
      remapping: {x: y}
    - name: b
      implementation: Reader
      transitions: {done: done}
      remapping: {x: y}
)"))
                  .empty());
  const auto wrong = diagnose(doc(R"(    - name: a
      implementation: Writer
      transitions: {done: b}
      remapping: {x: y}
    - name: b
      implementation: Reader
      transitions: {done: done}
)"));
  ASSERT_EQ(wrong.size(), 1u) << dump(wrong);
  EXPECT_NE(wrong[0].message.find("key 'x'"), std::string::npos);
}

TEST(DataFlow, NestedContainersReadTheirInputKeysFromTheParent) {
  const std::string nested = R"(    - name: a
      container: state_machine
      outcomes: [ok]
      input_keys: [x]
      transitions: {ok: done}
      initial: r
      states:
        - name: r
          implementation: Reader
          transitions: {done: ok}
)";
  const auto ds = diagnose(doc(nested));
  ASSERT_EQ(ds.size(), 1u) << dump(ds);
  EXPECT_EQ(ds[0].code, "key-may-be-undefined");
  EXPECT_EQ(ds[0].path, "/a");
  // With a default inside the container, the parent need not provide it.
  std::string with_default = nested;
  with_default.insert(with_default.find("      transitions"), "      userdata:\n        x: 5\n");
  EXPECT_TRUE(diagnose(doc(with_default)).empty()) << dump(diagnose(doc(with_default)));
}

TEST(DataFlow, ConcurrentSiblingsCannotRelyOnEachOther) {
  const auto ds = diagnose(doc(R"(    - name: a
      container: concurrency
      outcomes: [ok]
      transitions: {ok: done}
      conditions:
        - outcome: ok
          when: {w: done, r: done}
      states:
        - name: w
          implementation: Writer
        - name: r
          implementation: Reader
)"));
  ASSERT_EQ(ds.size(), 1u) << dump(ds);
  EXPECT_EQ(ds[0].code, "key-may-be-undefined");
  EXPECT_EQ(ds[0].path, "/a/r");
}

TEST(DataFlow, EmbeddedBehaviorsReadTheirInputsUnlessTheyHaveDefaults) {
  // Sub declares input key 'goal' with a default: embedding it needs no 'goal' outside.
  EXPECT_TRUE(diagnose(doc("    - name: a\n      behavior: Sub\n      transitions: {finished: done}\n")).empty());
}

TEST(Embedded, ParametersOfEmbeddedBehaviorsAreChecked) {
  const auto ds =
      diagnose(doc("    - name: a\n      behavior: Sub\n      parameters:\n        speed: fast\n        size: 3\n"
                   "      transitions: {finished: done}\n"));
  std::vector<std::string> got;
  for (const auto& d : ds) got.push_back(d.code);
  EXPECT_EQ(got, (std::vector<std::string>{"parameter-mismatch", "parameter-unknown"})) << dump(ds);
}

TEST(Embedded, DiagnosticsOfEmbeddedDocumentsNameTheirFile) {
  BehaviorSet set;
  std::string broken = sub_doc();
  broken.replace(broken.find("implementation: Work"), 20, "implementation: Nothing");
  set.add(parse_document(broken, "sub.yaml").document);
  const ParseResult top =
      parse_document(doc("    - name: a\n      behavior: Sub\n      transitions: {finished: done}\n"), "top.yaml");
  ASSERT_TRUE(top.ok());
  const auto ds = check(top.document, registry(), set.resolver());
  ASSERT_EQ(ds.size(), 1u) << dump(ds);
  EXPECT_EQ(ds[0].code, "implementation-unknown");
  EXPECT_EQ(ds[0].file, "sub.yaml");
  EXPECT_NE(ds[0].message.find("in embedded behavior 'Sub'"), std::string::npos);
  EXPECT_TRUE(check(top.document, registry(), set.resolver(), {.embedded = false}).empty());
}

TEST(Embedded, ACycleThroughSeveralBehaviorsIsFoundOnce) {
  BehaviorSet set;
  const auto embedding = [](const std::string& name, const std::string& inner) {
    return "format: 1\nname: " + name +
           "\ndescription: d\nauthor: a\ninterface:\n  outcomes: [done]\nroot:\n"
           "  container: state_machine\n  initial: e\n  states:\n    - name: e\n      behavior: " +
           inner + "\n      transitions: {done: done}\n";
  };
  set.add(parse_document(embedding("A", "B"), "a.yaml").document);
  set.add(parse_document(embedding("B", "C"), "b.yaml").document);
  set.add(parse_document(embedding("C", "B"), "c.yaml").document);
  const auto ds = check(*set.find("A"), registry(), set.resolver());
  ASSERT_EQ(std::count_if(ds.begin(), ds.end(), [](const Diagnostic& d) { return d.code == "behavior-cycle"; }), 1)
      << dump(ds);
  EXPECT_NE(ds[0].message.find("B -> C -> B"), std::string::npos) << ds[0].message;
  EXPECT_EQ(ds[0].file, "a.yaml");
}

TEST(Embedded, TwoFilesOfOneBehaviorInADirectory) {
  const fs::path dir = fs::temp_directory_path() / ("tandem-model-check-" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "one.yaml") << sub_doc();
  std::ofstream(dir / "two.yaml") << sub_doc();
  std::ofstream(dir / "notes.txt") << "not a behavior";
  BehaviorSet set;
  const auto ds = set.load_directory(dir);
  ASSERT_EQ(ds.size(), 1u) << dump(ds);
  EXPECT_EQ(ds[0].code, "behavior-duplicate");
  EXPECT_EQ(ds[0].file, (dir / "two.yaml").string());
  EXPECT_EQ(set.size(), 1u);
  fs::remove(dir / "two.yaml");
  BehaviorSet clean;
  EXPECT_TRUE(clean.load_directory(dir).empty());
  EXPECT_NE(clean.find("Sub"), nullptr);
  fs::remove_all(dir);
  const auto missing = BehaviorSet().load_directory(dir);
  ASSERT_EQ(missing.size(), 1u);
  EXPECT_EQ(missing[0].code, "file-unreadable");
}

TEST(Checks, WarningsCanBeLeftOut) {
  const std::string text = replaced(doc(work_a), "author: Tests\n", "");
  ASSERT_FALSE(diagnose(text).empty());
  const ParseResult r = parse_document(text);
  EXPECT_TRUE(check(r.document, registry(), no_behaviors(), {.warnings = false}).empty());
}

TEST(Checks, AGeneratedDocumentIsClean) {
  StateRegistry r;
  r.add(generated_step_implementation());
  const auto ds = check(generate_document(1000), r);
  EXPECT_TRUE(ds.empty()) << dump(ds);
}
