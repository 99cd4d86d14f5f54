// Behavior plugins: what they export (name, embedded model, hash, a factory of the runtime tree),
// the model read back from a loaded plugin, the loader's refusals, search paths and listings, fresh
// images, and the code of a behavior's manual sections run when it is created.
#include <gtest/gtest.h>

#include "support.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/codegen/generate.hpp"
#include "tandem/core/error.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/json.hpp"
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

template <typename F>
std::string error_of(F f) {
  try {
    f();
  } catch (const LogicError& e) {
    return e.what();
  }
  return "";
}

/// Every leaf's parameters and every container's default userdata, path by path, with JSON types.
void collect(const Node& n, std::vector<std::string>& out) {
  // The JSON type (integer, unsigned, float, ...) by its code: dump() alone does not tell them apart.
  const auto typed = [](const Value& v) { return std::to_string(static_cast<int>(v.type())) + ":" + v.dump(); };
  if (!n.is_container()) {
    for (const auto& [k, v] : static_cast<const Leaf&>(n).parameters().items())
      out.push_back(n.path() + " " + k + "=" + typed(v));
    return;
  }
  const auto& c = static_cast<const tandem::Container&>(n);
  for (std::uint32_t s = 0; s < c.userdata().size(); ++s) {
    const auto& slot = c.userdata().slot(s);
    out.push_back(n.path() + " userdata " + c.userdata().key(s) + "=" + (slot.defined ? typed(slot.value) : "-"));
  }
  for (std::size_t i = 0; i < c.size(); ++i) collect(c.child(i), out);
}

std::vector<std::string> contents(const Behavior& b) {
  std::vector<std::string> out;
  collect(b.root(), out);
  return out;
}

}  // namespace

TEST(CompiledPlugin, ExportsEveryExampleWithItsModel) {
  const auto loaded = BehaviorPlugin::open(plugin("examples"));
  model::BehaviorSet examples;
  for (const auto& d : examples.load_directory(examples_dir)) ADD_FAILURE() << model::format(d);
  std::vector<std::string> expected = examples.names();
  expected.push_back("Values");
  std::sort(expected.begin(), expected.end());
  std::vector<std::string> names = loaded->names();
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, expected);

  for (const auto& name : examples.names()) {
    SCOPED_TRACE(name);
    const auto compiled = loaded->find(name);
    ASSERT_TRUE(compiled);
    const auto& document = *examples.find(name);
    // The model travels with the code: the plugin gives back the document it was generated from.
    EXPECT_EQ(compiled->document(), document);
    EXPECT_EQ(compiled->document_text(), model::write_document(document));
    EXPECT_EQ(compiled->hash(), model::document_hash(document));
    EXPECT_EQ(compiled->id(), model::behavior_id_of(model::document_hash(document)));
    EXPECT_EQ(compiled->plugin().file(), plugin("examples"));
    EXPECT_EQ(compiled->own_states().size(), 0u);
  }
  EXPECT_FALSE(loaded->find("Nonexistent"));
}

TEST(CompiledPlugin, ItsTreeIsTheInterpretedTreeValueForValue) {
  const auto loaded = BehaviorPlugin::open(plugin("examples"));
  const StateRegistry registry = generic_states();
  const auto values = loaded->find("Values");
  ASSERT_TRUE(values);
  const auto compiled = build_behavior(*values, registry);
  const auto interpreted = model::build_behavior(load(data_dir / "values.yaml"), registry);
  const auto c = contents(*compiled);
  EXPECT_EQ(c, contents(*interpreted));
  EXPECT_GE(c.size(), 22u);
  std::string all;
  for (const auto& line : c) all += line + "\n";
  const auto code = [](Value::value_t t) { return std::to_string(static_cast<int>(t)); };
  EXPECT_TRUE(contains(all, "/ userdata huge=" + code(Value::value_t::number_unsigned) + ":18446744073709551615\n"))
      << all;
  EXPECT_TRUE(contains(all, "/ userdata big=" + code(Value::value_t::number_integer) + ":9223372036854775807\n"));
  EXPECT_TRUE(contains(all, "/ userdata whole=" + code(Value::value_t::number_float) + ":2.0\n"));
  const Value* text = static_cast<const Leaf*>(compiled->find("/log"))->parameters().find("text");
  ASSERT_TRUE(text);
  EXPECT_EQ(text->get<std::string>().size(), 38u) << "the NUL and what follows it are kept";
}

