#pragma once
// The WebSocket transport (Boost.Beast): a server for the robot and a client for operators.
// Each endpoint runs one io thread of its own. MessagePack travels in binary frames, JSON in
// text frames; a client chooses its encoding in hello and may send either kind of frame.
//
// Handshake: the first message must be hello, with this protocol version and a known token,
// within hello_timeout of the TCP connection; otherwise the server sends a refusal, logs it
// (never the token) and closes the connection. Then the server sends welcome with the role.

#include <chrono>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "tandem/link/auth.hpp"
#include "tandem/link/transport.hpp"

namespace tandem::link {

struct ServerOptions {
  std::string address = "127.0.0.1";              ///< "0.0.0.0" to accept clients from other machines
  std::uint16_t port = 0;                         ///< 0: an ephemeral port; see WebSocketServer::port()
  std::string robot = "robot";                    ///< the name welcome gives
  TokenStore tokens;                              ///< an empty store refuses everybody
  std::chrono::milliseconds hello_timeout{5000};  ///< from the TCP connection to hello
  /// A session from which nothing is heard for this long is closed; pings are sent at half of it.
  std::chrono::milliseconds idle_timeout{20000};
  std::size_t max_message_size = std::size_t{64} << 20;
  /// A session whose unsent messages exceed this many bytes is closed (it does not read).
  std::size_t max_queue_bytes = std::size_t{64} << 20;
  std::size_t max_sessions = 64;
  /// Refuse commands beyond the session's role with feedback, and never deliver them.
  bool enforce_roles = true;
  /// Deliver each command id once; answer copies with the remembered feedback. The feedback is
  /// remembered as it is sent (send or broadcast of a CommandFeedback).
  bool deduplicate = true;
  std::size_t dedup_capacity = 4096;
};

class WebSocketServer final : public Server {
public:
  /// Binds and starts accepting at once; throws tandem::Error when the address cannot be bound.
  WebSocketServer(ServerOptions options, ServerCallbacks callbacks);
  ~WebSocketServer() override;

  /// The port it listens on (the ephemeral one when options.port was 0).
  [[nodiscard]] std::uint16_t port() const noexcept;

  void send(SessionId session, Message message) override;
  void broadcast(Message message) override;
  void close(SessionId session, std::string reason) override;
  [[nodiscard]] std::vector<SessionInfo> sessions() const override;
  [[nodiscard]] ServerStats stats() const override;
  void stop() override;

private:
  class Impl;
  std::unique_ptr<Impl> impl_;
};

struct ClientOptions {
  std::string host = "127.0.0.1";
  std::uint16_t port = 0;
  std::string target = "/";  ///< the HTTP path of the WebSocket upgrade
  std::string token;         ///< from load_client_token() or client_token_from_environment()
  std::string name = "tandem";
  Encoding encoding = Encoding::msgpack;
  std::chrono::milliseconds connect_timeout{5000};    ///< TCP and WebSocket upgrade
  std::chrono::milliseconds handshake_timeout{5000};  ///< from hello to welcome
  std::chrono::milliseconds idle_timeout{20000};      ///< as ServerOptions::idle_timeout
  /// A command whose feedback has not come after this long is sent again; the wait doubles with
  /// each copy, up to 8 times this. After a reconnect, every command still waiting is sent at once.
  std::chrono::milliseconds retransmit_after{2000};
  std::chrono::milliseconds reconnect_min{100};  ///< the first delay; it doubles up to reconnect_max
  std::chrono::milliseconds reconnect_max{5000};
  bool reconnect = true;
  std::size_t max_message_size = std::size_t{64} << 20;
  std::size_t max_outstanding = 10000;  ///< more commands waiting for feedback are refused locally
};

/// "ws://host:port/path" (port 80 when left out); nullopt for anything else.
struct WebSocketUrl {
  std::string host;
  std::uint16_t port = 80;
  std::string target = "/";
};
[[nodiscard]] std::optional<WebSocketUrl> parse_websocket_url(std::string_view url);

class WebSocketClient final : public Client {
public:
  /// Does nothing on the network yet: start() connects; progress is reported through the callbacks.
  WebSocketClient(ClientOptions options, ClientCallbacks callbacks);
  ~WebSocketClient() override;

  [[nodiscard]] CommandId next_command_id() override;
  [[nodiscard]] bool connected() const override;
  [[nodiscard]] std::optional<Welcome> welcome() const override;
  [[nodiscard]] std::size_t outstanding() const override;
  [[nodiscard]] ClientStats stats() const override;
  void start() override;
  void stop() override;

private:
  CommandId do_send(Message message, FeedbackHandler on_feedback) override;

  class Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace tandem::link
