// The WebSocket transport. The only translation unit that includes Boost.Beast: it is heavy to
// compile, and no public header needs it (both endpoints hide it behind a pimpl).
//
// Each endpoint owns one io_context run by one thread; everything that touches a socket, a
// session or a connection runs on it, so none of that state needs a lock. Other threads reach it
// through net::post and a mutex-protected outbox, and never wait for the network.

#include "tandem/link/websocket.hpp"

#include <algorithm>
#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <charconv>
#include <deque>
#include <exception>
#include <map>
#include <mutex>
#include <random>
#include <thread>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

#include "tandem/core/error.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/link/dedup.hpp"

namespace tandem::link {
namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using SteadyTime = std::chrono::steady_clock::time_point;
using Stream = websocket::stream<beast::tcp_stream>;
using WorkGuard = net::executor_work_guard<net::io_context::executor_type>;
using namespace std::chrono_literals;

/// One encoded message waiting to be written; shared by every session that receives it.
struct Frame {
  std::shared_ptr<const std::string> bytes;
  bool binary = true;
};

[[nodiscard]] bool binary_for(Encoding encoding) noexcept {
  return encoding == Encoding::msgpack;
}

[[nodiscard]] std::string text_of(const tcp::endpoint& endpoint) {
  return endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
}

/// Close reasons are at most 123 bytes; cut at a character boundary.
[[nodiscard]] std::string close_text(std::string text) {
  if (text.size() <= 123) return text;
  std::size_t n = 123;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0u) == 0x80u) --n;
  text.resize(n);
  return text;
}

/// Why a read or write ended, in words.
[[nodiscard]] std::string reason_of(const beast::error_code& ec, const Stream& ws, std::string_view peer) {
  if (ec == websocket::error::closed) {
    const auto& why = ws.reason();
    std::string text = std::string(peer) + " closed the connection";
    if (why.reason.size() > 0) text += ": " + std::string(why.reason.data(), why.reason.size());
    return text;
  }
  if (ec == beast::error::timeout) return "nothing heard from " + std::string(peer) + " in time";
  return "the connection to " + std::string(peer) + " broke: " + ec.message();
}

[[nodiscard]] std::string_view bytes_of(const beast::flat_buffer& buffer) noexcept {
  const auto data = buffer.data();
  return {static_cast<const char*>(data.data()), data.size()};
}

[[nodiscard]] websocket::stream_base::timeout timeouts(std::chrono::milliseconds handshake,
                                                       std::chrono::milliseconds idle) {
  websocket::stream_base::timeout t{};
  t.handshake_timeout = handshake;
  t.idle_timeout = idle.count() > 0 ? std::chrono::steady_clock::duration(idle) : websocket::stream_base::none();
  t.keep_alive_pings = idle.count() > 0;
  return t;
}

/// Runs an io_context until it is stopped, logging (not propagating) what a handler throws.
void run_io(net::io_context& ioc, const std::function<void(Severity, const std::string&)>& log) {
  while (true) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      if (log) log(Severity::error, std::string("link io thread: ") + e.what());
    } catch (...) {
      if (log) log(Severity::error, "link io thread: unknown exception");
    }
  }
}

}  // namespace

// =============================================================================================
// Server

class WebSocketServer::Impl {
public:
  class Session;