TEST(CompiledPlugin, TheLoaderRefusesWhatItCannotTrust) {
  EXPECT_TRUE(contains(error_of([] { (void)BehaviorPlugin::open(plugin("nowhere")); }), "no such file"));
  const std::string tampered = error_of([] { (void)BehaviorPlugin::open(plugin("broken_tampered")); });
  EXPECT_TRUE(contains(tampered, "is not the one its code was generated from")) << tampered;
  EXPECT_TRUE(contains(tampered, "0123456789abcdef")) << tampered;
  const std::string abi = error_of([] { (void)BehaviorPlugin::open(plugin("broken_abi")); });
  EXPECT_TRUE(contains(abi, "ABI version " + std::to_string(behavior_abi_version + 41))) << abi;
  EXPECT_TRUE(contains(abi, plugin("broken_abi").string() + ": ")) << "the message names the file, not the copy";
  const std::string state_plugin = error_of([] { (void)BehaviorPlugin::open(plugin("rescue_states")); });
  EXPECT_TRUE(contains(state_plugin, "is a state plugin, not a behavior plugin")) << state_plugin;

  TempDir dir("not-a-library");
  write_text(dir.path / "text.so", "not a shared library\n");
  const std::string garbage = error_of([&] { (void)BehaviorPlugin::open(dir.path / "text.so"); });
  EXPECT_TRUE(contains(garbage, (dir.path / "text.so").string() + ": cannot be loaded")) << garbage;
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1) << "no copy is left behind";
}

TEST(CompiledLibrary, LoadsTheGoodPluginsOfASearchPathAndReportsTheRest) {
  CompiledLibrary library;
  const BehaviorReport report = library.load({plugin_dir, plugin_dir / "missing"});
  std::vector<std::string> failed;
  for (const auto& f : report.failed) failed.push_back(f.file.filename().string());
  std::sort(failed.begin(), failed.end());
  EXPECT_EQ(failed, (std::vector<std::string>{"broken_abi.so", "broken_tampered.so", "rescue_states.so"}));
  EXPECT_EQ(report.loaded.size(), 3u);  // examples, patrol_v1, patrol_v2
  for (const char* name : {"Collect Samples", "Hello World", "Inspect Site", "Patrol", "Values", "Watch Battery"}) {
    EXPECT_TRUE(library.find(name)) << name;
  }
  // Two plugins hold a Patrol: the first one in name order stays, and the second is a warning.
  EXPECT_EQ(library.find("Patrol")->plugin().file(), plugin("patrol_v1"));
  const std::string summary = report.summary(true);
  EXPECT_TRUE(contains(summary, "behavior 'Patrol' is loaded already from " + plugin("patrol_v1").string())) << summary;
  EXPECT_TRUE(contains(summary, "missing: behavior search path entry does not exist")) << summary;
  EXPECT_TRUE(contains(summary, "and 1 state(s) of its own")) << summary;
  const Value json = report.to_json();
  EXPECT_EQ(json["failed"].size(), 3u);
  EXPECT_EQ(json["loaded"].size(), 3u);

  // A recompiled version can replace the known one.
  EXPECT_EQ(library.add(BehaviorPlugin::open(plugin("patrol_v2")), true), std::vector<std::string>{});
  EXPECT_EQ(library.find("Patrol")->plugin().file(), plugin("patrol_v2"));
  EXPECT_EQ(library.add(BehaviorPlugin::open(plugin("patrol_v1"))), std::vector<std::string>{"Patrol"});
  EXPECT_EQ(library.find("Patrol")->plugin().file(), plugin("patrol_v2"));
}

TEST(CompiledLibrary, TheStationListsCompiledBehaviorsWithTheirModels) {
  BehaviorReport report;
  const auto listed = list_compiled_behaviors({plugin("examples"), plugin("patrol_v2")}, &report);
  EXPECT_TRUE(report.ok()) << report.summary();
  std::vector<std::string> names;
  for (const auto& b : listed) names.push_back(b.name);
  EXPECT_EQ(names, (std::vector<std::string>{"Collect Samples", "Hello World", "Inspect Site", "Patrol", "Site Patrol",
                                             "Values", "Watch Battery"}));
  const auto& patrol = listed[3];
  EXPECT_EQ(patrol.file, plugin("patrol_v2"));
  EXPECT_EQ(*patrol.document, load(data_dir / "patrol_v2" / "patrol.yaml"));
  EXPECT_EQ(patrol.hash, model::document_hash(*patrol.document));
  // The listing loaded the plugins to read them and let them go again.
  EXPECT_FALSE(mapped(plugin_dir / ".examples.so.tandem-")) << "the listing keeps no plugin loaded";
}

