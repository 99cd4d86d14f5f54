// Runtime switch to a recompiled version on the executive: while a compiled B runs locked, a plugin
// with B' is built (here: put in place of B's file, as a rebuild does) and loaded, and the switch
// procedure applies exactly as for documents. The old library stays loaded while anything of it
// runs and is unloaded when nothing of it is left.
#include <gtest/gtest.h>

#include <thread>

#include "support.hpp"
#include "support/recorder.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/engine/executive.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/json.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;
using namespace tandem::codegen;
using namespace tandem::codegen::testing;
using namespace std::chrono_literals;
using engine::Status;

namespace {

/// The executive on a simulated clock, driven by the test: one spin_once() and 100 ms per tick.
struct Robot final : engine::Listener {
  tandem::testing::Recorder rec;  // before the executive: outlives it
  std::vector<engine::StatusReport> statuses;
  SimulatedClock clock;
  engine::Executive executive{clock, {.heartbeat_period = 1h, .link_loss = {.timeout = 24h}}};

  Robot() { executive.add_listener(*this); }
  void on_event(const Event& e) override { rec.on_event(e); }
  void on_status(const engine::StatusReport& r) override { statuses.push_back(r); }

  /// Spins (without moving the clock) until the executive reports on `command` with one of
  /// `wanted`, or with an error; the worker thread prepares meanwhile.
  engine::StatusReport await(CommandId command, std::initializer_list<Status> wanted) {
    const auto limit = std::chrono::steady_clock::now() + 30s;
    for (std::size_t seen = 0; std::chrono::steady_clock::now() < limit;) {
      executive.spin_once();
      for (; seen < statuses.size(); ++seen) {
        const auto& s = statuses[seen];
        if (s.command != command && !(s.status == Status::running && command_started(command))) continue;
        if (s.status == Status::error || std::find(wanted.begin(), wanted.end(), s.status) != wanted.end()) return s;
      }
      std::this_thread::sleep_for(1ms);
    }
    ADD_FAILURE() << "no report on command " << command;
    return {};
  }
  [[nodiscard]] bool command_started(CommandId command) const {
    return std::any_of(statuses.begin(), statuses.end(),
                       [&](const auto& s) { return s.command == command && s.status == Status::started; });
  }
  void ticks(int n) {
    for (int i = 0; i < n; ++i) {
      executive.spin_once();
      clock.advance(100ms);
    }
  }
  /// Ticks until an event described as `line` arrives (after event index `from`); false if none does.
  bool tick_until(const std::string& line, std::size_t from = 0, int limit = 600) {
    for (int i = 0; i < limit; ++i) {
      const auto lines = rec.lines(from);
      if (std::find(lines.begin(), lines.end(), line) != lines.end()) return true;
      ticks(1);
    }
    return false;
  }
  [[nodiscard]] const tandem::testing::Recorded* find(const std::string& line, std::size_t from = 0) const {
    for (std::size_t i = from; i < rec.events.size(); ++i) {
      if (tandem::testing::describe(rec.events[i]) == line) return &rec.events[i];
    }
    return nullptr;
  }
  [[nodiscard]] std::size_t count(const std::string& line, std::size_t from = 0) const {
    const auto lines = rec.lines(from);
    return static_cast<std::size_t>(std::count(lines.begin(), lines.end(), line));
  }
};

const Values patrol_parameters{{"checkpoints", 1}, {"survey_ticks", 40}};

std::shared_ptr<const StateRegistry> generic_states() {
  auto r = std::make_shared<StateRegistry>();
  states::register_generic_states(*r);
  return r;
}

engine::Preparation compiled(const std::shared_ptr<const BehaviorPlugin>& plugin, const StateRegistry& registry,
                             Values parameters = patrol_parameters) {
  return prepare(plugin->find("Patrol"), std::make_shared<const StateRegistry>(registry),
                 {.build = {.parameters = std::move(parameters)}});
}

engine::Preparation document(const fs::path& file, std::shared_ptr<const StateRegistry> registry,
                             Values parameters = patrol_parameters) {
  auto d = std::make_shared<const model::Document>(load(file));
  return [d, registry, parameters] {
    return engine::Prepared{model::build_behavior(*d, *registry, model::no_behaviors(), {.parameters = parameters}),
                            d->name, model::behavior_id_of(model::document_hash(*d))};
  };
}

/// Starts Patrol v1 and locks `locked` once it is entered; returns the index of the lock's event.
std::size_t start_locked(Robot& r, engine::Preparation b, const std::string& locked) {
  r.executive.start(std::move(b), 1);
  EXPECT_EQ(r.await(1, {Status::running}).status, Status::running);
  EXPECT_TRUE(r.tick_until("entered " + locked));
  r.executive.submit({2, command::Lock{locked}});
  const std::size_t mark = r.rec.mark();
  EXPECT_TRUE(r.tick_until("locked " + locked, mark, 5));
  return mark;
}

}  // namespace

