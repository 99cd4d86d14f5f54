// Plugins: loading good ones, refusing broken ones with a clear error without stopping the others,
// the search path, the library's lifetime, and the library JSON for the editor.
#include <gtest/gtest.h>

#include <dlfcn.h>

#include <cstdlib>
#include <fstream>

#include "tandem/core.hpp"
#include "tandem/model/library.hpp"
#include "tandem/model/plugin.hpp"

using namespace tandem;
using namespace tandem::model;
namespace fs = std::filesystem;

namespace {

const fs::path plugin_dir = TANDEM_TEST_PLUGIN_DIR;

fs::path plugin(const std::string& name) {
  return plugin_dir / (name + TANDEM_TEST_PLUGIN_SUFFIX);
}

bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// The single failure of loading `name` alone into an empty registry ("" when it loads).
std::string failure_of(const std::string& name, StateRegistry& registry) {
  const PluginReport report = load_plugin(registry, plugin(name));
  if (report.failed.empty()) return "";
  EXPECT_EQ(report.failed.size(), 1u);
  EXPECT_EQ(report.failed[0].file, plugin(name));
  EXPECT_TRUE(report.loaded.empty());
  return report.failed[0].error;
}

std::string failure_of(const std::string& name) {
  StateRegistry registry;
  std::string error = failure_of(name, registry);
  EXPECT_EQ(registry.size(), 0u) << "a failed plugin registered states";
  return error;
}

/// Whether `file` is loaded in this process right now (without loading it).
bool is_loaded(const fs::path& file) {
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_NOLOAD);
  if (!handle) return false;
  dlclose(handle);
  return true;
}

/// A temporary directory, removed at the end of the test.
struct TempDir {
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("tandem-plugin-test-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

}  // namespace

TEST(Plugin, LoadsItsStatesWithTheFileAsOrigin) {
  StateRegistry registry;
  const PluginReport report = load_plugin(registry, plugin("alpha_states"));
  EXPECT_TRUE(report.ok()) << report.summary();
  ASSERT_EQ(report.loaded.size(), 1u);
  EXPECT_EQ(report.loaded[0].file, plugin("alpha_states"));
  EXPECT_EQ(report.loaded[0].states, (std::vector<std::string>{"TestBeep", "TestCounter"}));
  EXPECT_EQ(report.state_count(), 2u);
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"TestBeep", "TestCounter"}));
  EXPECT_EQ(registry.at("TestBeep")->origin, plugin("alpha_states").string());
  EXPECT_EQ(registry.at("TestCounter")->spec.parameters.at(0).name, "count");
}

TEST(Plugin, ItsStatesRunInABehavior) {
  StateRegistry registry;
  ASSERT_TRUE(load_plugin(registry, plugin("alpha_states")).ok());
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .output_keys({"counted"})
                  .add("beep", registry.at("TestBeep"), {}, {.transitions = {{"done", "count"}}})
                  .add("count", registry.at("TestCounter"), {{"count", 4}}, {.transitions = {{"done", "finished"}}})
                  .build();
  Behavior behavior(std::move(root));
  SimulatedClock clock;
  EXPECT_EQ(run(behavior, clock), BehaviorStatus::finished);
  EXPECT_EQ(*behavior.userdata_of("/", "counted"), 4);
}

TEST(Plugin, ParameterDependentInterfaceOfAPluginState) {
  StateRegistry registry;
  ASSERT_TRUE(load_plugin(registry, plugin("beta_states")).ok());
  const auto impl = registry.at("TestChoose");
  const Value interface = instance_to_json(*impl, {{"outcomes", {"left", "right"}}, {"pick", "right"}});
  EXPECT_EQ(interface["outcomes"], Value({"left", "right"}));
  EXPECT_EQ(interface["values"]["pick"], "right");
  EXPECT_TRUE(implementation_to_json(*impl)["parameter_dependent"].get<bool>());
  auto root = StateMachineBuilder()
                  .outcomes({"went_left", "went_right"})
                  .add("choose", impl, {{"outcomes", {"left", "right"}}, {"pick", "right"}},
                       {.transitions = {{"left", "went_left"}, {"right", "went_right"}}})
                  .build();
  Behavior behavior(std::move(root));
  SimulatedClock clock;
  EXPECT_EQ(run(behavior, clock), BehaviorStatus::finished);
  EXPECT_EQ(behavior.outcome(), "went_right");
}

