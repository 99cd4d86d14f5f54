// The capability states, loaded from the real plugin with dlopen, running the paper's mission
// (examples/behaviors/site_patrol.yaml) on simulated time: on a quiet day it measures every
// checkpoint; with the timeline of Fig. 5 and nobody helping it fails at CP 3; with the operator's
// actions of Fig. 5 (autonomy, lock, switch to B' and B'') it measures CP 1, 2 and 4 truly and
// reports CP 3 skipped, in one run of one engine.
#include <gtest/gtest.h>

#include <cstdlib>
#include <functional>

#include "support/recorder.hpp"
#include "tandem/core.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/model/yaml.hpp"
#include "tandem/sim/site.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;

namespace {

const std::string source = TANDEM_SOURCE_DIR;

std::shared_ptr<StateRegistry> library() {
  static const std::shared_ptr<StateRegistry> registry = [] {
    auto r = std::make_shared<StateRegistry>();
    states::register_generic_states(*r);
    const auto report = model::load_plugins(*r, {TANDEM_SIM_PLUGIN_DIR});
    EXPECT_TRUE(report.ok()) << report.summary();
    return r;
  }();
  return registry;
}

model::Document document(const std::string& file) {
  auto parsed = model::load_document(file);
  for (const auto& d : parsed.diagnostics) ADD_FAILURE() << model::format(d);
  return std::move(parsed.document);
}

std::unique_ptr<Behavior> build(const std::string& file, Autonomy autonomy) {
  model::BuildOptions options;
  options.autonomy = autonomy;
  return model::build_behavior(document(file), *library(), model::no_behaviors(), options);
}

void use_site(const std::string& timeline) {
  ::setenv(sim::site_variable, (source + "/examples/sim/earthquake_site.yaml").c_str(), 1);
  if (timeline.empty()) {
    ::unsetenv(sim::timeline_variable);
  } else {
    ::setenv(sim::timeline_variable, timeline.c_str(), 1);
  }
}

/// The log lines a run wrote, as "path: text".
std::vector<std::string> logs(const tandem::testing::Recorder& r) {
  std::vector<std::string> out;
  for (const auto& e : r.of(EventKind::log)) out.push_back(e.path + ": " + e.message);
  return out;
}

bool logged(const tandem::testing::Recorder& r, const std::string& text) {
  for (const auto& line : logs(r)) {
    if (line.find(text) != std::string::npos) return true;
  }
  return false;
}

/// Ticks `current` on simulated time until it ends; after every tick `react` may submit commands
/// or switch to another version (returned; nullptr keeps the current one).
using React = std::function<std::unique_ptr<Behavior>(Behavior&)>;
BehaviorStatus drive(std::unique_ptr<Behavior>& current, SimulatedClock& clock, const React& react = {}) {
  current->start(clock.now());
  for (int ticks = 0; current->running() && ticks < 200000; ++ticks) {
    current->tick(clock.now());
    if (react) {
      if (auto next = react(*current)) current = std::move(next);
    }
    const Time due = current->next_due();
    if (due == Time::max()) break;
    clock.sleep_until(due);
  }
  return current->status();
}

}  // namespace

TEST(Mission, TheStatesComeFromThePluginWithTheirDocumentation) {
  const auto r = library();
  for (const char* name : {"NavigateToCheckpoint", "NavigateToNode", "PositionArm", "SetFlippers", "MeasureGauge",
                           "MeasureLever", "ReportCheckpoint", "SkipCheckpoint", "ReportMission"}) {
    const auto impl = r->find(name);
    ASSERT_TRUE(impl) << name;
    EXPECT_NE(impl->origin.find("tandem_sim_states"), std::string::npos) << impl->origin;
    EXPECT_FALSE(impl->spec.description.empty()) << name;
  }
  EXPECT_EQ(r->at("NavigateToCheckpoint")->spec.outcomes,
            (std::vector<std::string>{"reached", "blocked", "unreachable"}));
  EXPECT_EQ(r->at("PositionArm")->spec.outcomes, (std::vector<std::string>{"done", "failed"}));
}

TEST(Mission, TheMissionAndItsNewVersionsCheckClean) {
  for (const std::string& file :
       {source + "/examples/behaviors/site_patrol.yaml", source + "/examples/sim/site_patrol_b1.yaml",
        source + "/examples/sim/site_patrol_b2.yaml"}) {
    const auto ds = model::check(document(file), *library(), model::no_behaviors());
    for (const auto& d : ds) ADD_FAILURE() << model::format(d);
  }
}

TEST(Mission, OnAQuietDayEveryCheckpointIsMeasuredTruly) {
  use_site("");
  SimulatedClock clock;
  auto b = build(source + "/examples/behaviors/site_patrol.yaml", Autonomy::full);
  tandem::testing::Recorder r;
  b->add_observer(r);
  ASSERT_EQ(drive(b, clock), BehaviorStatus::finished) << b->failure();
  EXPECT_EQ(b->outcome(), "done");
  EXPECT_TRUE(logged(r, "cp1 measured: 4.2 bar, pump 1 is safe"));
  EXPECT_TRUE(logged(r, "cp2 measured: 12 deg, valve 2 is safe"));
  EXPECT_TRUE(logged(r, "cp3 measured: 7.5 bar, compressor 3 must be shut down"));
  EXPECT_TRUE(logged(r, "cp4 measured: 65 deg, boiler 4 must be shut down"));
  EXPECT_TRUE(logged(r,
                     "mission report: cp1 measured, cp2 measured, cp3 measured, cp4 measured; shut down: "
                     "compressor 3, boiler 4"));
  // A few minutes of mission took no real time: 18 + 30 + 39 + 62 m at 1 m/s, plus the arm and camera.
  EXPECT_GT(clock.now(), std::chrono::seconds(150));
  EXPECT_LT(clock.now(), std::chrono::seconds(300));
}