TEST(Switch, ACompiledBehaviorRunningLockedSwitchesToItsRecompiledVersion) {
  TempDir dir("switch");
  const fs::path file = dir.path / "patrol.so";
  fs::copy_file(plugin("patrol_v1"), file);
  const auto registry = generic_states();

  Robot r;
  std::weak_ptr<const model::PluginLibrary> library_b;
  fs::path image_b;
  {
    const auto b = BehaviorPlugin::open(file);
    library_b = b->library();
    image_b = library_b.lock()->file();
    start_locked(r, compiled(b, *registry), "/survey");
  }  // from here on, only the running behavior holds B's library
  ASSERT_FALSE(library_b.expired());
  const auto* entered = r.find("entered /survey");
  ASSERT_NE(entered, nullptr);
  r.ticks(10);  // the survey is under way

  // B' is built (its plugin put where B's was) and loaded while B keeps running.
  fs::copy_file(plugin("patrol_v2"), file, fs::copy_options::overwrite_existing);
  std::weak_ptr<const model::PluginLibrary> library_b2;
  const std::size_t before = r.rec.mark();
  {
    const auto b2 = BehaviorPlugin::open(file);
    ASSERT_EQ(b2->find("Patrol")->hash(), model::document_hash(load(data_dir / "patrol_v2" / "patrol.yaml")));
    library_b2 = b2->library();
    r.executive.switch_to(compiled(b2, *registry), 3);
  }
  const engine::StatusReport switched = r.await(3, {Status::switched});
  ASSERT_EQ(switched.status, Status::switched) << switched.detail;
  EXPECT_EQ(switched.behavior_id,
            model::behavior_id_of(model::document_hash(load(data_dir / "patrol_v2" / "patrol.yaml"))));
  EXPECT_TRUE(std::any_of(r.statuses.begin(), r.statuses.end(),
                          [](const auto& s) { return s.command == 3 && s.status == Status::switching; }));
  EXPECT_FALSE(library_b.expired()) << "B's survey object runs on in B': B's library stays loaded";
  EXPECT_TRUE(mapped(image_b));

  // The locked survey goes on where it was: not entered again, done 40 ticks after it was entered.
  ASSERT_TRUE(r.tick_until("held /survey complete", before));
  EXPECT_EQ(r.count("entered /survey", before), 0u);
  const auto* surveyed = r.find("log info /survey: checkpoint 1 surveyed in 40 ticks", before);
  ASSERT_NE(surveyed, nullptr);
  EXPECT_EQ(surveyed->time - entered->time, 3900ms) << "40 ticks of 100 ms since it was entered, switch or not";

  // Unlocked, it leaves in B': B''s new report, then its new state reading a key new in B' (default).
  r.executive.submit({4, command::Unlock{"/survey"}});
  ASSERT_TRUE(r.tick_until("finished done", before));
  const auto lines = r.rec.lines(before);
  const auto at = [&](const std::string& l) { return std::find(lines.begin(), lines.end(), l) - lines.begin(); };
  EXPECT_LT(at("exited /survey complete"), at("log info /report: Patrol complete: 1 checkpoints surveyed."));
  EXPECT_LT(at("log info /report: Patrol complete: 1 checkpoints surveyed."),
            at("log info /home: Returning to the dock."));
  EXPECT_LT(at("log info /home: Returning to the dock."), static_cast<std::ptrdiff_t>(lines.size()));

  // B' has ended but is still the executive's last behavior: B's survey object is still in its tree.
  EXPECT_FALSE(library_b.expired());
  r.executive.start(prepare(BehaviorPlugin::open(plugin("examples"))->find("Hello World"), registry), 5);
  ASSERT_EQ(r.await(5, {Status::running}).status, Status::running);
  EXPECT_TRUE(library_b.expired()) << "nothing of B is left: its library is unloaded";
  EXPECT_FALSE(mapped(image_b));
  EXPECT_TRUE(library_b2.expired());
}

