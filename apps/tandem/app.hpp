#pragma once
// The `tandem` command: one program, one sub-command per job. Each sub-command lives in its own
// file and registers itself with add_<name>(); they share the options below.

#include <CLI/CLI.hpp>

#include <csignal>

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/core/value.hpp"

namespace tandem::app {

/// Options every sub-command that needs the state library understands.
struct Shared {
  std::vector<std::string> plugin_paths;  ///< --plugin-path, then TANDEM_PLUGIN_PATH
  int exit_code = 0;
};

/// The state library: the generic states plus every plugin found on the search path. Plugins that
/// fail to load are reported on stderr and skipped.
[[nodiscard]] std::shared_ptr<StateRegistry> load_library(const Shared& shared, bool quiet = false);

/// "NAME=VALUE" -> (NAME, VALUE): VALUE is read as JSON (so 3, true, [1, 2] and {"x": 1} are typed)
/// and taken as text when it is not JSON (cp1 -> "cp1"). Throws CLI::ValidationError without '='.
[[nodiscard]] std::pair<std::string, Value> parse_assignment(const std::string& text);

/// SIGINT and SIGTERM, blocked in the calling thread. Called before any thread starts, so that every
/// thread inherits the mask and the signals reach only the one that waits for them (sigwait).
[[nodiscard]] sigset_t block_stop_signals();

void add_check(CLI::App& app, Shared& shared);
void add_states(CLI::App& app, Shared& shared);
void add_run(CLI::App& app, Shared& shared);
void add_fmt(CLI::App& app, Shared& shared);
void add_onboard(CLI::App& app, Shared& shared);
void add_op(CLI::App& app, Shared& shared);
void add_ocs(CLI::App& app, Shared& shared);
void add_codegen(CLI::App& app, Shared& shared);
void add_test_command(CLI::App& app, Shared& shared);
void add_demo(CLI::App& app, Shared& shared);

}  // namespace tandem::app
