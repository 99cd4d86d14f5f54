// tandem ocs : the operator station. Connects to an onboard, mirrors what it runs, keeps the
// behavior library, and serves browsers and `tandem op` on one port (docs/ocs.md).

#include <signal.h>

#include <cstdio>
#include <fstream>
#include <iostream>

#include "app.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/link/auth.hpp"
#include "tandem/ocs/station.hpp"

namespace tandem::app {

namespace {

/// The variable that holds the station's client tokens when no --tokens file is given.
constexpr const char* station_tokens_variable = "TANDEM_OCS_TOKENS";

struct OcsArgs {
  std::string connect;
  std::string token_file;
  std::string address = "127.0.0.1";
  int port = 7460;
  std::string port_file;
  std::string tokens;
  std::string library;
  std::vector<std::string> robot_libraries;
  std::vector<std::string> behavior_paths;
  std::string ui;
  std::string name = "ocs";
  int resync_after = 2;
};

int run_ocs(const OcsArgs& args, const Shared& shared) {
  ocs::StationOptions options;
  options.name = args.name;
  options.resync_after = args.resync_after;
  options.library = args.library;
  for (const auto& l : args.robot_libraries) options.robot_library.emplace_back(l);
  options.behavior_path = codegen::behavior_search_path(
      std::vector<std::filesystem::path>(args.behavior_paths.begin(), args.behavior_paths.end()));
  options.server.address = args.address;
  options.server.port = static_cast<std::uint16_t>(args.port);
  options.server.ui = args.ui;
  try {
    if (!args.tokens.empty()) {
      options.server.tokens = link::TokenStore::load(args.tokens);
    } else if (auto env = link::TokenStore::from_environment(station_tokens_variable)) {
      options.server.tokens = std::move(*env);
    } else {
      std::cerr << "tandem ocs: no client tokens: give --tokens FILE or set " << station_tokens_variable
                << " (lines of 'TOKEN ROLE [NAME]'); without tokens no client could connect\n";
      return 2;
    }
    if (!args.connect.empty()) {
      const auto url = link::parse_websocket_url(args.connect);
      if (!url) {
        std::cerr << "tandem ocs: '" << args.connect << "' is not a WebSocket address (ws://HOST:PORT/PATH)\n";
        return 2;
      }
      link::ClientOptions robot;
      robot.host = url->host;
      robot.port = url->port;
      robot.target = url->target;
      if (!args.token_file.empty()) {
        robot.token = link::load_client_token(args.token_file);
      } else if (auto t = link::client_token_from_environment()) {
        robot.token = *t;
      } else {
        std::cerr << "tandem ocs: no token for the robot: give --token-file FILE or set " << link::token_variable
                  << "\n";
        return 2;
      }
      options.robot = std::move(robot);
    }
  } catch (const std::exception& e) {
    std::cerr << "tandem ocs: " << e.what() << "\n";
    return 2;
  }
  for (const auto& w : options.server.tokens.warnings()) std::cerr << "[warning] " << w << "\n";

  // SIGINT and SIGTERM stop the station; blocked before any thread starts so that they reach sigwait.
  const sigset_t set = block_stop_signals();

  const auto registry = load_library(shared);
  const std::string robot = args.connect.empty() ? std::string("no robot") : "robot " + args.connect;
  std::unique_ptr<ocs::Station> station;
  try {
    station = std::make_unique<ocs::Station>(registry, std::move(options));
  } catch (const std::exception& e) {
    std::cerr << "tandem ocs: " << e.what() << "\n";
    return 2;
  }
  std::cout << "tandem ocs '" << args.name << "': library " << args.library << ", " << registry->size()
            << " state implementation(s), " << robot << "; serving http://" << args.address << ":" << station->port()
            << "/ (WebSocket on any path)" << std::endl;
  if (!args.port_file.empty()) {
    // Written whole, then renamed: a reader never sees half a number.
    const std::string temporary = args.port_file + ".tmp";
    std::ofstream(temporary) << station->port() << "\n";
    std::rename(temporary.c_str(), args.port_file.c_str());
  }
  int sig = 0;
  sigwait(&set, &sig);
  std::cerr << "tandem ocs: stopping\n";
  station->stop();
  station.reset();
  return 0;
}

}  // namespace

void add_ocs(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<OcsArgs>();
  auto* cmd = app.add_subcommand("ocs", "Run the operator station: mirror, behavior library, HTTP + WebSocket API");
  cmd->add_option("--connect", args->connect, "The robot's onboard, ws://HOST:PORT/ (none: edit behaviors only)");
  cmd->add_option("--token-file", args->token_file, "File holding the station's token on the robot; else TANDEM_TOKEN")
      ->check(CLI::ExistingFile);
  cmd->add_option("--address", args->address, "Address to serve on (0.0.0.0 for other machines)");
  cmd->add_option("--port", args->port, "Port to serve on (0: any free port)")->check(CLI::Range(0, 65535));
  cmd->add_option("--port-file", args->port_file, "Write the port served on to this file");
  cmd->add_option("--tokens", args->tokens,
                  "File of the station's client tokens ('TOKEN ROLE [NAME]' per line); else TANDEM_OCS_TOKENS")
      ->check(CLI::ExistingFile);
  cmd->add_option("--library", args->library, "Directory of behavior documents (created when missing)")->required();
  cmd->add_option("--robot-library", args->robot_libraries,
                  "A copy of the documents deployed with the robot: starts then send patches against them");
  cmd->add_option("--behavior-path", args->behavior_paths,
                  "The robot's behavior plugins (compiled behaviors), file or directory; also TANDEM_BEHAVIOR_PATH");
  cmd->add_option("--ui", args->ui, "Directory of the built browser UI to serve (e.g. ui/dist)");
  cmd->add_option("--name", args->name, "The station's name, in its hello to the robot and in logs");
  cmd->add_option("--resync-after", args->resync_after,
                  "Heartbeats in a row with a wrong checksum before the mirror resynchronises")
      ->check(CLI::Range(1, 100));
  cmd->callback([args, &shared] { shared.exit_code = run_ocs(*args, shared); });
}

}  // namespace tandem::app
