// A state class written by hand in a manual section is a state of the library once its plugin is
// loaded: the editor lists it (library_to_json, with the plugin as origin), and models use it.
#include <gtest/gtest.h>

#include "support.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/library.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;
using namespace tandem::codegen;
using namespace tandem::codegen::testing;

namespace {

StateRegistry generic_states() {
  StateRegistry r;
  states::register_generic_states(r);
  return r;
}

const Value* state_in(const Value& library, const std::string& name) {
  for (const auto& s : library["states"]) {
    if (s["name"] == name) return &s;
  }
  return nullptr;
}

}  // namespace

TEST(ManualStates, AppearInTheStateLibraryWithThePluginAsOrigin) {
  StateRegistry registry = generic_states();
  const std::size_t generic = registry.size();
  const auto v1 = BehaviorPlugin::open(plugin("patrol_v1"));
  EXPECT_EQ(v1->find("Patrol")->own_states().names(), std::vector<std::string>{"Survey"});
  EXPECT_TRUE(v1->register_states(registry).empty());
  EXPECT_EQ(registry.size(), generic + 1);

  const Value library = model::library_to_json(registry);
  const Value* survey = state_in(library, "Survey");
  ASSERT_NE(survey, nullptr) << library.dump(2);
  EXPECT_EQ((*survey)["origin"], plugin("patrol_v1").string());
  EXPECT_EQ((*survey)["outcomes"], Value::array({"next", "complete"}));
  EXPECT_EQ((*survey)["input_keys"][0]["name"], "count");
  EXPECT_EQ((*survey)["output_keys"][0]["name"], "count");
  ASSERT_EQ((*survey)["parameters"].size(), 2u);
  EXPECT_EQ((*survey)["parameters"][0]["name"], "ticks");
  EXPECT_EQ((*survey)["parameters"][0]["type"], "integer");
  EXPECT_EQ((*survey)["parameters"][0]["default"], 5);
  EXPECT_TRUE(contains((*survey)["description"].get<std::string>(), "Surveys the checkpoint"));
  EXPECT_EQ(state_in(library, "Wait")->at("origin"), "built-in");
}

TEST(ManualStates, AModelUsesThemLikeLibraryStates) {
  // The tutorial's document, interpreted, with Survey from the loaded plugin: checks clean, runs.
  StateRegistry registry = generic_states();
  const auto v1 = BehaviorPlugin::open(plugin("patrol_v1"));
  (void)v1->register_states(registry);
  const model::Document patrol = load(tutorial_dir / "patrol.yaml");
  const auto diagnostics = model::check(patrol, registry);
  EXPECT_TRUE(diagnostics.empty()) << (diagnostics.empty() ? "" : model::format(diagnostics.front()));
  auto b = model::build_behavior(patrol, registry, model::no_behaviors(), {.parameters = {{"checkpoints", 3}}});
  SimulatedClock clock;
  EXPECT_EQ(run(*b, clock, clock.now() + std::chrono::seconds(60)), BehaviorStatus::finished) << b->failure();
  EXPECT_EQ(b->outputs(), (std::vector<std::pair<std::string, Value>>{{"surveyed", 3}}));

  // Without the plugin the same model names the state it lacks.
  const auto without = model::check(patrol, generic_states());
  ASSERT_FALSE(without.empty());
  EXPECT_TRUE(contains(model::format(without.front()), "Survey")) << model::format(without.front());
}

TEST(ManualStates, AnotherPluginsStateOfTheSameNameIsNotRegisteredOverIt) {
  StateRegistry registry = generic_states();
  auto v1 = BehaviorPlugin::open(plugin("patrol_v1"));
  const auto v2 = BehaviorPlugin::open(plugin("patrol_v2"));
  (void)v1->register_states(registry);
  EXPECT_EQ(v2->register_states(registry), std::vector<std::string>{"Survey"});
  EXPECT_EQ(registry.find("Survey")->origin, plugin("patrol_v1").string());
  EXPECT_TRUE(v1->register_states(registry).empty()) << "registering the same states again changes nothing";
  // Each version still builds with its own Survey first.
  EXPECT_EQ(v2->find("Patrol")->states_with(registry).find("Survey")->origin, plugin("patrol_v2").string());

  // The registry holding v1's state keeps v1's library loaded, and lets it go with the state.
  const auto library = v1->library();
  v1.reset();
  EXPECT_FALSE(library.expired());
  registry = generic_states();
  EXPECT_TRUE(library.expired());
}

TEST(ManualStates, TheCompiledLibraryRegistersTheStatesOfEveryPlugin) {
  CompiledLibrary compiled;
  EXPECT_TRUE(compiled.load({plugin("examples"), plugin("patrol_v1")}).ok());
  StateRegistry registry = generic_states();
  EXPECT_TRUE(compiled.register_states(registry).empty());
  EXPECT_TRUE(registry.find("Survey"));
  EXPECT_EQ(registry.size(), generic_states().size() + 1);
}
