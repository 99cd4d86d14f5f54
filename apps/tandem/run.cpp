// tandem run FILE : runs a behavior in the terminal, the terminal being the operator.

#include <signal.h>

#include <atomic>
#include <filesystem>
#include <iostream>

#include "app.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/model/yaml.hpp"
#include "terminal.hpp"

namespace tandem::app {

namespace {

struct RunArgs {
  std::string file;
  std::vector<std::string> parameters;
  std::vector<std::string> inputs;
  std::vector<std::string> libraries;
  std::string autonomy = "high";
  bool simulated = false;
};

/// Ctrl-C (SIGINT) and SIGTERM preempt the behavior cleanly instead of killing the process.
/// Block the signals before any thread starts, so that every thread inherits the mask and only
/// the waiting thread ever sees them.
class Interrupts {
public:
  Interrupts() : set_(block_stop_signals()) {}
  void forward_to(engine::Executive& executive) {
    thread_ = std::thread([this, &executive] {
      const timespec tick{0, 100'000'000};
      while (!stop_) {
        if (sigtimedwait(&set_, nullptr, &tick) > 0) {
          std::cerr << "\ninterrupted: preempting the behavior\n";
          executive.submit({.id = 0, .action = command::Preempt{}});
        }
      }
    });
  }
  ~Interrupts() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
  }
  Interrupts(const Interrupts&) = delete;
  Interrupts& operator=(const Interrupts&) = delete;

private:
  const sigset_t set_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

int run_behavior(const RunArgs& args, const Shared& shared) {
  const auto level = parse_autonomy(args.autonomy);
  if (!level) {
    std::cerr << "tandem run: --autonomy takes off, low, high or full, not '" << args.autonomy << "'\n";
    return 2;
  }
  model::ParseResult parsed = model::load_document(args.file);
  for (const auto& d : parsed.diagnostics) std::cerr << model::format(d) << "\n";
  if (!parsed.ok()) return 2;

  const auto registry = load_library(shared);
  auto behaviors = std::make_shared<model::BehaviorSet>();
  const auto dir = std::filesystem::path(args.file).parent_path();
  (void)behaviors->load_directory(dir.empty() ? "." : dir);
  for (const auto& d : args.libraries) (void)behaviors->load_directory(d);

  const auto diagnostics = model::check(parsed.document, *registry, behaviors->resolver(), {.warnings = false});
  for (const auto& d : diagnostics) std::cerr << model::format(d) << "\n";
  if (model::has_errors(diagnostics)) {
    std::cerr << args.file << ": not run, fix the errors above first\n";
    return 2;
  }

  model::BuildOptions options;
  for (const auto& p : args.parameters) options.parameters.push_back(parse_assignment(p));
  for (const auto& i : args.inputs) options.inputs.push_back(parse_assignment(i));
  options.autonomy = *level;
  auto document = std::make_shared<model::Document>(std::move(parsed.document));

  Interrupts interrupts;
  SteadyClock steady;
  SimulatedClock simulated;
  Clock& clock = args.simulated ? static_cast<Clock&>(simulated) : static_cast<Clock&>(steady);
  engine::Executive executive(
      clock, {.heartbeat_period = std::chrono::hours(24), .link_loss = {.timeout = std::chrono::hours(24 * 365)}});
  TerminalOperator terminal(executive, stdout);
  executive.add_listener(terminal);
  interrupts.forward_to(executive);
  executive.start(
      [document, registry, behaviors, options] {
        auto behavior = model::build_behavior(*document, *registry, behaviors->resolver(), options);
        return engine::Prepared{std::move(behavior), document->name, 0};
      },
      1);
  terminal.read_input();
  executive.run();

  const auto result = terminal.result();
  if (!result) return 1;
  if (result->status == engine::Status::error) return 2;
  if (result->status != engine::Status::finished) return 1;
  for (const auto& o : document->interface.outcomes) {
    if (o.text == result->detail) return 0;
  }
  return 1;  // preempted
}

}  // namespace

void add_run(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<RunArgs>();
  auto* cmd = app.add_subcommand("run", "Run a behavior in the terminal; the terminal is the operator");
  cmd->add_option("file", args->file, "Behavior document (YAML)")->required();
  cmd->add_option("-p,--parameter", args->parameters, "Behavior parameter NAME=VALUE (repeatable)");
  cmd->add_option("-i,--input", args->inputs, "Input key KEY=VALUE (repeatable)");
  cmd->add_option("--autonomy", args->autonomy, "Initial autonomy level: off, low, high, full (default high)");
  cmd->add_option("--library", args->libraries, "Directory of behavior documents for embedded behaviors");
  cmd->add_flag("--simulated-time", args->simulated, "Run on simulated time (waits take no real time)");
  cmd->footer(
      "When an outcome waits for the operator, press Enter to confirm or type another outcome; input requests are "
      "answered with a value (JSON, or text). Lines starting with ':' are commands (:help). Ctrl-C preempts.");
  cmd->callback([args, &shared] { shared.exit_code = run_behavior(*args, shared); });
}

}  // namespace tandem::app
