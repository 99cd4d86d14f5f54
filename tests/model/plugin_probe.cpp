// tandem-plugin-probe [--path ENTRY]... STATE[=OUTCOME]...
// Loads the plugins on the search path (the --path entries, then TANDEM_PLUGIN_PATH) and checks
// that each STATE was registered from a plugin file; with =OUTCOME it also runs the state alone,
// with its default parameters, and checks that it finishes with OUTCOME. Exit 0 when all holds.
// Used by the package test (tests/model/plugin.cmake).
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "tandem/core.hpp"
#include "tandem/model/library.hpp"
#include "tandem/model/plugin.hpp"

using namespace tandem;

namespace {

int fail(const std::string& message) {
  std::fprintf(stderr, "tandem-plugin-probe: %s\n", message.c_str());
  return 1;
}

/// Runs `impl` alone with its default parameters; the root outcome it finishes with, or why not.
std::string run_alone(const std::shared_ptr<const Implementation>& impl) {
  const StateSpec spec = impl->instance_spec(Parameters::resolve(impl->name, impl->spec, {}));
  Options options;
  for (const auto& o : spec.outcomes) options.transitions.emplace_back(o, o);
  StateMachineBuilder builder;
  builder.outcomes(spec.outcomes);
  builder.add("probe", impl, {}, std::move(options));
  Behavior behavior(builder.build(), {.name = "probe"});
  SimulatedClock clock;
  const BehaviorStatus status = run(behavior, clock, std::chrono::seconds(600));
  if (status == BehaviorStatus::finished) return behavior.outcome();
  return "(" + std::string(to_string(status)) + (behavior.failure().empty() ? "" : ": " + behavior.failure()) + ")";
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::filesystem::path> paths;
  std::vector<std::string> checks;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "--path" && i + 1 < argc) {
      paths.emplace_back(argv[++i]);
    } else {
      checks.push_back(arg);
    }
  }
  if (checks.empty()) return fail("usage: tandem-plugin-probe [--path ENTRY]... STATE[=OUTCOME]...");

  StateRegistry registry;
  const model::PluginReport report = model::load_plugins(registry, model::plugin_search_path(paths));
  std::printf("%s", report.summary(true).c_str());
  if (!report.ok()) return fail("some plugins failed to load");
  if (report.loaded.empty()) return fail("no plugin was loaded");

  for (const auto& check : checks) {
    const auto eq = check.find('=');
    const std::string name = check.substr(0, eq);
    const auto impl = registry.find(name);
    if (!impl) return fail("state '" + name + "' is not in the registry");
    bool from_plugin = false;
    for (const auto& p : report.loaded) from_plugin = from_plugin || p.file.string() == impl->origin;
    if (!from_plugin) return fail("state '" + name + "' has origin '" + impl->origin + "', not a loaded plugin");
    std::printf("%s\n", model::implementation_to_json(*impl).dump().c_str());
    if (eq != std::string::npos) {
      const std::string expected = check.substr(eq + 1);
      const std::string got = run_alone(impl);
      if (got != expected) return fail("state '" + name + "' finished with " + got + ", expected " + expected);
      std::printf("%s ran alone and finished with '%s'\n", name.c_str(), got.c_str());
    }
  }
  return 0;
}