TEST(Plugin, LibraryStaysLoadedWhileAnImplementationLivesAndIsUnloadedAfter) {
  const fs::path file = plugin("alpha_states");
  ASSERT_FALSE(is_loaded(file)) << "another test kept it loaded";
  std::shared_ptr<const Implementation> counter;
  {
    StateRegistry registry;
    ASSERT_TRUE(load_plugin(registry, file).ok());
    EXPECT_TRUE(is_loaded(file));
    counter = registry.at("TestCounter");
  }
  // The registry is gone; the implementation it handed out still works.
  EXPECT_TRUE(is_loaded(file));
  {
    auto root = StateMachineBuilder()
                    .outcomes({"finished"})
                    .add("count", counter, {{"count", 2}}, {.transitions = {{"done", "finished"}}})
                    .build();
    counter.reset();  // the behavior's leaf holds it now
    Behavior behavior(std::move(root));
    SimulatedClock clock;
    EXPECT_EQ(run(behavior, clock), BehaviorStatus::finished);
    EXPECT_TRUE(is_loaded(file));
  }
  EXPECT_FALSE(is_loaded(file));
}

TEST(Plugin, MissingEntryPointSaysItIsNotAPlugin) {
  const std::string error = failure_of("broken_no_entry");
  EXPECT_TRUE(contains(error, plugin("broken_no_entry").string() + ": is not a Tandem plugin: it has no entry point "
                                                                   "'tandem_plugin_entry'"))
      << error;
  EXPECT_TRUE(contains(error, "TANDEM_PLUGIN(register_function)")) << error;
}

TEST(Plugin, WrongAbiVersionAsksForARebuild) {
  const std::string error = failure_of("broken_wrong_abi");
  EXPECT_TRUE(contains(error, plugin("broken_wrong_abi").string() + ": was built for plugin ABI version 999, but "
                                                                    "this engine uses version 1: rebuild"))
      << error;
}

TEST(Plugin, WrongLayoutNamesTheDifference) {
  const std::string error = failure_of("broken_layout");
  EXPECT_TRUE(contains(error, "was built with another compiler setup or Tandem version")) << error;
  EXPECT_TRUE(contains(error, "sizeof(std::string) 8 here " + std::to_string(sizeof(std::string)))) << error;
  EXPECT_TRUE(contains(error, "nlohmann_json version")) << error;
}

TEST(Plugin, ThrowingRegisterFunctionIsReportedWithItsMessage) {
  const std::string error = failure_of("broken_throwing");
  EXPECT_TRUE(contains(error, plugin("broken_throwing").string() + ": its register function failed: the arm driver "
                                                                   "is not installed"))
      << error;
}

TEST(Plugin, NonsenseStateIsReportedWithWhatIsWrong) {
  const std::string error = failure_of("broken_nonsense");
  EXPECT_TRUE(contains(error, "its register function failed: state implementation 'TestStuck' declares no outcome"))
      << error;
}

TEST(Plugin, PluginWithoutStatesIsReported) {
  EXPECT_TRUE(contains(failure_of("broken_empty"), "registers no state")) << failure_of("broken_empty");
}

TEST(Plugin, DuplicateStateNameRegistersNothingOfThePlugin) {
  StateRegistry registry;
  ASSERT_TRUE(load_plugin(registry, plugin("alpha_states")).ok());
  const std::string error = failure_of("zeta_duplicate", registry);
  EXPECT_TRUE(contains(error, plugin("zeta_duplicate").string() +
                                  ": declares state 'TestBeep', which is already "
                                  "registered from " +
                                  plugin("alpha_states").string() + ": rename the state"))
      << error;
  EXPECT_EQ(registry.find("TestUnique"), nullptr);  // all or nothing
  EXPECT_EQ(registry.at("TestBeep")->origin, plugin("alpha_states").string());
}

