#pragma once
// The transport interface: how messages travel between a robot (the Server) and its operators'
// clients, whatever carries them. WebSocket over TCP is the first implementation
// (tandem/link/websocket.hpp); a DDS transport can be added behind the same interface.
//
// Threads: send() and broadcast() may be called from any thread, never block, and never wait on
// the network: they queue the message and return (the robot's tick thread calls them). Callbacks
// run on the transport's own thread, one at a time; they must return quickly and must not destroy
// the transport.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "tandem/link/message.hpp"

namespace tandem::link {

/// One client connection that passed the handshake.
struct SessionInfo {
  SessionId id = 0;
  Role role = Role::observer;
  std::string user;    ///< the name its token has in the tokens file
  std::string client;  ///< the name the client gave in hello
  Encoding encoding = Encoding::msgpack;
  std::string peer;  ///< the remote address, "127.0.0.1:51234"
};

struct ServerCallbacks {
  /// A client passed the handshake; the session has its role from now on.
  std::function<void(const SessionInfo&)> on_open;
  /// A message from an open session. With the server's default options it is a command the
  /// session's role allows, and not a copy of one already delivered (see ServerOptions).
  std::function<void(const SessionInfo&, Message)> on_message;
  /// An open session ended (the client left, the connection broke, the server closed it).
  std::function<void(const SessionInfo&, const std::string& reason)> on_close;
  /// What the server has to say: refused handshakes, refused commands, malformed messages.
  std::function<void(Severity, const std::string&)> on_log;
};

struct ServerStats {
  std::uint64_t sessions_opened = 0;
  std::uint64_t handshakes_refused = 0;
  std::uint64_t commands_refused = 0;     ///< beyond the session's role
  std::uint64_t duplicates_answered = 0;  ///< a copy of an answered command: its feedback sent again
  std::uint64_t duplicates_dropped = 0;   ///< a copy of a command still being applied
  std::uint64_t malformed = 0;
  std::uint64_t overflows = 0;  ///< sessions closed because they did not read what was sent to them
  std::uint64_t messages_received = 0;
  std::uint64_t messages_sent = 0;
};

/// The robot's end: accepts clients, each a session with its own send queue.
class Server {
public:
  Server() = default;
  Server(const Server&) = delete;
  Server& operator=(const Server&) = delete;
  virtual ~Server() = default;

  /// Queues a message for one session; nothing happens when the session is gone.
  virtual void send(SessionId session, Message message) = 0;
  /// Queues a message for every open session.
  virtual void broadcast(Message message) = 0;
  /// Ends a session once what is queued for it has been written; `reason` goes to on_close.
  virtual void close(SessionId session, std::string reason) = 0;
  [[nodiscard]] virtual std::vector<SessionInfo> sessions() const = 0;
  [[nodiscard]] virtual ServerStats stats() const = 0;
  /// Closes every session and stops accepting; no callback runs after it returns.
  virtual void stop() = 0;
};

struct ClientCallbacks {
  /// The robot welcomed this client (after each reconnect too).
  std::function<void(const Welcome&)> on_connected;
  /// The connection ended; the client reconnects unless stopped or refused for good.
  std::function<void(const std::string& reason)> on_disconnected;
  /// The robot refused the handshake. A wrong token or version stops reconnecting.
  std::function<void(const Refusal&)> on_refused;
  /// Every message from the robot but welcome and refusal, feedback included. A feedback that
  /// repeats one this client already saw for its own command is not delivered twice.
  std::function<void(Message)> on_message;
  std::function<void(Severity, const std::string&)> on_log;
};

using FeedbackHandler = std::function<void(const CommandFeedback&)>;

struct ClientStats {
  std::uint64_t connections = 0;  ///< handshakes that ended in a welcome
  std::uint64_t retransmissions = 0;
  std::uint64_t duplicate_feedback = 0;  ///< feedback for own commands seen again and not delivered
  std::uint64_t messages_received = 0;
  std::uint64_t messages_sent = 0;
};

/// The operator's end: one connection to one robot, kept up by reconnecting. Commands are kept
/// until their feedback arrives and sent again after a reconnect or when it is late, so that no
/// command is lost; the robot applies the copies once.
class Client {
public:
  Client() = default;
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;
  virtual ~Client() = default;

  /// Queues a message; returns its command id (assigned by next_command_id() when it was 0), or
  /// 0 for a message that is no command. `on_feedback` runs once, with the command's feedback.
  CommandId send(Message message, FeedbackHandler on_feedback = {}) {
    return do_send(std::move(message), std::move(on_feedback));
  }
  /// A fresh command id, unique for this client and below 2^53.
  [[nodiscard]] virtual CommandId next_command_id() = 0;
  [[nodiscard]] virtual bool connected() const = 0;
  /// The robot's welcome of the current connection, nullopt while not connected.
  [[nodiscard]] virtual std::optional<Welcome> welcome() const = 0;
  /// Commands sent and waiting for their feedback.
  [[nodiscard]] virtual std::size_t outstanding() const = 0;
  [[nodiscard]] virtual ClientStats stats() const = 0;
  /// Starts connecting; the callbacks may run from now on, on the client's own thread. Separate
  /// from construction so that an owner whose callbacks use the client has stored it first.
  virtual void start() = 0;
  /// Closes the connection and stops reconnecting; no callback runs after it returns.
  virtual void stop() = 0;

private:
  virtual CommandId do_send(Message message, FeedbackHandler on_feedback) = 0;
};

}  // namespace tandem::link