  Impl(ServerOptions options, ServerCallbacks callbacks);
  ~Impl() { stop(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  void send(SessionId session, Message message, bool all);
  void close(SessionId session, std::string reason);
  void stop();
  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  [[nodiscard]] std::vector<SessionInfo> sessions() const {
    const std::lock_guard lock(info_mutex_);
    std::vector<SessionInfo> out;
    out.reserve(infos_.size());
    for (const auto& [id, info] : infos_) out.push_back(info);
    return out;
  }
  [[nodiscard]] ServerStats stats() const {
    const std::lock_guard lock(stats_mutex_);
    return stats_;
  }

  // Used by sessions, on the io thread.
  template <class F>
  void count(F&& change) {
    const std::lock_guard lock(stats_mutex_);
    change(stats_);
  }
  void log(Severity severity, const std::string& text) const {
    if (!callbacks_.on_log) return;
    try {
      callbacks_.on_log(severity, text);
    } catch (...) {  // NOLINT(bugprone-empty-catch): a throwing logger must not take the link down
    }
  }
  template <class F, class... Args>
  void call(const F& callback, Args&&... args) const {
    if (!callback || stopped_) return;
    try {
      callback(std::forward<Args>(args)...);
    } catch (const std::exception& e) {
      log(Severity::error, std::string("link server callback threw: ") + e.what());
    } catch (...) {
      log(Severity::error, "link server callback threw");
    }
  }
  void opened(const std::shared_ptr<Session>& session);
  void ended(const Session& session, const std::string& reason);
  [[nodiscard]] std::size_t open_sessions() const {
    const std::lock_guard lock(info_mutex_);
    return infos_.size();
  }

  const ServerOptions options_;
  const ServerCallbacks callbacks_;
  Deduplicator dedup_;

private:
  struct Outgoing {
    SessionId to = 0;
    bool all = false;
    Message message;
  };

  void accept();
  void drain();

  // Declared first: destroyed last, after every socket and timer that uses it.
  net::io_context ioc_{1};
  WorkGuard work_{ioc_.get_executor()};
  tcp::acceptor acceptor_{ioc_};
  net::steady_timer accept_retry_{ioc_};
  std::uint16_t port_ = 0;
  SessionId next_id_ = 0;
  std::unordered_map<SessionId, std::shared_ptr<Session>> sessions_;  // io thread only

  std::mutex outbox_mutex_;
  std::vector<Outgoing> outbox_;
  std::atomic<bool> drain_posted_{false};

  mutable std::mutex info_mutex_;
  std::map<SessionId, SessionInfo> infos_;  // the open sessions
  mutable std::mutex stats_mutex_;
  ServerStats stats_;

  std::atomic<bool> stopped_{false};
  std::thread thread_;
};

class WebSocketServer::Impl::Session : public std::enable_shared_from_this<Session> {
public:
  Session(Impl& server, tcp::socket socket, SessionId id)
      : server_(server), ws_(std::move(socket)), hello_timer_(ws_.get_executor()) {
    info_.id = id;
    beast::error_code ec;
    const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    info_.peer = ec ? std::string("unknown peer") : text_of(remote);
    beast::get_lowest_layer(ws_).socket().set_option(tcp::no_delay(true), ec);
  }

  [[nodiscard]] const SessionInfo& info() const noexcept { return info_; }
  [[nodiscard]] bool welcomed() const noexcept { return welcomed_ && !finished_ && !closing_; }

  void start() {
    const auto& o = server_.options_;
    ws_.set_option(timeouts(o.hello_timeout, o.idle_timeout));
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& response) { response.set(beast::http::field::server, "tandem-link"); }));
    ws_.read_message_max(o.max_message_size);
    ws_.auto_fragment(false);
    hello_timer_.expires_after(o.hello_timeout);
    hello_timer_.async_wait([weak = weak_from_this()](const beast::error_code& ec) {
      if (const auto self = weak.lock(); self && !ec) self->on_hello_timeout();
    });
    ws_.async_accept([self = shared_from_this()](const beast::error_code& ec) { self->on_accept(ec); });
  }

  /// Queues an encoded message; a session that lets its queue grow past the limit is closed.
  void deliver(const std::shared_ptr<const std::string>& bytes, bool binary) {
    if (finished_ || closing_) return;
    if (queued_bytes_ + bytes->size() > server_.options_.max_queue_bytes) {
      server_.count([](ServerStats& s) { ++s.overflows; });
      const std::string reason = "send queue overflow: the client does not read what it is sent";
      server_.log(Severity::warning, describe() + ": " + reason + "; closing");
      abort();
      finish(reason);
      return;
    }
    queued_bytes_ += bytes->size();
    queue_.push_back({bytes, binary});
    write_next();
  }

  /// Closes after what is queued has been written.
  void close(std::string reason) {
    if (finished_ || close_reason_) return;
    close_reason_ = std::move(reason);
    close_code_ = websocket::close_code::normal;
    closing_ = true;
    write_next();
  }

  /// Closes the socket at once.
  void abort() {
    beast::error_code ec;
    hello_timer_.cancel();
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).close();
  }