TEST(Plugin, DuplicateOfABuiltInStateIsReported) {
  StateRegistry registry;
  auto builtin = std::make_shared<Implementation>();
  builtin->name = "TestBeep";
  builtin->spec = {.description = "built in", .outcomes = {"done"}};
  builtin->create = [](const Parameters&) -> std::unique_ptr<State> { return nullptr; };
  registry.add(builtin);
  const std::string error = failure_of("alpha_states", registry);
  EXPECT_TRUE(contains(error, "declares state 'TestBeep', which is already registered from built-in")) << error;
  EXPECT_EQ(registry.size(), 1u);
}

TEST(Plugin, FileThatIsNotALibraryCannotBeLoaded) {
  TempDir dir("garbage");
  const fs::path file = dir.path / ("garbage" + std::string(TANDEM_TEST_PLUGIN_SUFFIX));
  std::ofstream(file) << "not a shared library\n";
  StateRegistry registry;
  const PluginReport report = load_plugin(registry, file);
  ASSERT_EQ(report.failed.size(), 1u);
  EXPECT_TRUE(contains(report.failed[0].error, file.string() + ": cannot be loaded: ")) << report.failed[0].error;
  EXPECT_TRUE(contains(report.failed[0].error, "ldd")) << report.failed[0].error;
}

TEST(Plugin, MissingFileIsReported) {
  StateRegistry registry;
  const PluginReport report = load_plugin(registry, plugin_dir / "no_such_plugin.so");
  ASSERT_EQ(report.failed.size(), 1u);
  EXPECT_TRUE(contains(report.failed[0].error, "no_such_plugin.so: no such file")) << report.failed[0].error;
}

TEST(Plugin, DirectoryLoadsEveryPluginAndBrokenOnesDoNotStopTheOthers) {
  StateRegistry registry;
  const PluginReport report = load_plugins(registry, {plugin_dir, plugin_dir / "missing_dir"});
  std::vector<std::string> loaded, failed;
  for (const auto& p : report.loaded) loaded.push_back(p.file.filename().string());
  for (const auto& f : report.failed) failed.push_back(f.file.filename().string());
  const std::string so = TANDEM_TEST_PLUGIN_SUFFIX;
  EXPECT_EQ(loaded, (std::vector<std::string>{"alpha_states" + so, "beta_states" + so}));
  EXPECT_EQ(failed, (std::vector<std::string>{"broken_empty" + so, "broken_layout" + so, "broken_no_entry" + so,
                                              "broken_nonsense" + so, "broken_throwing" + so, "broken_wrong_abi" + so,
                                              "zeta_duplicate" + so}));
  EXPECT_EQ(registry.names(), (std::vector<std::string>{"TestBeep", "TestChoose", "TestCounter"}));
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_TRUE(contains(report.warnings[0], "missing_dir: plugin search path entry does not exist"));
  EXPECT_FALSE(report.ok());
  const std::string summary = report.summary();
  EXPECT_TRUE(contains(summary, "error: " + plugin("broken_throwing").string() + ": its register function failed"))
      << summary;
  EXPECT_TRUE(contains(summary, "warning: ")) << summary;
  const Value json = report.to_json();
  EXPECT_EQ(json["loaded"].size(), 2u);
  EXPECT_EQ(json["failed"].size(), 7u);
  EXPECT_EQ(json["loaded"][0]["states"], Value({"TestBeep", "TestCounter"}));
}

TEST(Plugin, AFileReachedTwiceIsLoadedOnce) {
  StateRegistry registry;
  const PluginReport report =
      load_plugins(registry, {plugin("alpha_states"), plugin_dir / ".." / "plugins" /
                                                          ("alpha_states" + std::string(TANDEM_TEST_PLUGIN_SUFFIX))});
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_EQ(report.loaded.size(), 1u);
}

TEST(Plugin, DirectoryWithoutPluginsIsAWarning) {
  TempDir dir("empty");
  StateRegistry registry;
  const PluginReport report = load_plugins(registry, {dir.path});
  EXPECT_TRUE(report.ok());
  ASSERT_EQ(report.warnings.size(), 1u);
  EXPECT_TRUE(contains(report.warnings[0], "holds no plugin")) << report.warnings[0];
}