TEST(Switch, TheOldLibraryIsUnloadedAsSoonAsNothingOfItRuns) {
  // Locked in a state of the library (a Wait), nothing of B moves into B': B's library goes with B.
  const auto registry = generic_states();
  Robot r;
  std::weak_ptr<const model::PluginLibrary> library_b;
  fs::path image_b;
  {
    const auto b = BehaviorPlugin::open(plugin("patrol_v1"));
    library_b = b->library();
    image_b = library_b.lock()->file();
    start_locked(r, compiled(b, *registry), "/drive");
  }
  r.executive.switch_to(compiled(BehaviorPlugin::open(plugin("patrol_v2")), *registry), 3);
  ASSERT_EQ(r.await(3, {Status::switched}).status, Status::switched);
  // B is freed on the executive's worker thread (Executive::release) while B' ticks: just after.
  for (int i = 0; i < 10000 && (!library_b.expired() || mapped(image_b)); ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
  EXPECT_TRUE(library_b.expired());
  EXPECT_FALSE(mapped(image_b));
  r.executive.submit({4, command::Unlock{"/drive"}});
  EXPECT_TRUE(r.tick_until("log info /home: Returning to the dock."));
}

TEST(Switch, TheConditionsAreThoseOfDocuments) {
  // Each refusal of a compiled B' is word for word the refusal of the document B' in its place.
  const auto registry = generic_states();
  const auto v2 = BehaviorPlugin::open(plugin("patrol_v2"));
  auto with_v2_states = std::make_shared<StateRegistry>(v2->find("Patrol")->states_with(*registry));
  const fs::path v2_document = data_dir / "patrol_v2" / "patrol.yaml";

  Robot r;
  r.executive.start(compiled(BehaviorPlugin::open(plugin("patrol_v1")), *registry), 1);
  ASSERT_EQ(r.await(1, {Status::running}).status, Status::running);
  ASSERT_TRUE(r.tick_until("entered /survey"));

  // No lock.
  r.executive.switch_to(compiled(v2, *registry), 10);
  const std::string unlocked = r.await(10, {Status::switched}).detail;
  EXPECT_TRUE(contains(unlocked, "switch refused [lock]")) << unlocked;
  r.executive.switch_to(document(v2_document, with_v2_states), 11);
  EXPECT_EQ(r.await(11, {Status::switched}).detail, unlocked);

  // Locked, but the running state's parameters differ in B'.
  r.executive.submit({12, command::Lock{"/survey"}});
  r.ticks(2);
  const Values longer{{"checkpoints", 1}, {"survey_ticks", 41}};
  r.executive.switch_to(compiled(v2, *registry, longer), 13);
  const std::string changed = r.await(13, {Status::switched}).detail;
  EXPECT_TRUE(contains(changed, "switch refused [active_path] at /survey: the parameters of the active state"))
      << changed;
  r.executive.switch_to(document(v2_document, with_v2_states, longer), 14);
  EXPECT_EQ(r.await(14, {Status::switched}).detail, changed);

  // B kept running through all of it, and the lock is still there: a good B' now switches.
  EXPECT_EQ(r.count("locked /survey"), 1u);
  r.executive.switch_to(compiled(v2, *registry), 15);
  EXPECT_EQ(r.await(15, {Status::switched}).status, Status::switched);
}

TEST(Switch, CompiledAndDocumentVersionsSwitchIntoEachOther) {
  const auto registry = generic_states();
  const auto v1 = BehaviorPlugin::open(plugin("patrol_v1"));
  auto with_states = std::make_shared<StateRegistry>(v1->find("Patrol")->states_with(*registry));
  Robot r;
  const std::size_t mark = start_locked(r, compiled(v1, *registry), "/survey");
  // Compiled B -> document B' (its Survey from the library, as the editor would use it).
  r.executive.switch_to(document(data_dir / "patrol_v2" / "patrol.yaml", with_states), 3);
  ASSERT_EQ(r.await(3, {Status::switched}).status, Status::switched);
  // Document B' -> compiled B again (the tutorial's model).
  r.executive.switch_to(compiled(v1, *registry), 4);
  ASSERT_EQ(r.await(4, {Status::switched}).status, Status::switched);
  r.executive.submit({5, command::Unlock{"/survey"}});
  ASSERT_TRUE(r.tick_until("finished done", mark));
  EXPECT_EQ(r.count("entered /survey", mark), 0u);
  EXPECT_EQ(r.count("log info /report: Surveyed 1 checkpoints.", mark), 1u);
  EXPECT_EQ(r.count("log info /home: Returning to the dock.", mark), 0u);
}