TEST(CompiledLibrary, SearchPathFromOptionsThenEnvironment) {
  ::setenv(behavior_path_variable, "/a::/b", 1);
  EXPECT_EQ(behavior_search_path({"/x"}), (std::vector<fs::path>{"/x", "/a", "/b"}));
  EXPECT_EQ(behavior_search_path({"/x"}, false), (std::vector<fs::path>{"/x"}));
  ::unsetenv(behavior_path_variable);
}

TEST(CompiledPlugin, EachOpenLoadsAFreshImageSoARebuiltFileIsANewVersion) {
  TempDir dir("rebuilt");
  const fs::path file = dir.path / "patrol.so";
  fs::copy_file(plugin("patrol_v1"), file);
  auto v1 = BehaviorPlugin::open(file);
  fs::copy_file(plugin("patrol_v2"), file, fs::copy_options::overwrite_existing);  // "rebuilt" at the same path
  const auto v2 = BehaviorPlugin::open(file);
  EXPECT_EQ(v1->find("Patrol")->hash(), model::document_hash(load(tutorial_dir / "patrol.yaml")));
  EXPECT_EQ(v2->find("Patrol")->hash(), model::document_hash(load(data_dir / "patrol_v2" / "patrol.yaml")));
  EXPECT_NE(v1->library().lock(), v2->library().lock());
  EXPECT_EQ(std::distance(fs::directory_iterator(dir.path), fs::directory_iterator()), 1) << "the copies are gone";

  const auto image = v1->library().lock()->file();
  EXPECT_TRUE(mapped(image));
  std::weak_ptr<const BehaviorPlugin> gone = v1;
  v1.reset();
  EXPECT_TRUE(gone.expired());
  EXPECT_FALSE(mapped(image)) << "the last owner gone, the image is unloaded";
}

TEST(CompiledPlugin, TheCreationSectionRunsEachTimeTheBehaviorIsCreated) {
  const auto patrol = BehaviorPlugin::open(plugin("patrol_v1"))->find("Patrol");
  StateRegistry registry = generic_states();
  EXPECT_NO_THROW((void)build_behavior(*patrol, registry));
  // Each parameter is within its limits, but together they make a patrol the creation code refuses.
  const std::string why = error_of([&] {
    (void)build_behavior(*patrol, registry, {.build = {.parameters = {{"checkpoints", 20}, {"survey_ticks", 1000}}}});
  });
  EXPECT_TRUE(contains(why, "compiled behavior 'Patrol' (" + plugin("patrol_v1").string() +
                                "): a patrol of more than "
                                "ten minutes of surveys"))
      << why;
}

TEST(CompiledPlugin, BuildingChecksTheModelFirstAndNamesWhatIsMissing) {
  const auto hello = BehaviorPlugin::open(plugin("examples"))->find("Hello World");
  const StateRegistry empty;
  const std::string checked = error_of([&] { (void)build_behavior(*hello, empty); });
  EXPECT_TRUE(contains(checked, "compiled behavior 'Hello World'")) << checked;
  EXPECT_TRUE(contains(checked, "fails the consistency check")) << checked;
  const std::string unchecked = error_of([&] { (void)build_behavior(*hello, empty, {.check = false}); });
  EXPECT_TRUE(contains(unchecked, "Log")) << unchecked;
  const std::string parameter = error_of([&] {
    (void)build_behavior(*hello, generic_states(), {.build = {.parameters = {{"pause", "long"}}}});
  });
  EXPECT_TRUE(contains(parameter, "parameter 'pause'")) << parameter;

  // The behaviors it embeds come from its own plugin first.
  const auto site = BehaviorPlugin::open(plugin("examples"))->find("Inspect Site");
  const auto built = build_behavior(*site, generic_states());
  EXPECT_TRUE(built->find("/sample/compute/weigh")) << "Collect Samples is embedded at /sample";
}

TEST(CompiledPlugin, APreparationGivesTheNameAndTheIdOfTheModel) {
  const auto library = std::make_shared<CompiledLibrary>();
  (void)library->load({plugin("examples")});
  const auto registry = std::make_shared<const StateRegistry>(generic_states());
  const engine::Prepared prepared = prepare(library, "Hello World", registry)();
  ASSERT_TRUE(prepared.behavior);
  EXPECT_EQ(prepared.name, "Hello World");
  EXPECT_EQ(prepared.id, library->find("Hello World")->id());
  EXPECT_EQ(prepared.behavior->name(), "Hello World");
  const std::string unknown = error_of([&] { (void)prepare(library, "Patrol", registry); });
  EXPECT_TRUE(contains(unknown, "no compiled behavior 'Patrol' (compiled: Collect Samples, Hello World")) << unknown;
}
