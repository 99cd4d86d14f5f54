// tandem onboard : the robot's end. Runs the executive and serves the operator link.

#include <signal.h>

#include <cstdlib>
#include <fstream>
#include <iostream>

#include "app.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/core/scaled_clock.hpp"
#include "tandem/link/auth.hpp"
#include "tandem/onboard/onboard.hpp"

namespace tandem::app {

namespace {

struct OnboardArgs {
  std::string address = "127.0.0.1";
  int port = 7450;
  std::string robot = "robot";
  std::vector<std::string> libraries;
  std::vector<std::string> behavior_paths;
  std::string tokens;
  std::string port_file;
  double link_timeout = 10;
  std::string on_link_loss = "keep";
  bool simulated = false;
  double time_scale = 0;
};

int run_onboard(const OnboardArgs& args, const Shared& shared) {
  link::TokenStore tokens;
  try {
    if (!args.tokens.empty()) {
      tokens = link::TokenStore::load(args.tokens);
    } else if (auto env = link::TokenStore::from_environment()) {
      tokens = std::move(*env);
    } else {
      std::cerr << "tandem onboard: no tokens: give --tokens FILE or set " << link::tokens_variable
                << " (lines of 'TOKEN ROLE [NAME]'); without tokens nobody could connect\n";
      return 2;
    }
  } catch (const std::exception& e) {
    std::cerr << "tandem onboard: " << e.what() << "\n";
    return 2;
  }
  for (const auto& w : tokens.warnings()) std::cerr << "[warning] " << w << "\n";

  onboard::Options options;
  options.server.address = args.address;
  options.server.port = static_cast<std::uint16_t>(args.port);
  options.server.robot = args.robot;
  options.server.tokens = std::move(tokens);
  for (const auto& l : args.libraries) options.library.emplace_back(l);
  options.behavior_path = codegen::behavior_search_path(
      std::vector<std::filesystem::path>(args.behavior_paths.begin(), args.behavior_paths.end()));
  options.engine.link_loss.timeout = std::chrono::milliseconds(static_cast<long>(args.link_timeout * 1000));
  if (args.on_link_loss != "keep") {
    const auto level = parse_autonomy(args.on_link_loss);
    if (!level) {
      std::cerr << "tandem onboard: --on-link-loss takes keep, off, low, high or full\n";
      return 2;
    }
    options.engine.link_loss.drop_to = level;
  }

  // SIGINT and SIGTERM stop the onboard cleanly: the running behavior is preempted first.
  const sigset_t set = block_stop_signals();

  SteadyClock steady;
  SimulatedClock simulated;
  ScaledClock scaled(args.time_scale);
  Clock& clock = args.simulated        ? static_cast<Clock&>(simulated)
                 : args.time_scale > 0 ? static_cast<Clock&>(scaled)
                                       : static_cast<Clock&>(steady);
  const auto registry = load_library(shared);
  std::unique_ptr<onboard::Onboard> robot;
  try {
    robot = std::make_unique<onboard::Onboard>(clock, registry, std::move(options));
  } catch (const std::exception& e) {
    std::cerr << "tandem onboard: " << e.what() << "\n";
    return 2;
  }
  std::cout << "tandem onboard '" << args.robot << "': " << robot->library().size() << " behavior(s) in the library, "
            << registry->size() << " state implementation(s); listening on ws://" << args.address << ":"
            << robot->port() << "/" << std::endl;
  if (!args.port_file.empty()) {
    std::ofstream(args.port_file) << robot->port() << "\n";
  }
  std::thread signals([&] {
    int sig = 0;
    sigwait(&set, &sig);
    std::cerr << "tandem onboard: stopping\n";
    // In this order on the tick thread: the preempt is queued, the loop told to end, and the tick
    // of that same iteration preempts the behavior before the loop returns.
    robot->executive().submit({.id = 0, .action = command::Preempt{}});
    robot->executive().post([&robot](const Behavior*) { robot->stop(); });
  });
  robot->run();
  // Wake the signal thread if the loop ended for another reason.
  pthread_kill(signals.native_handle(), SIGTERM);
  signals.join();
  robot.reset();
  return 0;
}

}  // namespace

void add_onboard(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<OnboardArgs>();
  auto* cmd = app.add_subcommand("onboard", "Run the robot's executive and serve the operator link");
  cmd->add_option("--address", args->address, "Address to listen on (0.0.0.0 for other machines)");
  cmd->add_option("--port", args->port, "Port to listen on (0: any free port)")->check(CLI::Range(0, 65535));
  cmd->add_option("--robot", args->robot, "The robot's name, as operators see it");
  cmd->add_option("--library", args->libraries, "Directory of behavior documents deployed with the robot");
  cmd->add_option("--behavior-path", args->behavior_paths,
                  "Behavior plugin (compiled behaviors) or directory of them; also TANDEM_BEHAVIOR_PATH");
  cmd->add_option("--tokens", args->tokens,
                  "File of operator tokens ('TOKEN ROLE [NAME]' per line); else the TANDEM_TOKENS variable")
      ->check(CLI::ExistingFile);
  cmd->add_option("--port-file", args->port_file, "Write the port listened on to this file");
  cmd->add_option("--link-timeout", args->link_timeout, "Seconds without any operator before the link-loss policy");
  cmd->add_option("--on-link-loss", args->on_link_loss, "keep the autonomy level, or drop to off, low or high");
  auto* simulated =
      cmd->add_flag("--simulated-time", args->simulated, "Run on simulated time (for simulations and tests)");
  cmd->add_option("--time-scale", args->time_scale,
                  "Run the behaviors' clock this many times faster than real time (simulations, demos)")
      ->check(CLI::PositiveNumber)
      ->excludes(simulated);
  cmd->callback([args, &shared] { shared.exit_code = run_onboard(*args, shared); });
}

}  // namespace tandem::app
