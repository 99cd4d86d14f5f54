#pragma once
// The station's own endpoint for browsers and for `tandem op`: HTTP and WebSocket on one port
// (Boost.Beast, hidden here behind a pimpl; one io thread of its own).
//
// - A request that asks for a WebSocket upgrade, on any path, opens a protocol session: the same
//   handshake as the robot's (docs/protocol.md, section 4: hello with a token of the station's
//   tokens file within the hello timeout, then welcome with the role, or refusal and close), then
//   protocol messages both ways, MessagePack in binary frames and JSON in text frames.
// - Any other request under /api goes to the on_http callback, which answers when it likes (from
//   any thread). Other GET and HEAD requests are served from the UI directory.

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/link/auth.hpp"
#include "tandem/link/transport.hpp"
#include "tandem/ocs/http.hpp"

namespace tandem::ocs {

struct ServerOptions {
  std::string address = "127.0.0.1";  ///< "0.0.0.0" to serve other machines
  std::uint16_t port = 0;             ///< 0: an ephemeral port; see StationServer::port()
  link::TokenStore tokens;            ///< the station's clients; an empty store refuses everybody
  std::filesystem::path ui;           ///< the built browser UI; empty: none
  /// The name welcome gives (the robot's, once the station knows it).
  std::function<std::string()> robot_name;
  std::chrono::milliseconds hello_timeout{5000};
  std::chrono::milliseconds idle_timeout{20000};     ///< WebSocket: pings at half of it
  std::chrono::milliseconds request_timeout{30000};  ///< HTTP: to read a request
  std::size_t max_message_size = std::size_t{64} << 20;
  std::size_t max_body_size = std::size_t{16} << 20;
  std::size_t max_queue_bytes = std::size_t{64} << 20;
  std::size_t max_sessions = 64;
};

struct ServerCallbacks {
  std::function<void(const link::SessionInfo&)> on_open;
  /// Every decoded message of an open session but hello: the station checks roles itself.
  std::function<void(const link::SessionInfo&, link::Message)> on_message;
  std::function<void(const link::SessionInfo&, const std::string& reason)> on_close;
  std::function<void(HttpRequest, Respond)> on_http;
  std::function<void(Severity, const std::string&)> on_log;
};

/// A protocol message on its way to clients: JSON sessions get `json` when given (the message
/// with the station's annotations), else its plain JSON; MessagePack sessions the plain message.
struct Outgoing {
  link::Message message;
  std::optional<Value> json;
};

class StationServer {
public:
  /// Binds and starts serving; throws tandem::Error when the address cannot be bound.
  StationServer(ServerOptions options, ServerCallbacks callbacks);
  StationServer(const StationServer&) = delete;
  StationServer& operator=(const StationServer&) = delete;
  ~StationServer();

  [[nodiscard]] std::uint16_t port() const noexcept;
  /// Queue a message for one session / every open session; never block.
  void send(link::SessionId session, const Outgoing& message);
  void broadcast(const Outgoing& message);
  void close(link::SessionId session, std::string reason);
  [[nodiscard]] std::vector<link::SessionInfo> sessions() const;
  /// Closes everything; no callback runs after it returns.
  void stop();

private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::ocs