private:
  [[nodiscard]] std::string describe() const {
    if (!welcomed_) return "connection from " + info_.peer;
    return "session " + std::to_string(info_.id) + " (" + info_.user + ", " + std::string(to_string(info_.role)) +
           ", " + info_.peer + ")";
  }

  void on_accept(const beast::error_code& ec) {
    if (ec) {
      server_.log(Severity::info, describe() + ": WebSocket upgrade failed: " + ec.message());
      finish("WebSocket upgrade failed");
      return;
    }
    accepted_ = true;
    read();
  }

  void on_hello_timeout() {
    if (welcomed_ || finished_ || closing_) return;
    const std::string reason =
        "no hello within " + std::to_string(server_.options_.hello_timeout.count()) + " ms of connecting";
    if (!accepted_) {
      server_.count([](ServerStats& s) { ++s.handshakes_refused; });
      server_.log(Severity::warning, "refused " + describe() + ": " + reason + " (no WebSocket upgrade)");
      abort();
      finish(reason);
      return;
    }
    refuse(RefusalCode::timeout, reason, Encoding::json);
  }

  void read() {
    read_pending_ = true;
    ws_.async_read(buffer_,
                   [self = shared_from_this()](const beast::error_code& ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(const beast::error_code& ec) {
    read_pending_ = false;
    if (ec) {
      finish(close_reason_ ? *close_reason_ : reason_of(ec, ws_, "the client"));
      return;
    }
    const Encoding frame = ws_.got_text() ? Encoding::json : Encoding::msgpack;
    if (!closing_) {
      if (!welcomed_) {
        handle_hello(bytes_of(buffer_), frame);
      } else {
        handle(bytes_of(buffer_), frame);
      }
    }
    buffer_.consume(buffer_.size());
    if (!finished_ && !stop_reading_) read();
  }

  void handle_hello(std::string_view bytes, Encoding frame) {
    hello_timer_.cancel();
    const DecodeLimits limits{server_.options_.max_message_size, DecodeLimits{}.max_depth};
    Decoded decoded = decode(bytes, frame, limits);
    // A refusal follows with a close handshake, which does its own reading: the read loop ends here.
    stop_reading_ = true;
    if (!decoded) {
      refuse(RefusalCode::malformed, "the first message is broken: " + decoded.error().message(), frame);
      return;
    }
    const auto* hello = std::get_if<Hello>(&decoded.message());
    if (hello == nullptr) {
      refuse(RefusalCode::not_hello, "the first message must be hello, not " + std::string(name_of(decoded.message())),
             frame);
      return;
    }
    const Encoding wanted = hello->encoding;
    if (hello->version != protocol_version) {
      refuse(RefusalCode::version,
             "protocol version " + std::to_string(hello->version) + " is not spoken here; this robot speaks version " +
                 std::to_string(protocol_version),
             wanted);
      return;
    }
    const auto grant = server_.options_.tokens.authenticate(hello->token);
    if (!grant) {
      refuse(RefusalCode::token, hello->token.empty() ? "no token given" : "unknown token", wanted);
      return;
    }
    if (server_.open_sessions() >= server_.options_.max_sessions) {
      refuse(RefusalCode::busy,
             "this robot accepts at most " + std::to_string(server_.options_.max_sessions) + " sessions", wanted);
      return;
    }
    stop_reading_ = false;
    welcomed_ = true;
    info_.role = grant->role;
    info_.user = grant->name;
    info_.client = hello->client;
    info_.encoding = wanted;
    deliver(std::make_shared<const std::string>(
                encode(Welcome{protocol_version, info_.role, server_.options_.robot, info_.id}, wanted)),
            binary_for(wanted));
    server_.opened(shared_from_this());
    server_.log(Severity::info,
                describe() + ": open, client \"" + info_.client + "\", " + std::string(to_string(info_.encoding)));
    server_.call(server_.callbacks_.on_open, info_);
  }

  void reply(const Message& message) {
    deliver(std::make_shared<const std::string>(encode(message, info_.encoding)), binary_for(info_.encoding));
  }

  void handle(std::string_view bytes, Encoding frame) {
    const DecodeLimits limits{server_.options_.max_message_size, DecodeLimits{}.max_depth};
    Decoded decoded = decode(bytes, frame, limits);
    if (!decoded) {
      server_.count([](ServerStats& s) { ++s.malformed; });
      server_.log(Severity::warning, describe() + ": malformed message: " + decoded.error().message());
      reply(CommandFeedback::refuse(0, FeedbackCode::malformed, "malformed message: " + decoded.error().message()));
      return;
    }
    server_.count([](ServerStats& s) { ++s.messages_received; });
    Message message = std::move(decoded).message();
    const auto id = command_id_of(message);
    if (!id) {
      const Permission permission = authorize(info_.role, message);
      server_.log(Severity::warning, describe() + ": " + permission.reason);
      reply(CommandFeedback::refuse(0, FeedbackCode::unexpected, permission.reason));
      return;
    }
    if (server_.options_.enforce_roles) {
      if (const Permission permission = authorize(info_.role, message); !permission) {
        server_.count([](ServerStats& s) { ++s.commands_refused; });
        server_.log(Severity::info, describe() + ": command " + std::to_string(*id) + " " + permission.reason);
        reply(CommandFeedback::refuse(*id, FeedbackCode::role, permission.reason));
        return;
      }
    }
    if (server_.options_.deduplicate) {
      const auto admission = server_.dedup_.admit(*id);
      if (admission.verdict == Deduplicator::Verdict::pending) {
        server_.count([](ServerStats& s) { ++s.duplicates_dropped; });
        return;
      }
      if (admission.verdict == Deduplicator::Verdict::answered) {
        server_.count([](ServerStats& s) { ++s.duplicates_answered; });
        reply(*admission.feedback);
        return;
      }
    }
    server_.call(server_.callbacks_.on_message, info_, std::move(message));
  }

  void refuse(RefusalCode code, const std::string& reason, Encoding encoding) {
    server_.count([](ServerStats& s) { ++s.handshakes_refused; });
    server_.log(Severity::warning, "refused " + describe() + ": " + reason);
    deliver(std::make_shared<const std::string>(encode(Refusal{code, reason}, encoding)), binary_for(encoding));
    closing_ = true;  // after deliver: nothing else is queued for this session
    close_reason_ = reason;
    write_next();
  }

  void write_next() {
    if (writing_ || finished_) return;
    if (queue_.empty()) {
      if (close_reason_ && !close_sent_ && accepted_) {
        close_sent_ = true;
        closing_ = true;
        if (read_pending_) {
          // Beast 1.74 must not close while a read waits (a close that times out then trips an
          // assertion of its own, boostorg/beast#2264): end the TCP stream after what was
          // written instead; the client sees it end, closes, and the pending read finishes.
          beast::error_code ignored;
          beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_send, ignored);
          return;
        }
        ws_.async_close(websocket::close_reason(close_code_, close_text(*close_reason_)),
                        [self = shared_from_this()](const beast::error_code&) {
                          self->finish(*self->close_reason_);
                          self->abort();
                        });
      }
      return;
    }
    writing_ = true;
    ws_.binary(queue_.front().binary);
    ws_.async_write(net::buffer(*queue_.front().bytes),
                    [self = shared_from_this()](const beast::error_code& ec, std::size_t) { self->on_write(ec); });
  }

  void on_write(const beast::error_code& ec) {
    writing_ = false;
    if (finished_) return;
    if (ec) {
      finish(reason_of(ec, ws_, "the client"));
      return;
    }
    server_.count([](ServerStats& s) { ++s.messages_sent; });
    queued_bytes_ -= queue_.front().bytes->size();
    queue_.pop_front();
    write_next();
  }

  void finish(const std::string& reason) {
    if (finished_) return;
    finished_ = true;
    hello_timer_.cancel();
    // The queue stays: a write in progress still uses its first frame. It goes with the session.
    server_.ended(*this, reason);
  }

  Impl& server_;
  Stream ws_;
  beast::flat_buffer buffer_;
  net::steady_timer hello_timer_;
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  std::optional<std::string> close_reason_;
  websocket::close_code close_code_ = websocket::close_code::policy_error;
  SessionInfo info_;
  bool accepted_ = false;
  bool welcomed_ = false;
  bool writing_ = false;
  bool closing_ = false;  // refused or closing: nothing more is read or queued
  bool close_sent_ = false;
  bool read_pending_ = false;
  bool stop_reading_ = false;  // the handshake failed: no more reads, a close handshake follows
  bool finished_ = false;
};

WebSocketServer::Impl::Impl(ServerOptions options, ServerCallbacks callbacks)
    : options_(std::move(options)), callbacks_(std::move(callbacks)), dedup_(options_.dedup_capacity) {
  beast::error_code ec;
  const auto address = net::ip::make_address(options_.address, ec);
  if (ec) throw Error("link server: \"" + options_.address + "\" is no IP address: " + ec.message());
  const tcp::endpoint endpoint{address, options_.port};
  const auto where = options_.address + ":" + std::to_string(options_.port);
  if (acceptor_.open(endpoint.protocol(), ec); ec)
    throw Error("link server: cannot open " + where + ": " + ec.message());
  if (acceptor_.set_option(net::socket_base::reuse_address(true), ec); ec) {
    throw Error("link server: cannot set options on " + where + ": " + ec.message());
  }
  if (acceptor_.bind(endpoint, ec); ec) throw Error("link server: cannot bind " + where + ": " + ec.message());
  if (acceptor_.listen(net::socket_base::max_listen_connections, ec); ec) {
    throw Error("link server: cannot listen on " + where + ": " + ec.message());
  }
  port_ = acceptor_.local_endpoint().port();
  for (const auto& warning : options_.tokens.warnings()) log(Severity::warning, warning);
  accept();
  thread_ = std::thread([this] { run_io(ioc_, callbacks_.on_log); });
}

void WebSocketServer::Impl::accept() {
  acceptor_.async_accept([this](const beast::error_code& ec, tcp::socket socket) {
    if (stopped_) return;
    if (ec) {
      log(Severity::warning, "link server: accepting failed: " + ec.message() + "; trying again");
      accept_retry_.expires_after(std::chrono::milliseconds(100));
      accept_retry_.async_wait([this](const beast::error_code& e) {
        if (!e) accept();
      });
      return;
    }
    if (sessions_.size() >= 2 * options_.max_sessions + 16) {
      beast::error_code ignored;
      log(Severity::warning, "link server: too many connections at once; dropping a new one");
      socket.close(ignored);
    } else {
      const SessionId id = ++next_id_;
      auto session = std::make_shared<Session>(*this, std::move(socket), id);
      sessions_.emplace(id, session);
      session->start();
    }
    accept();
  });
}

void WebSocketServer::Impl::opened(const std::shared_ptr<Session>& session) {
  {
    const std::lock_guard lock(info_mutex_);
    infos_.emplace(session->info().id, session->info());
  }
  count([](ServerStats& s) { ++s.sessions_opened; });
}

void WebSocketServer::Impl::ended(const Session& session, const std::string& reason) {
  const SessionInfo& info = session.info();  // the session lives on: its own handler holds it
  bool was_open = false;
  {
    const std::lock_guard lock(info_mutex_);
    was_open = infos_.erase(info.id) > 0;
  }
  sessions_.erase(info.id);
  if (was_open) {
    log(Severity::info,
        "session " + std::to_string(info.id) + " (" + info.user + ", " + info.peer + ") closed: " + reason);
    call(callbacks_.on_close, info, reason);
  }
}

void WebSocketServer::Impl::send(SessionId session, Message message, bool all) {
  if (stopped_) return;
  if (options_.deduplicate) {
    if (const auto* feedback = std::get_if<CommandFeedback>(&message); feedback != nullptr && feedback->command != 0) {
      dedup_.complete(*feedback);
    }
  }
  {
    const std::lock_guard lock(outbox_mutex_);
    outbox_.push_back({session, all, std::move(message)});
  }
  if (!drain_posted_.exchange(true)) net::post(ioc_, [this] { drain(); });
}

void WebSocketServer::Impl::drain() {
  drain_posted_ = false;
  std::vector<Outgoing> batch;
  {
    const std::lock_guard lock(outbox_mutex_);
    batch.swap(outbox_);
  }
  std::vector<std::shared_ptr<Session>> targets;
  for (auto& out : batch) {
    targets.clear();
    if (out.all) {
      for (const auto& [id, session] : sessions_) {
        if (session->welcomed()) targets.push_back(session);
      }
    } else if (const auto it = sessions_.find(out.to); it != sessions_.end() && it->second->welcomed()) {
      targets.push_back(it->second);
    }
    std::array<std::shared_ptr<const std::string>, 2> encoded;  // one per encoding, made when needed
    for (const auto& session : targets) {
      const Encoding encoding = session->info().encoding;
      auto& bytes = encoded[static_cast<std::size_t>(encoding)];
      if (!bytes) bytes = std::make_shared<const std::string>(encode(out.message, encoding));
      session->deliver(bytes, binary_for(encoding));
    }
  }
}

void WebSocketServer::Impl::close(SessionId session, std::string reason) {
  if (stopped_) return;
  net::post(ioc_, [this, session, reason = std::move(reason)]() mutable {
    if (const auto it = sessions_.find(session); it != sessions_.end()) {
      const auto keep = it->second;  // alive whatever close() does to the table
      keep->close(std::move(reason));
    }
  });
}

void WebSocketServer::Impl::stop() {
  if (!stopped_.exchange(true)) {
    net::post(ioc_, [this] {
      beast::error_code ignored;
      acceptor_.close(ignored);
      accept_retry_.cancel();
      const auto all = std::move(sessions_);
      sessions_.clear();
      for (const auto& [id, session] : all) session->abort();
      ioc_.stop();
    });
  }
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
  const std::lock_guard lock(info_mutex_);
  infos_.clear();
}

WebSocketServer::WebSocketServer(ServerOptions options, ServerCallbacks callbacks)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(callbacks))) {}
WebSocketServer::~WebSocketServer() = default;
std::uint16_t WebSocketServer::port() const noexcept {
  return impl_->port();
}
void WebSocketServer::send(SessionId session, Message message) {
  impl_->send(session, std::move(message), false);
}
void WebSocketServer::broadcast(Message message) {
  impl_->send(0, std::move(message), true);
}
void WebSocketServer::close(SessionId session, std::string reason) {
  impl_->close(session, std::move(reason));
}
std::vector<SessionInfo> WebSocketServer::sessions() const {
  return impl_->sessions();
}
ServerStats WebSocketServer::stats() const {
  return impl_->stats();
}
void WebSocketServer::stop() {
  impl_->stop();
}