TEST(Mission, WithTheEventsOfFig5AndNobodyHelpingItFailsAtCp3) {
  use_site(source + "/examples/sim/fig5_timeline.yaml");
  SimulatedClock clock;
  auto b = build(source + "/examples/behaviors/site_patrol.yaml", Autonomy::full);
  tandem::testing::Recorder r;
  b->add_observer(r);
  ASSERT_EQ(drive(b, clock), BehaviorStatus::finished) << b->failure();
  EXPECT_EQ(b->outcome(), "failed");
  EXPECT_TRUE(logged(r, "the path to cp3 is blocked: replanned via d, c, f, cp3"));
  EXPECT_TRUE(logged(r, "cp3 is unreachable"));
  const auto trace = r.trace();
  EXPECT_NE(std::find(trace.begin(), trace.end(), "exited /cp3/go blocked"), trace.end());
  EXPECT_NE(std::find(trace.begin(), trace.end(), "exited /cp3/go unreachable"), trace.end());
  EXPECT_FALSE(logged(r, "cp4 measured"));
}

TEST(Mission, WithTheOperatorOfFig5ItFinishesInOneRun) {
  use_site(source + "/examples/sim/fig5_timeline.yaml");
  SimulatedClock clock;
  auto b = build(source + "/examples/behaviors/site_patrol.yaml", Autonomy::full);
  tandem::testing::Recorder r;
  b->add_observer(r);
  int step = 0, switches = 0;
  std::size_t seen = 0;
  const auto event = [&](const std::string& line) {
    const auto lines = r.lines();
    for (std::size_t i = seen; i < lines.size(); ++i) {
      if (lines[i] == line) {
        seen = i + 1;
        return true;
      }
    }
    return false;
  };
  // Lock `path`, then switch to `file` once the lock holds, then unlock.
  const auto modify = [&](Behavior& cur, const std::string& path, const std::string& file) {
    cur.submit({.id = 100 + static_cast<CommandId>(step), .action = command::Lock{path}});
    cur.tick(clock.now());
    auto next = build(source + "/examples/sim/" + file, cur.autonomy());
    next->add_observer(r);
    const auto refusal = switch_behavior(cur, *next);
    EXPECT_FALSE(refusal) << refusal->condition << ": " << refusal->message;
    ++switches;
    next->submit({.id = 200 + static_cast<CommandId>(step), .action = command::Unlock{path}});
    return next;
  };
  const React react = [&](Behavior& cur) -> std::unique_ptr<Behavior> {
    if (step == 0 && event("exited /cp3/go blocked")) {  // a
      cur.submit({.id = 1, .action = command::SetAutonomy{Autonomy::high}});
      ++step;
    } else if (step == 1 && event("requested /cp3/go unreachable")) {  // b
      ++step;
      return modify(cur, "/cp3/go", "site_patrol_b1.yaml");
    } else if (step == 2 && event("requested /cp4/lift done")) {  // c
      ++step;
      return modify(cur, "/cp4/lift", "site_patrol_b2.yaml");
    }
    return nullptr;
  };
  const BehaviorStatus status = drive(b, clock, react);
  std::string tail;
  const auto lines = r.lines();
  for (std::size_t i = lines.size() > 30 ? lines.size() - 30 : 0; i < lines.size(); ++i) tail += lines[i] + "\n";
  ASSERT_EQ(status, BehaviorStatus::finished) << b->failure() << "\n" << tail;
  EXPECT_EQ(step, 3);
  EXPECT_EQ(switches, 2);
  EXPECT_EQ(b->outcome(), "done");
  EXPECT_TRUE(logged(r, "cp1 measured: 4.2 bar"));
  EXPECT_TRUE(logged(r, "cp2 measured: 12 deg"));
  EXPECT_TRUE(logged(r, "cp3 skipped: abolished by the operator"));
  EXPECT_TRUE(logged(r, "cp4 measured: 65 deg, boiler 4 must be shut down"));
  EXPECT_TRUE(logged(r, "mission report: cp1 measured, cp2 measured, cp3 skipped, cp4 measured; shut down: boiler 4"));
  EXPECT_TRUE(logged(r, "the sensor arm was hit"));
}

TEST(Mission, ABadSiteFileFailsTheStartNamingTheFileAndLine) {
  const std::string bad = ::testing::TempDir() + "bad_site.yaml";
  model::write_file_atomically(bad, "format: 1\nnodes: {a: [0, 0]}\nwalkways: []\nrobot: {start: z}\n");
  ::setenv(sim::site_variable, bad.c_str(), 1);
  ::unsetenv(sim::timeline_variable);
  SimulatedClock clock;
  auto b = build(source + "/examples/behaviors/site_patrol.yaml", Autonomy::full);
  EXPECT_EQ(drive(b, clock), BehaviorStatus::failed);
  EXPECT_NE(b->failure().find(bad + ":4:16: 'start' 'z' is not a node of the site (nodes: a)"), std::string::npos)
      << b->failure();
}
