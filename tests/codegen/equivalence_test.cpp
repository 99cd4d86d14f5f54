// Equivalence: for every behavior of examples/behaviors (and the tutorial's Patrol), the interpreted
// document and the compiled plugin give the same sequence of events, times, state ids, feedback and
// log lines included, for the same scripted operator (inputs, confirmations, commands) on the same
// simulated clock.
#include <gtest/gtest.h>

#include <cstdlib>
#include <map>

#include "support.hpp"
#include "support/recorder.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;
using namespace tandem::codegen;
using namespace tandem::codegen::testing;
using namespace std::chrono_literals;

namespace {

using Action = decltype(Command{}.action);

/// A scripted operator: commands at fixed ticks, an answer for every input request, and a
/// confirmation of every outcome request some ticks after it is made.
struct Scenario {
  std::string name;
  Autonomy autonomy = Autonomy::high;
  std::vector<std::pair<int, Action>> commands{};
  Value answer = 3;
  int confirm_after = 2;  ///< ticks; -1: never confirm
  int ticks = 800;        ///< 80 s of simulated time at most
};

const std::vector<Scenario>& scenarios() {
  static const std::vector<Scenario> all{
      {.name = "alone at full autonomy", .autonomy = Autonomy::full},
      {.name = "every outcome guarded, with pause, lock, repeat and autonomy changes",
       .autonomy = Autonomy::off,
       .commands = {{4, command::Pause{}},
                    {7, command::Resume{}},
                    {10, command::Lock{}},
                    {18, command::Unlock{}},
                    {25, command::SetAutonomy{Autonomy::low}},
                    {33, command::Repeat{}},
                    {40, command::Lock{"/"}},
                    {52, command::Unlock{"/"}},
                    {60, command::SetAutonomy{Autonomy::high}}},
       .answer = 7,
       .confirm_after = 3},
      {.name = "a large batch, preempted", .commands = {{45, command::Preempt{}}}, .answer = 9},
      {.name = "answers that do not fit, requests never confirmed",
       .autonomy = Autonomy::low,
       .commands = {{3, command::Force{"no_such_outcome", ""}}, {12, command::Unlock{}}},
       .answer = "many",
       .confirm_after = -1,
       .ticks = 300},
  };
  return all;
}

/// Runs `b` with the scripted operator; one line per event, then how it ended.
std::vector<std::string> run(Behavior& b, const Scenario& s) {
  tandem::testing::Recorder rec;
  b.add_observer(rec);
  SimulatedClock clock;
  b.set_initial_autonomy(s.autonomy);
  b.start(clock.now());
  CommandId id = 1;
  std::size_t seen = 0;
  std::multimap<int, std::pair<std::string, std::string>> confirmations;  // tick -> (path, outcome)
  for (int tick = 0; tick < s.ticks && b.running(); ++tick) {
    for (const auto& [at, action] : s.commands) {
      if (at == tick) b.submit({id++, action});
    }
    for (; seen < rec.events.size(); ++seen) {
      const auto& e = rec.events[seen];
      if (e.kind == EventKind::input_requested) b.submit({id++, command::AnswerInput{e.path, s.answer}});
      if (e.kind == EventKind::outcome_requested && s.confirm_after >= 0) {
        confirmations.emplace(tick + s.confirm_after, std::pair{e.path, e.outcome_name});
      }
    }
    for (auto [it, end] = confirmations.equal_range(tick); it != end; ++it) {
      b.submit({id++, command::Confirm{it->second.first, it->second.second}});
    }
    (void)b.tick(clock.now());
    clock.advance(100ms);
  }
  std::vector<std::string> lines;
  for (const auto& e : rec.events) {
    lines.push_back(std::to_string(std::chrono::duration_cast<std::chrono::milliseconds>(e.time).count()) + "ms #" +
                    std::to_string(e.state) + " " + tandem::testing::describe(e) +
                    (e.data ? " " + e.data->dump() : ""));
  }
  lines.push_back("status " + std::string(to_string(b.status())) + " " + b.outcome() + b.failure());
  if (b.status() == BehaviorStatus::finished) {
    for (const auto& [k, v] : b.outputs()) lines.push_back("output " + k + " = " + v.dump());
  }
  b.remove_observer(rec);
  return lines;
}

std::string first_difference(const std::vector<std::string>& a, const std::vector<std::string>& b) {
  for (std::size_t i = 0; i < std::min(a.size(), b.size()); ++i) {
    if (a[i] != b[i]) return "line " + std::to_string(i) + ":\n  interpreted: " + a[i] + "\n  compiled:    " + b[i];
  }
  return a.size() == b.size() ? "" : "lengths " + std::to_string(a.size()) + " and " + std::to_string(b.size());
}

struct Fixture {
  model::BehaviorSet documents;
  std::shared_ptr<const BehaviorPlugin> examples = BehaviorPlugin::open(plugin("examples"));
  std::shared_ptr<const BehaviorPlugin> patrol = BehaviorPlugin::open(plugin("patrol_v1"));
  StateRegistry generic;