// =============================================================================================
// Client

class WebSocketClient::Impl {
public:
  struct Connection {
    explicit Connection(net::io_context& ioc) : ws(ioc), welcome_timer(ioc) {}
    Stream ws;
    beast::flat_buffer buffer;
    net::steady_timer welcome_timer;
    std::deque<Frame> queue;
    bool writing = false;
    bool welcomed = false;
    bool dead = false;
  };

  Impl(ClientOptions options, ClientCallbacks callbacks);
  ~Impl() { stop(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  CommandId send(Message message, FeedbackHandler on_feedback);
  [[nodiscard]] CommandId next_command_id() noexcept {
    return (id_prefix_ << 32) | (counter_.fetch_add(1, std::memory_order_relaxed) + 1);
  }
  [[nodiscard]] bool connected() const noexcept { return connected_; }
  [[nodiscard]] std::optional<Welcome> welcome() const {
    const std::lock_guard lock(mutex_);
    return welcome_;
  }
  [[nodiscard]] std::size_t outstanding() const noexcept { return outstanding_count_; }
  [[nodiscard]] ClientStats stats() const {
    const std::lock_guard lock(mutex_);
    return stats_;
  }
  void start();
  void stop();

private:
  struct Pending {
    CommandId id = 0;
    Message message;
    FeedbackHandler on_feedback;
    SteadyTime sent{};
    unsigned copies = 0;  // how often it was written
  };
  using ConnectionPtr = std::shared_ptr<Connection>;

  template <class F, class... Args>
  void call(const F& callback, Args&&... args) const {
    if (!callback || stopped_) return;
    try {
      callback(std::forward<Args>(args)...);
    } catch (const std::exception& e) {
      log(Severity::error, std::string("link client callback threw: ") + e.what());
    } catch (...) {
      log(Severity::error, "link client callback threw");
    }
  }
  void log(Severity severity, const std::string& text) const {
    if (!callbacks_.on_log) return;
    try {
      callbacks_.on_log(severity, text);
    } catch (...) {  // NOLINT(bugprone-empty-catch): a throwing logger must not take the link down
    }
  }
  template <class F>
  void count(F&& change) {
    const std::lock_guard lock(mutex_);
    change(stats_);
  }
  [[nodiscard]] std::string peer() const { return options_.host + ":" + std::to_string(options_.port); }

  void connect();
  void on_connected(const ConnectionPtr& c);
  void read(const ConnectionPtr& c);
  void on_message(const ConnectionPtr& c, Message message);
  void on_feedback(const CommandFeedback& feedback);
  void submit(Message message, FeedbackHandler on_feedback);
  void transmit(const ConnectionPtr& c, Pending& pending);
  void write(const ConnectionPtr& c, std::string bytes);
  void write_next(const ConnectionPtr& c);
  void lost(const ConnectionPtr& c, const std::string& reason);
  void retransmit_tick();

  const ClientOptions options_;
  const ClientCallbacks callbacks_;

  net::io_context ioc_{1};
  WorkGuard work_{ioc_.get_executor()};
  tcp::resolver resolver_{ioc_};
  net::steady_timer reconnect_timer_{ioc_};
  net::steady_timer retransmit_timer_{ioc_};
  net::steady_timer stop_timer_{ioc_};
  ConnectionPtr connection_;  // io thread only, like everything below up to the atomics
  std::vector<Pending> outstanding_;
  std::deque<CommandId> answered_;  // own commands whose feedback came, newest last
  std::unordered_set<CommandId> answered_set_;
  std::chrono::milliseconds backoff_;

  std::uint64_t id_prefix_ = 1;
  std::atomic<std::uint32_t> counter_{0};
  std::atomic<std::size_t> outstanding_count_{0};
  std::atomic<bool> connected_{false};
  std::atomic<bool> stopped_{false};
  bool refused_for_good_ = false;

  mutable std::mutex mutex_;
  std::optional<Welcome> welcome_;
  ClientStats stats_;

  std::thread thread_;
};

WebSocketClient::Impl::Impl(ClientOptions options, ClientCallbacks callbacks)
    : options_(std::move(options)), callbacks_(std::move(callbacks)), backoff_(options_.reconnect_min) {
  // 21 random bits above a 32-bit counter: ids from different clients do not meet, and all stay
  // below 2^53.
  std::random_device random;
  id_prefix_ = 1 + (random() % ((1u << 21) - 1));
}

void WebSocketClient::Impl::start() {
  // Called once by the owner; after stop() there is nothing to start.
  if (stopped_ || thread_.joinable()) return;
  net::post(ioc_, [this] {
    connect();
    retransmit_tick();
  });
  thread_ = std::thread([this] { run_io(ioc_, callbacks_.on_log); });
}

void WebSocketClient::Impl::connect() {
  if (stopped_) return;
  auto c = std::make_shared<Connection>(ioc_);
  connection_ = c;
  resolver_.async_resolve(options_.host, std::to_string(options_.port),
                          [this, c](const beast::error_code& ec, const tcp::resolver::results_type& results) {
                            if (c->dead) return;
                            if (ec) {
                              lost(c, "cannot resolve " + options_.host + ": " + ec.message());
                              return;
                            }
                            beast::get_lowest_layer(c->ws).expires_after(options_.connect_timeout);
                            beast::get_lowest_layer(c->ws).async_connect(
                                results, [this, c](const beast::error_code& e, const tcp::endpoint&) {
                                  if (c->dead) return;
                                  if (e) {
                                    lost(c, "cannot connect to " + peer() + ": " + e.message());
                                    return;
                                  }
                                  on_connected(c);
                                });
                          });
}

void WebSocketClient::Impl::on_connected(const ConnectionPtr& c) {
  beast::error_code ignored;
  beast::get_lowest_layer(c->ws).socket().set_option(tcp::no_delay(true), ignored);
  beast::get_lowest_layer(c->ws).expires_never();
  c->ws.set_option(timeouts(options_.connect_timeout, options_.idle_timeout));
  c->ws.set_option(websocket::stream_base::decorator(
      [](websocket::request_type& request) { request.set(beast::http::field::user_agent, "tandem-link"); }));
  c->ws.read_message_max(options_.max_message_size);
  c->ws.auto_fragment(false);
  c->ws.async_handshake(peer(), options_.target, [this, c](const beast::error_code& ec) {
    if (c->dead) return;
    if (ec) {
      lost(c, "WebSocket upgrade with " + peer() + " failed: " + ec.message());
      return;
    }
    write(c, encode(Hello{protocol_version, options_.token, options_.name, options_.encoding}, options_.encoding));
    c->welcome_timer.expires_after(options_.handshake_timeout);
    c->welcome_timer.async_wait([this, c](const beast::error_code& e) {
      if (!e && !c->dead && !c->welcomed) {
        lost(c, "no welcome from " + peer() + " within " + std::to_string(options_.handshake_timeout.count()) + " ms");
      }
    });
    read(c);
  });
}

void WebSocketClient::Impl::read(const ConnectionPtr& c) {
  c->ws.async_read(c->buffer, [this, c](const beast::error_code& ec, std::size_t) {
    if (c->dead) return;
    if (ec) {
      lost(c, reason_of(ec, c->ws, "the robot"));
      return;
    }
    const Encoding frame = c->ws.got_text() ? Encoding::json : Encoding::msgpack;
    const DecodeLimits limits{options_.max_message_size, DecodeLimits{}.max_depth};
    Decoded decoded = decode(bytes_of(c->buffer), frame, limits);
    c->buffer.consume(c->buffer.size());
    if (!decoded) {
      log(Severity::warning, "link client: malformed message from " + peer() + ": " + decoded.error().message());
    } else {
      count([](ClientStats& s) { ++s.messages_received; });
      on_message(c, std::move(decoded).message());
    }
    if (!c->dead) read(c);
  });
}

void WebSocketClient::Impl::on_message(const ConnectionPtr& c, Message message) {
  if (const auto* welcome = std::get_if<Welcome>(&message)) {
    if (c->welcomed) return;
    c->welcomed = true;
    c->welcome_timer.cancel();
    backoff_ = options_.reconnect_min;
    {
      const std::lock_guard lock(mutex_);
      welcome_ = *welcome;
      ++stats_.connections;
    }
    connected_ = true;
    log(Severity::info, "link client: connected to " + peer() + " (robot \"" + welcome->robot + "\", role " +
                            std::string(to_string(welcome->role)) + ", session " + std::to_string(welcome->session) +
                            ")");
    call(callbacks_.on_connected, *welcome);
    for (auto& pending : outstanding_) {
      if (c->dead) break;
      transmit(c, pending);
    }
    return;
  }
  if (const auto* refusal = std::get_if<Refusal>(&message)) {
    log(Severity::warning, "link client: " + peer() + " refused the connection: " + refusal->reason);
    if (is_permanent(refusal->code)) refused_for_good_ = true;
    call(callbacks_.on_refused, *refusal);
    return;
  }
  if (const auto* feedback = std::get_if<CommandFeedback>(&message)) {
    on_feedback(*feedback);
    return;
  }
  call(callbacks_.on_message, std::move(message));
}

void WebSocketClient::Impl::on_feedback(const CommandFeedback& feedback) {
  const auto it = std::find_if(outstanding_.begin(), outstanding_.end(),
                               [&](const Pending& p) { return p.id == feedback.command; });
  if (it == outstanding_.end()) {
    if (answered_set_.contains(feedback.command)) {
      count([](ClientStats& s) { ++s.duplicate_feedback; });
      return;
    }
    call(callbacks_.on_message, Message(feedback));
    return;
  }
  FeedbackHandler handler = std::move(it->on_feedback);
  outstanding_.erase(it);
  outstanding_count_ = outstanding_.size();
  answered_.push_back(feedback.command);
  answered_set_.insert(feedback.command);
  while (answered_.size() > 4096) {
    answered_set_.erase(answered_.front());
    answered_.pop_front();
  }
  call(callbacks_.on_message, Message(feedback));
  call(handler, feedback);
}

CommandId WebSocketClient::Impl::send(Message message, FeedbackHandler on_feedback) {
  auto id = command_id_of(message);
  if (id && *id == 0) {
    id = next_command_id();
    set_command_id(message, *id);
  }
  if (!stopped_) {
    net::post(ioc_, [this, message = std::move(message), handler = std::move(on_feedback)]() mutable {
      submit(std::move(message), std::move(handler));
    });
  }
  return id.value_or(0);
}

void WebSocketClient::Impl::submit(Message message, FeedbackHandler on_feedback) {
  const auto id = command_id_of(message);
  const bool open = connection_ && connection_->welcomed && !connection_->dead;
  if (!id) {  // no command: sent once when connected, never kept
    if (open) {
      write(connection_, encode(message, options_.encoding));
    } else {
      log(Severity::warning, "link client: not connected; \"" + std::string(name_of(message)) + "\" dropped");
    }
    return;
  }
  if (outstanding_.size() >= options_.max_outstanding) {
    const CommandFeedback refused = CommandFeedback::refuse(
        *id, FeedbackCode::busy,
        "not sent: " + std::to_string(outstanding_.size()) + " commands already wait for their feedback");
    log(Severity::warning, "link client: " + refused.reason);
    call(on_feedback, refused);
    return;
  }
  outstanding_.push_back({*id, std::move(message), std::move(on_feedback), {}, 0});
  outstanding_count_ = outstanding_.size();
  if (open) transmit(connection_, outstanding_.back());
}

void WebSocketClient::Impl::transmit(const ConnectionPtr& c, Pending& pending) {
  if (pending.copies > 0) count([](ClientStats& s) { ++s.retransmissions; });
  ++pending.copies;
  pending.sent = std::chrono::steady_clock::now();
  write(c, encode(pending.message, options_.encoding));
}

void WebSocketClient::Impl::write(const ConnectionPtr& c, std::string bytes) {
  c->queue.push_back({std::make_shared<const std::string>(std::move(bytes)), binary_for(options_.encoding)});
  write_next(c);
}

void WebSocketClient::Impl::write_next(const ConnectionPtr& c) {
  if (c->writing || c->queue.empty() || c->dead) return;
  c->writing = true;
  c->ws.binary(c->queue.front().binary);
  c->ws.async_write(net::buffer(*c->queue.front().bytes), [this, c](const beast::error_code& ec, std::size_t) {
    c->writing = false;
    if (c->dead) return;
    if (ec) {
      lost(c, reason_of(ec, c->ws, "the robot"));
      return;
    }
    count([](ClientStats& s) { ++s.messages_sent; });
    c->queue.pop_front();
    write_next(c);
  });
}

void WebSocketClient::Impl::lost(const ConnectionPtr& c, const std::string& reason) {
  if (c->dead) return;
  c->dead = true;
  const bool current = connection_ == c;
  const bool was_connected = c->welcomed;
  c->welcome_timer.cancel();
  beast::get_lowest_layer(c->ws).close();
  if (connection_ == c) connection_.reset();
  connected_ = false;
  {
    const std::lock_guard lock(mutex_);
    welcome_.reset();
  }
  if (was_connected) {
    log(Severity::warning, "link client: disconnected: " + reason);
    call(callbacks_.on_disconnected, reason);
  } else {
    log(Severity::info, "link client: " + reason);
  }
  if (!current || stopped_ || !options_.reconnect || refused_for_good_) return;
  reconnect_timer_.expires_after(backoff_);
  backoff_ = std::min(backoff_ * 2, options_.reconnect_max);
  reconnect_timer_.async_wait([this](const beast::error_code& ec) {
    if (!ec) connect();
  });
}

void WebSocketClient::Impl::retransmit_tick() {
  if (stopped_) return;
  const auto now = std::chrono::steady_clock::now();
  if (connection_ && connection_->welcomed && !connection_->dead) {
    for (auto& pending : outstanding_) {
      // The wait doubles with each copy, up to 8 times retransmit_after: a slow link is not flooded.
      const auto wait = options_.retransmit_after * (1u << std::min(pending.copies, 4u) >> 1);
      if (now - pending.sent >= wait) transmit(connection_, pending);
      if (!connection_) break;
    }
  }
  const auto period = std::max(options_.retransmit_after / 4, std::chrono::milliseconds(5));
  retransmit_timer_.expires_after(period);
  retransmit_timer_.async_wait([this](const beast::error_code& ec) {
    if (!ec) retransmit_tick();
  });
}

void WebSocketClient::Impl::stop() {
  if (!stopped_.exchange(true)) {
    net::post(ioc_, [this] {
      reconnect_timer_.cancel();
      retransmit_timer_.cancel();
      resolver_.cancel();
      const ConnectionPtr c = connection_;
      connection_.reset();
      connected_ = false;
      if (!c || !c->welcomed || c->writing || c->dead) {
        if (c) beast::get_lowest_layer(c->ws).close();
        ioc_.stop();
        return;
      }
      // Say goodbye properly, but do not wait long for the robot's answer.
      c->dead = true;
      c->welcome_timer.cancel();
      // Before the close handshake could time out (see the server's write_next on Beast 1.74).
      stop_timer_.expires_after(std::min<std::chrono::milliseconds>(500ms, options_.connect_timeout / 2));
      stop_timer_.async_wait([this](const beast::error_code&) { ioc_.stop(); });
      c->ws.async_close(websocket::close_code::normal, [this, c](const beast::error_code&) {
        beast::get_lowest_layer(c->ws).close();
        ioc_.stop();
      });
    });
  }
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
  connected_ = false;
}

WebSocketClient::WebSocketClient(ClientOptions options, ClientCallbacks callbacks)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(callbacks))) {}
WebSocketClient::~WebSocketClient() = default;
CommandId WebSocketClient::next_command_id() {
  return impl_->next_command_id();
}
bool WebSocketClient::connected() const {
  return impl_->connected();
}
std::optional<Welcome> WebSocketClient::welcome() const {
  return impl_->welcome();
}
std::size_t WebSocketClient::outstanding() const {
  return impl_->outstanding();
}
ClientStats WebSocketClient::stats() const {
  return impl_->stats();
}
void WebSocketClient::start() {
  impl_->start();
}
void WebSocketClient::stop() {
  impl_->stop();
}
CommandId WebSocketClient::do_send(Message message, FeedbackHandler on_feedback) {
  return impl_->send(std::move(message), std::move(on_feedback));
}

