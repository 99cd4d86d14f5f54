// The example behaviors of examples/behaviors/: together they use every container kind and every
// generic state. Each one reads, checks clean and builds; with the generic states built, against the
// real ones too, and the ones that need no operator input run to their outcome.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "stand_ins.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/model/yaml.hpp"
#if TANDEM_HAVE_GENERIC_STATES
#include "tandem/states/generic.hpp"
#endif

using namespace tandem;
using namespace tandem::model;
namespace fs = std::filesystem;

namespace {

const fs::path examples = fs::path(TANDEM_SOURCE_DIR) / "examples" / "behaviors";

/// Adds the states of the plugins the examples use (the simulated site's, when it is built).
StateRegistry with_plugins(StateRegistry registry) {
#ifdef TANDEM_SIM_PLUGIN_DIR
  const auto report = load_plugins(registry, {TANDEM_SIM_PLUGIN_DIR});
  EXPECT_TRUE(report.ok()) << report.summary();
#endif
  return registry;
}

BehaviorSet load_examples() {
  BehaviorSet set;
  const auto ds = set.load_directory(examples);
  for (const auto& d : ds) ADD_FAILURE() << format(d);
  return set;
}

std::string dump(const std::vector<Diagnostic>& ds) {
  std::string out;
  for (const auto& d : ds) out += "  " + format(d) + "\n";
  return out;
}

void collect(const model::Container& c, std::set<std::string>& kinds, std::set<std::string>& implementations) {
  kinds.insert(std::string(to_string(c.kind)));
  for (const auto& s : c.states) {
    if (s.kind == StateKind::implementation) implementations.insert(s.implementation);
    if (s.kind == StateKind::behavior) kinds.insert("embedded behavior");
    if (s.kind == StateKind::container) collect(s.container, kinds, implementations);
  }
}

}  // namespace

TEST(Examples, TogetherTheyUseEveryContainerAndEveryGenericState) {
  const BehaviorSet set = load_examples();
  EXPECT_GE(set.size(), 4u);
  std::set<std::string> kinds, implementations;
  for (const auto& name : set.names()) collect(set.find(name)->root, kinds, implementations);
  EXPECT_EQ(kinds, (std::set<std::string>{"state_machine", "concurrency", "priority", "embedded behavior"}));
  const std::set<std::string> generic{"Log",
                                      "LogKey",
                                      "Wait",
                                      "Calculation",
                                      "FlexibleCalculation",
                                      "CheckCondition",
                                      "FlexibleCheckCondition",
                                      "Decision",
                                      "OperatorDecision",
                                      "Input",
                                      "SetUserdata"};
  for (const auto& name : generic) EXPECT_EQ(implementations.count(name), 1u) << name << " is used by no example";
  // The others come from plugins (the simulated site's states, for the paper's mission).
  const StateRegistry plugins = with_plugins({});
  for (const auto& name : implementations) {
    EXPECT_TRUE(generic.count(name) == 1 || plugins.find(name)) << name << " is neither generic nor from a plugin";
  }
}

TEST(Examples, EachChecksCleanAndBuildsWithTheStandIns) {
  const BehaviorSet set = load_examples();
  const StateRegistry registry = with_plugins(fixtures::generic_stand_ins());
  for (const auto& name : set.names()) {
    SCOPED_TRACE(name);
    const auto doc = set.find(name);
    const auto ds = check(*doc, registry, set.resolver());
    EXPECT_TRUE(ds.empty()) << dump(ds);
    EXPECT_NO_THROW((void)build_behavior(*doc, registry, set.resolver()));
  }
}

TEST(Examples, TheCompleteExampleOfTheFormatDocumentIsCorrect) {
  std::ifstream in(fs::path(TANDEM_SOURCE_DIR) / "docs" / "behavior-format.md");
  std::stringstream s;
  s << in.rdbuf();
  const std::string text = s.str();
  const auto section = text.find("## A complete example");
  ASSERT_NE(section, std::string::npos);
  const auto start = text.find("```yaml\n", section);
  ASSERT_NE(start, std::string::npos);
  const auto end = text.find("```\n", start + 8);
  const std::string yaml = text.substr(start + 8, end - start - 8);
  const ParseResult r = parse_document(yaml, "behavior-format.md");
  ASSERT_TRUE(r.ok()) << dump(r.diagnostics);
  const BehaviorSet set = load_examples();
  const auto ds = check(r.document, fixtures::generic_stand_ins(), set.resolver());
  EXPECT_TRUE(ds.empty()) << dump(ds);
  const ParseResult again = parse_document(write_document(r.document));
  ASSERT_TRUE(again.ok());
  EXPECT_EQ(again.document, r.document);
  std::set<std::string> kinds, implementations;
  collect(r.document.root, kinds, implementations);
  EXPECT_EQ(kinds.size(), 4u) << "the complete example shows every container kind";
  EXPECT_EQ(r.document.parameters.size(), 6u) << "and every parameter type";
}

#if TANDEM_HAVE_GENERIC_STATES

namespace {

StateRegistry generic_states() {
  StateRegistry r;
  states::register_generic_states(r);
  return r;
}

}  // namespace

TEST(Examples, EachChecksCleanAndBuildsWithTheGenericStates) {
  const BehaviorSet set = load_examples();
  const StateRegistry registry = with_plugins(generic_states());
  for (const auto& name : set.names()) {
    SCOPED_TRACE(name);
    const auto doc = set.find(name);
    const auto ds = check(*doc, registry, set.resolver());
    EXPECT_TRUE(ds.empty()) << dump(ds);
    EXPECT_NO_THROW((void)build_behavior(*doc, registry, set.resolver()));
  }
}

TEST(Examples, HelloWorldRunsToItsOutcome) {
  const BehaviorSet set = load_examples();
  const StateRegistry registry = generic_states();
  auto b = build_behavior(*set.find("Hello World"), registry, set.resolver(), {.parameters = {{"pause", 2}}});
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::seconds(30)), BehaviorStatus::finished) << b->failure();
  EXPECT_EQ(b->outcome(), "finished");
  EXPECT_GE(clock.now(), std::chrono::seconds(2));
}

TEST(Examples, WatchBatteryArrivesWhenTheRobotMayResumeAlone) {
  // At full autonomy the low-battery alert resumes by itself (its 'resume' requires high).
  const BehaviorSet set = load_examples();
  const StateRegistry registry = generic_states();
  auto b = build_behavior(*set.find("Watch Battery"), registry, set.resolver(), {.autonomy = Autonomy::full});
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::seconds(60)), BehaviorStatus::finished) << b->failure();
  EXPECT_EQ(b->outcome(), "arrived");
}

TEST(Examples, WatchBatteryWaitsForTheOperatorWhenTheBatteryIsLow) {
  const BehaviorSet set = load_examples();
  const StateRegistry registry = generic_states();
  auto b = build_behavior(*set.find("Watch Battery"), registry, set.resolver(), {.autonomy = Autonomy::high});
  SimulatedClock clock;
  (void)run(*b, clock, clock.now() + std::chrono::seconds(60));
  EXPECT_EQ(b->status(), BehaviorStatus::running);
  const Node* ask = b->find("/drive_and_watch/watch/alert/ask");
  ASSERT_NE(ask, nullptr);
  EXPECT_TRUE(ask->active());
  EXPECT_TRUE(b->find("/drive_and_watch/drive")->paused()) << "the priority container pauses the drive";
}

#endif