  Fixture() {
    for (const auto& d : documents.load_directory(examples_dir)) ADD_FAILURE() << model::format(d);
    states::register_generic_states(generic);
#ifdef TANDEM_SIM_PLUGIN_DIR
    // The paper's mission uses the simulated site's states, on a site small enough for 80 s.
    const auto report = model::load_plugins(generic, {TANDEM_SIM_PLUGIN_DIR});
    EXPECT_TRUE(report.ok()) << report.summary();
    ::setenv("TANDEM_SIM_SITE", TANDEM_SOURCE_DIR "/tests/sim/data/compact_site.yaml", 1);
    ::unsetenv("TANDEM_SIM_TIMELINE");
#endif
  }
};

/// Both runs of `compiled` in every scenario; the interpreted one from `document`.
void expect_equivalent(const model::Document& document, const CompiledBehavior& compiled, const StateRegistry& registry,
                       const model::BehaviorResolver& resolver) {
  std::size_t finished = 0;
  for (const auto& s : scenarios()) {
    SCOPED_TRACE(s.name);
    // One run ends before the other starts: the simulated site's states share one world per process.
    const auto a = run(*model::build_behavior(document, registry, resolver), s);
    const auto b = run(*build_behavior(compiled, registry, {.documents = resolver}), s);
    EXPECT_EQ(a, b) << first_difference(a, b);
    EXPECT_GE(a.size(), 6u) << "the run did something";
    EXPECT_EQ(a.front(), "0ms #0 started");
    if (a.back().rfind("output", 0) == 0 || a.back().rfind("status finished", 0) == 0) ++finished;
  }
  EXPECT_GE(finished, 1u) << "at least one scenario runs the behavior to an outcome";
}

}  // namespace

TEST(Equivalence, EveryExampleBehavesTheSameInterpretedAndCompiled) {
  Fixture f;
  ASSERT_GE(f.documents.size(), 4u);
  for (const auto& name : f.documents.names()) {
    SCOPED_TRACE(name);
    const auto compiled = f.examples->find(name);
    ASSERT_TRUE(compiled) << "examples.so lacks '" << name
                          << "': the build generates every document of examples/behaviors";
    expect_equivalent(*f.documents.find(name), *compiled, f.generic, f.documents.resolver());
  }
}

TEST(Equivalence, ThePatrolWithItsOwnStateBehavesTheSameInterpretedAndCompiled) {
  // The document uses Survey, a state class of the compiled behavior's manual section: the
  // interpreted run takes it from the plugin like any library state.
  Fixture f;
  const auto compiled = f.patrol->find("Patrol");
  ASSERT_TRUE(compiled);
  expect_equivalent(load(tutorial_dir / "patrol.yaml"), *compiled, compiled->states_with(f.generic),
                    model::no_behaviors());
}

TEST(Equivalence, TheRunsDifferWhenTheModelsDiffer) {
  // The comparison can fail: B and B' of the Patrol log different reports.
  Fixture f;
  const auto v2 = BehaviorPlugin::open(plugin("patrol_v2"))->find("Patrol");
  const auto registry = f.patrol->find("Patrol")->states_with(f.generic);
  const auto a = run(*build_behavior(*f.patrol->find("Patrol"), registry), scenarios()[0]);
  const auto b = run(*build_behavior(*v2, registry), scenarios()[0]);
  EXPECT_NE(a, b);
  EXPECT_FALSE(first_difference(a, b).empty());
}
