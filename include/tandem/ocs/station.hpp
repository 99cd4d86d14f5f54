#pragma once
// The operator station (paper, Sections III.A and V; docs/ocs.md): between the robot and the
// people who work with it.
//
// - It is a client of the robot's link (an onboard: address and token), and keeps a mirror of
//   what runs there (ocs::Mirror): it knows the structure of the running version (it sent it, it
//   has it in its library, or it asks once), follows the compact events, and resynchronises by
//   itself when the heartbeat's checksum disagrees twice in a row. It attaches whenever the link
//   comes up, so a station restarted mid-mission shows the right active states at once, and it
//   notices and reports a robot that restarted.
// - It serves several clients at once on one port (ocs::StationServer): browsers and `tandem op`
//   speak the robot's protocol on its WebSocket endpoint, authenticated with the station's own
//   tokens and roles, and all see the same events (in JSON with paths and outcome names added);
//   the HTTP API adds the behavior library (read, write with conflict detection, check, format),
//   the state library's metadata, and starts and switches from the library.
// - No client ever does more than its role allows, whatever the station's own role on the robot.

#include <chrono>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/link/websocket.hpp"
#include "tandem/ocs/server.hpp"

namespace tandem::ocs {

struct StationOptions {
  /// The station's name, in its hello to the robot and in its logs.
  std::string name = "ocs";
  /// How to reach the robot; nullopt: no robot (the library can still be edited and checked).
  std::optional<link::ClientOptions> robot;
  /// The station's own endpoint: address, port, the clients' tokens, the UI directory.
  ServerOptions server;
  /// The behavior library: a directory of documents (created when missing).
  std::filesystem::path library;
  /// The documents deployed with the robot (the onboard's --library), when the station has a copy:
  /// a start from the library then sends only a JSON Patch against the robot's version. Without
  /// them the whole document is sent. Either way the robot verifies the hash.
  std::vector<std::filesystem::path> robot_library;
  /// Behavior plugins (compiled behaviors) deployed with the robot (the onboard's
  /// --behavior-path), when the station has a copy: listed beside the documents with their models
  /// (the editor opens them as models), their manual-section states join the state library, and a
  /// start of one sends only its name and its model's hash. Kept loaded while the station runs.
  std::vector<std::filesystem::path> behavior_path;
  /// Heartbeats in a row whose checksum disagrees before the mirror resynchronises.
  int resync_after = 2;
  /// How long an HTTP request waits for the robot's feedback (start, switch, command).
  std::chrono::milliseconds command_timeout{30000};
  /// Where the station's own messages go; stderr when empty.
  std::function<void(Severity, const std::string&)> log;
  /// Test hook: a message from the robot for which this returns true is dropped, as if lost on the
  /// link, before the mirror and the clients see it. Runs on the link's thread.
  std::function<bool(const link::Message&)> drop_from_robot;
};

class Station {
public:
  /// Starts serving and connecting; throws tandem::Error when the port cannot be bound or the
  /// library directory cannot be made.
  Station(std::shared_ptr<const StateRegistry> registry, StationOptions options);
  Station(const Station&) = delete;
  Station& operator=(const Station&) = delete;
  ~Station();

  /// The port clients connect to (the ephemeral one when options.server.port was 0).
  [[nodiscard]] std::uint16_t port() const noexcept;
  /// GET /api/status: the link to the robot, the clients, the mirror in short.
  [[nodiscard]] Value status() const;
  /// GET /api/mirror: what the station believes runs on the robot.
  [[nodiscard]] Value mirror() const;
  /// Whether the link to the robot is up (welcomed).
  [[nodiscard]] bool connected() const;
  /// Whether the mirror has attached since the link came up, and agrees with the last heartbeat.
  [[nodiscard]] bool in_sync() const;
  /// Disconnects from the robot and closes every client; returns when no callback runs any more.
  void stop();

  class Impl;

private:
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::ocs