TEST(PluginSearchPath, OptionFirstThenEnvironment) {
  EXPECT_EQ(split_search_path("/a:/b::c:"), (std::vector<fs::path>{"/a", "/b", "c"}));
  EXPECT_TRUE(split_search_path("").empty());
  ::setenv(plugin_path_variable, "/env/one:/env/two", 1);
  EXPECT_EQ(plugin_search_path({"/opt/x"}), (std::vector<fs::path>{"/opt/x", "/env/one", "/env/two"}));
  EXPECT_EQ(plugin_search_path({"/opt/x"}, false), (std::vector<fs::path>{"/opt/x"}));
  ::unsetenv(plugin_path_variable);
  EXPECT_EQ(plugin_search_path({}), (std::vector<fs::path>{}));
}

TEST(PluginSearchPath, EnvironmentVariableFindsPlugins) {
  ::setenv(plugin_path_variable, plugin("alpha_states").c_str(), 1);
  StateRegistry registry;
  const PluginReport report = load_plugins(registry, plugin_search_path({}));
  ::unsetenv(plugin_path_variable);
  EXPECT_TRUE(report.ok()) << report.summary();
  EXPECT_NE(registry.find("TestCounter"), nullptr);
}

TEST(Library, JsonHasEveryFieldTheEditorNeeds) {
  StateRegistry registry;
  ASSERT_TRUE(load_plugins(registry, {plugin("alpha_states"), plugin("beta_states")}).ok());
  const Value library = library_to_json(registry);
  EXPECT_EQ(library["format"], library_format);
  ASSERT_EQ(library["states"].size(), 3u);
  const Value& counter = library["states"][2];
  EXPECT_EQ(counter["name"], "TestCounter");
  EXPECT_EQ(counter["description"], "Counts ticks.");
  EXPECT_EQ(counter["origin"], plugin("alpha_states").string());
  EXPECT_EQ(counter["parameter_dependent"], false);
  EXPECT_EQ(counter["outcomes"], Value({"done"}));
  EXPECT_EQ(counter["input_keys"], Value::array());
  EXPECT_EQ(counter["output_keys"], Value::array({{{"name", "counted"}, {"doc", "ticks counted"}}}));
  EXPECT_EQ(counter["parameters"], Value::array({{{"name", "count"},
                                                  {"type", "integer"},
                                                  {"required", false},
                                                  {"default", 3},
                                                  {"doc", "ticks to count"},
                                                  {"min", 0.0}}}));
  EXPECT_EQ(library["states"][1]["name"], "TestChoose");
  EXPECT_EQ(library["states"][1]["parameter_dependent"], true);
  EXPECT_EQ(library["states"][1]["parameters"][0]["required"], true);
  EXPECT_FALSE(library["states"][1]["parameters"][0].contains("default"));
}

TEST(Library, EnumParametersListTheirOptions) {
  const Value p = parameter_to_json({.name = "severity",
                                     .type = ParamType::enumeration,
                                     .default_value = "info",
                                     .doc = "how loud",
                                     .options = {"info", "warning"}});
  EXPECT_EQ(p["type"], "enum");
  EXPECT_EQ(p["options"], Value({"info", "warning"}));
  EXPECT_FALSE(p.contains("min"));
  const Value n = parameter_to_json({.name = "speed", .type = ParamType::number, .min = 0.0, .max = 2.5});
  EXPECT_EQ(n["max"], 2.5);
  EXPECT_FALSE(n.contains("options"));
}

TEST(Library, InstanceOfBadValuesIsRefused) {
  StateRegistry registry;
  ASSERT_TRUE(load_plugin(registry, plugin("alpha_states")).ok());
  EXPECT_THROW((void)instance_to_json(*registry.at("TestCounter"), {{"count", -1}}), LogicError);
  EXPECT_THROW((void)instance_to_json(*registry.at("TestCounter"), {{"speed", 1}}), LogicError);
  EXPECT_EQ(instance_to_json(*registry.at("TestCounter"), {})["values"]["count"], 3);
}
