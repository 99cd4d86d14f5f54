// The test files of examples/: every one reads and passes, every example behavior has at least
// one (a compiled one too), and each of them fails when its expectation is changed, so none passes whatever happens.

#include <gtest/gtest.h>

#include <set>

#include "tandem/model/yaml.hpp"
#include "testing_support.hpp"

namespace tandem::testing {
namespace {

using support::examples;
using support::library;
using support::with_compiled;

std::vector<std::filesystem::path> example_tests() {
  const Discovery found = find_test_files({examples()});
  EXPECT_TRUE(found.diagnostics.empty());
  return found.files;
}

TEST(ExampleTests, EveryOneReadsAndPasses) {
  const auto files = example_tests();
  ASSERT_GE(files.size(), 20u);
  for (const auto& file : files) {
    const TestParse p = load_test(file);
    ASSERT_TRUE(p.ok()) << file << ": " << (p.diagnostics.empty() ? "" : model::format(p.diagnostics[0]));
    const TestResult r = run_test(p.test, library(), with_compiled());
    EXPECT_TRUE(r.passed()) << format_result(r);
  }
}

TEST(ExampleTests, EveryExampleBehaviorHasTestsWithSubstitutesAndScriptedOperators) {
  std::set<std::filesystem::path> documents;
  for (const auto& entry : std::filesystem::directory_iterator(examples() / "behaviors")) {
    if (entry.path().extension() == ".yaml") documents.insert(entry.path().lexically_normal());
  }
  ASSERT_FALSE(documents.empty());
  std::set<std::filesystem::path> tested, substituted, scripted;
  for (const auto& file : example_tests()) {
    const TestFile t = load_test(file).test;
    if (t.target.kind != TargetKind::behavior) continue;
    tested.insert(t.target.file);
    if (!t.substitutes.empty()) substituted.insert(t.target.file);
    if (!t.script.empty()) scripted.insert(t.target.file);
  }
  for (const auto& d : documents) {
    EXPECT_TRUE(tested.count(d)) << d << " has no test file: add one to examples/behaviors/tests/ "
                                 << "(docs/behavior-tests.md)";
  }
  EXPECT_GE(substituted.size(), 3u);
  EXPECT_GE(scripted.size(), 3u);
}

TEST(ExampleTests, EveryCompiledExampleBehaviorHasATest) {
  const auto compiled = support::compiled()->names();
  ASSERT_FALSE(compiled.empty()) << "the examples' behavior plugin is not loaded";
  std::set<std::string> tested;
  for (const auto& file : example_tests()) {
    const TestFile t = load_test(file).test;
    if (t.target.kind == TargetKind::compiled) tested.insert(t.target.name);
  }
  for (const auto& name : compiled) {
    EXPECT_TRUE(tested.count(name)) << "compiled behavior '" << name << "' has no test file with 'run: compiled:'";
  }
}

/// `test` with a different ending expected than the one it expects.
TestFile with_another_ending(TestFile test) {
  if (test.expect.status == ExpectedStatus::finished) {
    test.expect.status = ExpectedStatus::preempted;
    test.expect.outcome.clear();
  } else {
    test.expect.status = ExpectedStatus::finished;
    test.expect.failure.clear();
  }
  return test;
}

TEST(ExampleTests, EachFailsWhenItsExpectationChanges) {
  for (const auto& file : example_tests()) {
    const TestFile original = load_test(file).test;
    const TestResult ending = run_test(with_another_ending(original), library(), with_compiled());
    EXPECT_EQ(ending.verdict, Verdict::failed) << file << ": passes with another ending";

    TestFile impossible = original;
    EventPattern never;
    never.kind = EventKind::entered;
    never.path = "/no/such/state";
    never.text = "entered /no/such/state";
    impossible.expect.events.push_back(never);
    EXPECT_EQ(run_test(impossible, library(), with_compiled()).verdict, Verdict::failed)
        << file << ": passes with an impossible event";

    for (std::size_t i = 0; i < original.expect.outputs.size(); ++i) {
      TestFile changed = original;
      Value& v = changed.expect.outputs[i].value;
      v = v.is_number() ? Value(v.get<double>() + 1) : Value("something else");
      EXPECT_EQ(run_test(changed, library(), with_compiled()).verdict, Verdict::failed)
          << file << ": passes with output '" << original.expect.outputs[i].key << "' changed";
    }
  }
}

}  // namespace
}  // namespace tandem::testing
