// What every sub-command shares: the state library, NAME=VALUE arguments, the stop signals.

#include <pthread.h>

#include <filesystem>
#include <iostream>

#include "app.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/states/generic.hpp"

namespace tandem::app {

std::shared_ptr<StateRegistry> load_library(const Shared& shared, bool quiet) {
  auto registry = std::make_shared<StateRegistry>();
  states::register_generic_states(*registry);
  const std::vector<std::filesystem::path> options(shared.plugin_paths.begin(), shared.plugin_paths.end());
  const model::PluginReport report = model::load_plugins(*registry, model::plugin_search_path(options));
  // A plugin that fails is reported and skipped: the others and the built-in states still work.
  if (!quiet || !report.ok()) {
    const std::string summary = report.summary(false);
    if (!summary.empty()) std::cerr << summary << (summary.back() == '\n' ? "" : "\n");
  }
  return registry;
}

std::pair<std::string, Value> parse_assignment(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw CLI::ValidationError("'" + text + "'", "expected NAME=VALUE");
  }
  const std::string name = text.substr(0, eq);
  const std::string value = text.substr(eq + 1);
  Value typed = Value::parse(value, nullptr, false);
  return {name, typed.is_discarded() ? Value(value) : typed};
}

sigset_t block_stop_signals() {
  sigset_t set;
  sigemptyset(&set);
  sigaddset(&set, SIGINT);
  sigaddset(&set, SIGTERM);
  pthread_sigmask(SIG_BLOCK, &set, nullptr);
  return set;
}

}  // namespace tandem::app