// =============================================================================================

std::optional<WebSocketUrl> parse_websocket_url(std::string_view url) {
  constexpr std::string_view scheme = "ws://";
  if (url.substr(0, scheme.size()) != scheme) return std::nullopt;
  url.remove_prefix(scheme.size());
  WebSocketUrl out;
  const auto slash = url.find('/');
  if (slash != std::string_view::npos) {
    out.target = std::string(url.substr(slash));
    url = url.substr(0, slash);
  }
  std::string_view host = url;
  if (!url.empty() && url.front() == '[') {  // [::1]:port
    const auto close = url.find(']');
    if (close == std::string_view::npos) return std::nullopt;
    host = url.substr(1, close - 1);
    url.remove_prefix(close + 1);
    if (!url.empty() && url.front() != ':') return std::nullopt;
  } else if (const auto colon = url.rfind(':'); colon != std::string_view::npos) {
    host = url.substr(0, colon);
    url.remove_prefix(colon);
  } else {
    url = {};
  }
  if (!url.empty()) {
    url.remove_prefix(1);  // ':'
    unsigned port = 0;
    const auto [end, ec] = std::from_chars(url.data(), url.data() + url.size(), port);
    if (ec != std::errc{} || end != url.data() + url.size() || port == 0 || port > 65535) return std::nullopt;
    out.port = static_cast<std::uint16_t>(port);
  }
  if (host.empty()) return std::nullopt;
  out.host = std::string(host);
  return out;
}

}  // namespace tandem::link
