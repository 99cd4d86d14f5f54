// The station's HTTP + WebSocket endpoint. With src/ocs/ nothing else includes Boost.Beast: it is
// heavy to compile, and no public header needs it (StationServer hides it behind a pimpl).
//
// One io_context run by one thread; every socket, connection and session is touched on it only.
// Other threads reach it through net::post; an HTTP answer (Respond) may come from any thread,
// even after the server stopped, so it reaches the io thread through a gate the server closes
// before it goes away.

#include "tandem/ocs/server.hpp"

#include <atomic>
#include <boost/asio/executor_work_guard.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>
#include <deque>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>
#include <unordered_map>

#include "tandem/core/error.hpp"
#include "tandem/link/codec.hpp"

namespace tandem::ocs {

namespace {

namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using link::Encoding;
using link::SessionId;
using WorkGuard = net::executor_work_guard<net::io_context::executor_type>;
using Stream = websocket::stream<beast::tcp_stream>;

struct Frame {
  std::shared_ptr<const std::string> bytes;
  bool binary = true;
};

/// A message encoded once per encoding, shared by every session that receives it.
struct Encoded {
  std::shared_ptr<const std::string> json;
  std::shared_ptr<const std::string> msgpack;
};

[[nodiscard]] Encoded encode_both(const Outgoing& out) {
  Encoded e;
  e.json =
      std::make_shared<const std::string>(out.json ? out.json->dump(-1, ' ', false, Value::error_handler_t::replace)
                                                   : link::encode(out.message, Encoding::json));
  e.msgpack = std::make_shared<const std::string>(link::encode(out.message, Encoding::msgpack));
  return e;
}

[[nodiscard]] std::string text_of(const tcp::endpoint& endpoint) {
  return endpoint.address().to_string() + ":" + std::to_string(endpoint.port());
}

[[nodiscard]] std::string close_text(std::string text) {
  if (text.size() <= 123) return text;
  std::size_t n = 123;
  while (n > 0 && (static_cast<unsigned char>(text[n]) & 0xC0u) == 0x80u) --n;
  text.resize(n);
  return text;
}

[[nodiscard]] std::string_view bytes_of(const beast::flat_buffer& buffer) noexcept {
  const auto data = buffer.data();
  return {static_cast<const char*>(data.data()), data.size()};
}

[[nodiscard]] std::optional<std::string> read_file(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream out;
  out << in.rdbuf();
  return std::move(out).str();
}

void run_io(net::io_context& ioc, const std::function<void(Severity, const std::string&)>& log) {
  while (true) {
    try {
      ioc.run();
      return;
    } catch (const std::exception& e) {
      if (log) log(Severity::error, std::string("station io thread: ") + e.what());
    } catch (...) {
      if (log) log(Severity::error, "station io thread: unknown exception");
    }
  }
}

}  // namespace

class StationServer::Impl {
public:
  class Connection;
  class Session;

  /// Lets a Respond reach the io thread for as long as the server runs.
  struct Gate {
    std::mutex mutex;
    net::io_context* ioc = nullptr;
  };

  Impl(ServerOptions options, ServerCallbacks callbacks);
  ~Impl() { stop(); }
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;

  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  void send(SessionId session, const Outgoing& message, bool all);
  void close(SessionId session, std::string reason);
  void stop();
  [[nodiscard]] std::vector<link::SessionInfo> sessions() const {
    const std::lock_guard lock(info_mutex_);
    std::vector<link::SessionInfo> out;
    for (const auto& [id, info] : infos_) out.push_back(info);
    return out;
  }

  // Used by connections and sessions, on the io thread.
  void log(Severity severity, const std::string& text) const {
    if (!callbacks_.on_log) return;
    try {
      callbacks_.on_log(severity, text);
    } catch (...) {  // NOLINT(bugprone-empty-catch): a throwing logger must not take the station down
    }
  }
  template <class F, class... Args>
  void call(const F& callback, Args&&... args) const {
    if (!callback || stopped_) return;
    try {
      callback(std::forward<Args>(args)...);
    } catch (const std::exception& e) {
      log(Severity::error, std::string("station callback threw: ") + e.what());
    } catch (...) {
      log(Severity::error, "station callback threw");
    }
  }
  void upgrade(beast::tcp_stream stream, http::request<http::string_body> request);
  void opened(const Session& session);
  void ended(const Session& session, const std::string& reason);
  void connection_ended(std::uint64_t id) { connections_.erase(id); }
  [[nodiscard]] std::size_t open_sessions() const {
    const std::lock_guard lock(info_mutex_);
    return infos_.size();
  }
  [[nodiscard]] std::string robot_name() const {
    if (options_.robot_name) {
      try {
        return options_.robot_name();
      } catch (...) {  // NOLINT(bugprone-empty-catch): the name is a nicety
      }
    }
    return "station";
  }

  const ServerOptions options_;
  const ServerCallbacks callbacks_;
  std::shared_ptr<Gate> gate_ = std::make_shared<Gate>();

private:
  void accept();

  // Declared first: destroyed last, after every socket and timer that uses it.
  net::io_context ioc_{1};
  WorkGuard work_{ioc_.get_executor()};
  tcp::acceptor acceptor_{ioc_};
  net::steady_timer accept_retry_{ioc_};
  std::uint16_t port_ = 0;
  std::uint64_t next_connection_ = 0;
  SessionId next_session_ = 0;
  std::unordered_map<std::uint64_t, std::shared_ptr<Connection>> connections_;  // io thread only
  std::unordered_map<SessionId, std::shared_ptr<Session>> sessions_;            // io thread only

  mutable std::mutex info_mutex_;
  std::map<SessionId, link::SessionInfo> infos_;  // the open (welcomed) sessions

  std::atomic<bool> stopped_{false};
  std::thread thread_;
};

// ---------------------------------------------------------------------------------------------
// HTTP: one connection, one request at a time.

class StationServer::Impl::Connection : public std::enable_shared_from_this<Connection> {
public:
  Connection(Impl& server, tcp::socket socket, std::uint64_t id)
      : server_(server), stream_(std::move(socket)), id_(id) {
    beast::error_code ec;
    const auto remote = stream_.socket().remote_endpoint(ec);
    peer_ = ec ? std::string("unknown peer") : text_of(remote);
    stream_.socket().set_option(tcp::no_delay(true), ec);
  }

  void start() { read(); }

  void abort() {
    beast::error_code ec;
    stream_.socket().shutdown(tcp::socket::shutdown_both, ec);
    stream_.close();
  }

  /// On the io thread: the answer to the request in progress.
  void write(HttpResponse response) {
    if (done_ || !waiting_) return;
    waiting_ = false;
    auto res =
        std::make_shared<http::response<http::string_body>>(static_cast<http::status>(response.status), version_);
    res->set(http::field::server, "tandem-ocs");
    res->set(http::field::content_type, response.content_type);
    res->set(http::field::cache_control, "no-store");
    res->set("X-Content-Type-Options", "nosniff");
    for (const auto& [k, v] : response.headers) res->set(k, v);
    res->keep_alive(keep_alive_);
    res->body() = std::move(response.body);
    res->prepare_payload();
    if (head_) res->body().clear();  // the length stays: it is the GET's
    stream_.expires_after(server_.options_.request_timeout);
    http::async_write(stream_, *res, [self = shared_from_this(), res](const beast::error_code& ec, std::size_t) {
      self->on_write(ec);
    });
  }

private:
  void read() {
    parser_.emplace();
    parser_->body_limit(server_.options_.max_body_size);
    parser_->header_limit(64 * 1024);
    stream_.expires_after(server_.options_.request_timeout);
    http::async_read(stream_, buffer_, *parser_,
                     [self = shared_from_this()](const beast::error_code& ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(const beast::error_code& ec) {
    if (ec == http::error::body_limit) {
      keep_alive_ = false;
      waiting_ = true;
      write(HttpResponse::error(
          413, "the request body is larger than " + std::to_string(server_.options_.max_body_size) + " bytes"));
      return;
    }
    if (ec) return finish();
    http::request<http::string_body> req = parser_->release();
    if (websocket::is_upgrade(req)) {
      done_ = true;
      stream_.expires_never();
      server_.upgrade(std::move(stream_), std::move(req));
      server_.connection_ended(id_);
      return;
    }
    version_ = req.version();
    keep_alive_ = req.keep_alive();
    head_ = req.method() == http::verb::head;
    waiting_ = true;
    HttpRequest request;
    request.method = std::string(req.method_string());
    request.target = std::string(req.target());
    request.peer = peer_;
    for (const auto& field : req) {
      std::string name(field.name_string());
      for (auto& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      request.headers[name] = std::string(field.value());
    }
    request.body = std::move(req.body());
    auto split = split_target(request.target);
    if (!split) return write(HttpResponse::error(400, "the request's path or query is not properly URL-encoded"));
    request.path = std::move(split->first);
    request.query = std::move(split->second);
    if (request.path == "/api" || request.path.starts_with("/api/")) {
      if (!server_.callbacks_.on_http) return write(HttpResponse::error(404, "no API here"));
      server_.call(server_.callbacks_.on_http, std::move(request), responder());
      return;
    }
    serve_static(request);
  }

  /// The Respond for the request in progress: callable from any thread, once.
  [[nodiscard]] Respond responder() {
    auto once = std::make_shared<std::atomic<bool>>(false);
    return [gate = server_.gate_, weak = weak_from_this(), once](HttpResponse response) {
      if (once->exchange(true)) return;
      const std::lock_guard lock(gate->mutex);
      if (gate->ioc == nullptr) return;
      net::post(*gate->ioc, [weak, response = std::move(response)]() mutable {
        if (const auto self = weak.lock()) self->write(std::move(response));
      });
    };
  }

  void serve_static(const HttpRequest& request) {
    if (request.method != "GET" && request.method != "HEAD") {
      auto r = HttpResponse::error(405, "only GET and HEAD outside /api");
      r.headers.emplace_back("Allow", "GET, HEAD");
      return write(std::move(r));
    }
    if (server_.options_.ui.empty()) {
      return write(HttpResponse::error(404, "this station serves no browser UI (tandem ocs --ui DIR)"));
    }
    auto file = static_file(server_.options_.ui, request.path);
    // A path of the UI's own router (no extension in its last part) gets the app's index.html.
    if (!file) {
      const auto last = request.path.substr(request.path.rfind('/') + 1);
      if (last.find('.') == std::string::npos) file = static_file(server_.options_.ui, "/");
    }
    if (!file) return write(HttpResponse::error(404, "not found: " + request.path));
    auto bytes = read_file(*file);
    if (!bytes) return write(HttpResponse::error(500, "cannot read " + request.path));
    HttpResponse r;
    r.content_type = std::string(content_type_of(*file));
    r.body = std::move(*bytes);
    write(std::move(r));
  }

  void on_write(const beast::error_code& ec) {
    if (ec || !keep_alive_) {
      beast::error_code ignored;
      stream_.socket().shutdown(tcp::socket::shutdown_send, ignored);
      return finish();
    }
    read();
  }

  void finish() {
    if (done_) return;
    done_ = true;
    server_.connection_ended(id_);
  }

  Impl& server_;
  beast::tcp_stream stream_;
  beast::flat_buffer buffer_;
  std::optional<http::request_parser<http::string_body>> parser_;
  std::uint64_t id_;
  std::string peer_;
  unsigned version_ = 11;
  bool keep_alive_ = true;
  bool head_ = false;
  bool waiting_ = false;  // a request waits for its answer
  bool done_ = false;
};

// ---------------------------------------------------------------------------------------------
// WebSocket: the protocol's handshake, then messages both ways.

class StationServer::Impl::Session : public std::enable_shared_from_this<Session> {
public:
  Session(Impl& server, beast::tcp_stream stream, SessionId id, http::request<http::string_body> request)
      : server_(server), ws_(std::move(stream)), request_(std::move(request)), hello_timer_(ws_.get_executor()) {
    info_.id = id;
    beast::error_code ec;
    const auto remote = beast::get_lowest_layer(ws_).socket().remote_endpoint(ec);
    info_.peer = ec ? std::string("unknown peer") : text_of(remote);
  }

  [[nodiscard]] const link::SessionInfo& info() const noexcept { return info_; }
  [[nodiscard]] bool welcomed() const noexcept { return welcomed_ && !finished_ && !closing_; }

  void start() {
    const auto& o = server_.options_;
    websocket::stream_base::timeout t{};
    t.handshake_timeout = o.hello_timeout;
    t.idle_timeout = o.idle_timeout.count() > 0 ? std::chrono::steady_clock::duration(o.idle_timeout)
                                                : websocket::stream_base::none();
    t.keep_alive_pings = o.idle_timeout.count() > 0;
    ws_.set_option(t);
    ws_.set_option(websocket::stream_base::decorator(
        [](websocket::response_type& response) { response.set(http::field::server, "tandem-ocs"); }));
    ws_.read_message_max(o.max_message_size);
    ws_.auto_fragment(false);
    hello_timer_.expires_after(o.hello_timeout);
    hello_timer_.async_wait([weak = weak_from_this()](const beast::error_code& ec) {
      if (const auto self = weak.lock(); self && !ec) self->on_hello_timeout();
    });
    ws_.async_accept(request_, [self = shared_from_this()](const beast::error_code& ec) { self->on_accept(ec); });
  }

  void deliver(const std::shared_ptr<const std::string>& bytes, bool binary) {
    if (finished_ || closing_) return;
    if (queued_bytes_ + bytes->size() > server_.options_.max_queue_bytes) {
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

  void deliver(const Encoded& encoded) {
    const bool json = info_.encoding == Encoding::json;
    deliver(json ? encoded.json : encoded.msgpack, !json);
  }

  void close(std::string reason) {
    if (finished_ || close_reason_) return;
    close_reason_ = std::move(reason);
    close_code_ = websocket::close_code::normal;
    closing_ = true;
    write_next();
  }

  void abort() {
    beast::error_code ec;
    hello_timer_.cancel();
    beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
    beast::get_lowest_layer(ws_).close();
  }

private:
  [[nodiscard]] std::string describe() const {
    if (!welcomed_) return "connection from " + info_.peer;
    return "client session " + std::to_string(info_.id) + " (" + info_.user + ", " +
           std::string(link::to_string(info_.role)) + ", " + info_.peer + ")";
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
      server_.log(Severity::warning, "refused " + describe() + ": " + reason);
      abort();
      finish(reason);
      return;
    }
    refuse(link::RefusalCode::timeout, reason, Encoding::json);
  }

  void read() {
    ws_.async_read(buffer_,
                   [self = shared_from_this()](const beast::error_code& ec, std::size_t) { self->on_read(ec); });
  }

  void on_read(const beast::error_code& ec) {
    if (ec) {
      if (ec == websocket::error::closed) {
        finish("the client closed the connection");
      } else if (ec == beast::error::timeout) {
        finish("nothing heard from the client in time");
      } else {
        finish("the connection broke: " + ec.message());
      }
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
    if (!finished_) read();
  }

  void handle_hello(std::string_view bytes, Encoding frame) {
    hello_timer_.cancel();
    const link::DecodeLimits limits{server_.options_.max_message_size, link::DecodeLimits{}.max_depth};
    link::Decoded decoded = link::decode(bytes, frame, limits);
    if (!decoded) {
      return refuse(link::RefusalCode::malformed, "the first message is broken: " + decoded.error().message(), frame);
    }
    const auto* hello = std::get_if<link::Hello>(&decoded.message());
    if (hello == nullptr) {
      return refuse(link::RefusalCode::not_hello,
                    "the first message must be hello, not " + std::string(link::name_of(decoded.message())), frame);
    }
    const Encoding wanted = hello->encoding;
    if (hello->version != link::protocol_version) {
      return refuse(link::RefusalCode::version,
                    "protocol version " + std::to_string(hello->version) +
                        " is not spoken here; this station speaks version " + std::to_string(link::protocol_version),
                    wanted);
    }
    const auto grant = server_.options_.tokens.authenticate(hello->token);
    if (!grant)
      return refuse(link::RefusalCode::token, hello->token.empty() ? "no token given" : "unknown token", wanted);
    if (server_.open_sessions() >= server_.options_.max_sessions) {
      return refuse(link::RefusalCode::busy,
                    "this station accepts at most " + std::to_string(server_.options_.max_sessions) + " sessions",
                    wanted);
    }
    welcomed_ = true;
    info_.role = grant->role;
    info_.user = grant->name.empty() ? std::string(link::to_string(grant->role)) : grant->name;
    info_.client = hello->client;
    info_.encoding = wanted;
    deliver(std::make_shared<const std::string>(link::encode(
                link::Welcome{link::protocol_version, info_.role, server_.robot_name(), info_.id}, wanted)),
            wanted == Encoding::msgpack);
    server_.opened(*this);
    server_.log(Severity::info,
                describe() + ": open, client \"" + info_.client + "\", " + std::string(link::to_string(wanted)));
    server_.call(server_.callbacks_.on_open, info_);
  }

  void reply(const link::Message& message) {
    deliver(std::make_shared<const std::string>(link::encode(message, info_.encoding)),
            info_.encoding == Encoding::msgpack);
  }

  void handle(std::string_view bytes, Encoding frame) {
    const link::DecodeLimits limits{server_.options_.max_message_size, link::DecodeLimits{}.max_depth};
    link::Decoded decoded = link::decode(bytes, frame, limits);
    if (!decoded) {
      server_.log(Severity::warning, describe() + ": malformed message: " + decoded.error().message());
      return reply(link::CommandFeedback::refuse(0, link::FeedbackCode::malformed,
                                                 "malformed message: " + decoded.error().message()));
    }
    link::Message message = std::move(decoded).message();
    if (!link::command_id_of(message)) {
      const link::Permission permission = link::authorize(info_.role, message);
      return reply(link::CommandFeedback::refuse(0, link::FeedbackCode::unexpected, permission.reason));
    }
    server_.call(server_.callbacks_.on_message, info_, std::move(message));
  }

  void refuse(link::RefusalCode code, const std::string& reason, Encoding encoding) {
    server_.log(Severity::warning, "refused " + describe() + ": " + reason);
    deliver(std::make_shared<const std::string>(link::encode(link::Refusal{code, reason}, encoding)),
            encoding == Encoding::msgpack);
    closing_ = true;
    close_reason_ = reason;
    write_next();
  }

  void write_next() {
    if (writing_ || finished_) return;
    if (queue_.empty()) {
      if (close_reason_ && !close_sent_ && accepted_) {
        close_sent_ = true;
        closing_ = true;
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
    if (ec) return finish("the connection broke: " + ec.message());
    queued_bytes_ -= queue_.front().bytes->size();
    queue_.pop_front();
    write_next();
  }

  void finish(const std::string& reason) {
    if (finished_) return;
    finished_ = true;
    hello_timer_.cancel();
    server_.ended(*this, reason);
  }

  Impl& server_;
  Stream ws_;
  http::request<http::string_body> request_;
  beast::flat_buffer buffer_;
  net::steady_timer hello_timer_;
  std::deque<Frame> queue_;
  std::size_t queued_bytes_ = 0;
  std::optional<std::string> close_reason_;
  websocket::close_code close_code_ = websocket::close_code::policy_error;
  link::SessionInfo info_;
  bool accepted_ = false;
  bool welcomed_ = false;
  bool writing_ = false;
  bool closing_ = false;
  bool close_sent_ = false;
  bool finished_ = false;
};

// ---------------------------------------------------------------------------------------------

StationServer::Impl::Impl(ServerOptions options, ServerCallbacks callbacks)
    : options_(std::move(options)), callbacks_(std::move(callbacks)) {
  beast::error_code ec;
  const auto address = net::ip::make_address(options_.address, ec);
  if (ec) throw Error("station: \"" + options_.address + "\" is no IP address: " + ec.message());
  const tcp::endpoint endpoint{address, options_.port};
  const auto where = options_.address + ":" + std::to_string(options_.port);
  if (acceptor_.open(endpoint.protocol(), ec); ec) throw Error("station: cannot open " + where + ": " + ec.message());
  if (acceptor_.set_option(net::socket_base::reuse_address(true), ec); ec) {
    throw Error("station: cannot set options on " + where + ": " + ec.message());
  }
  if (acceptor_.bind(endpoint, ec); ec) throw Error("station: cannot bind " + where + ": " + ec.message());
  if (acceptor_.listen(net::socket_base::max_listen_connections, ec); ec) {
    throw Error("station: cannot listen on " + where + ": " + ec.message());
  }
  port_ = acceptor_.local_endpoint().port();
  gate_->ioc = &ioc_;
  for (const auto& warning : options_.tokens.warnings()) log(Severity::warning, warning);
  accept();
  thread_ = std::thread([this] { run_io(ioc_, callbacks_.on_log); });
}

void StationServer::Impl::accept() {
  acceptor_.async_accept([this](const beast::error_code& ec, tcp::socket socket) {
    if (stopped_) return;
    if (ec) {
      log(Severity::warning, "station: accepting failed: " + ec.message() + "; trying again");
      accept_retry_.expires_after(std::chrono::milliseconds(100));
      accept_retry_.async_wait([this](const beast::error_code& e) {
        if (!e) accept();
      });
      return;
    }
    if (connections_.size() + sessions_.size() >= 4 * options_.max_sessions + 64) {
      beast::error_code ignored;
      log(Severity::warning, "station: too many connections at once; dropping a new one");
      socket.close(ignored);
    } else {
      const std::uint64_t id = ++next_connection_;
      auto connection = std::make_shared<Connection>(*this, std::move(socket), id);
      connections_.emplace(id, connection);
      connection->start();
    }
    accept();
  });
}

void StationServer::Impl::upgrade(beast::tcp_stream stream, http::request<http::string_body> request) {
  const SessionId id = ++next_session_;
  auto session = std::make_shared<Session>(*this, std::move(stream), id, std::move(request));
  sessions_.emplace(id, session);
  session->start();
}

void StationServer::Impl::opened(const Session& session) {
  const std::lock_guard lock(info_mutex_);
  infos_.emplace(session.info().id, session.info());
}

void StationServer::Impl::ended(const Session& session, const std::string& reason) {
  const link::SessionInfo info = session.info();
  bool was_open = false;
  {
    const std::lock_guard lock(info_mutex_);
    was_open = infos_.erase(info.id) > 0;
  }
  sessions_.erase(info.id);  // the session lives on while its own handler runs
  if (was_open) {
    log(Severity::info,
        "client session " + std::to_string(info.id) + " (" + info.user + ", " + info.peer + ") closed: " + reason);
    call(callbacks_.on_close, info, reason);
  }
}

void StationServer::Impl::send(SessionId session, const Outgoing& message, bool all) {
  if (stopped_) return;
  net::post(ioc_, [this, session, all, encoded = encode_both(message)] {
    if (all) {
      std::vector<std::shared_ptr<Session>> targets;
      for (const auto& [id, s] : sessions_) {
        if (s->welcomed()) targets.push_back(s);
      }
      for (const auto& s : targets) s->deliver(encoded);
    } else if (const auto it = sessions_.find(session); it != sessions_.end() && it->second->welcomed()) {
      const auto keep = it->second;
      keep->deliver(encoded);
    }
  });
}

void StationServer::Impl::close(SessionId session, std::string reason) {
  if (stopped_) return;
  net::post(ioc_, [this, session, reason = std::move(reason)]() mutable {
    if (const auto it = sessions_.find(session); it != sessions_.end()) {
      const auto keep = it->second;
      keep->close(std::move(reason));
    }
  });
}

void StationServer::Impl::stop() {
  if (!stopped_.exchange(true)) {
    {
      const std::lock_guard lock(gate_->mutex);
      gate_->ioc = nullptr;
    }
    net::post(ioc_, [this] {
      beast::error_code ignored;
      acceptor_.close(ignored);
      accept_retry_.cancel();
      const auto sessions = std::move(sessions_);
      sessions_.clear();
      for (const auto& [id, s] : sessions) s->abort();
      const auto connections = std::move(connections_);
      connections_.clear();
      for (const auto& [id, c] : connections) c->abort();
      ioc_.stop();
    });
  }
  if (thread_.joinable() && thread_.get_id() != std::this_thread::get_id()) thread_.join();
  const std::lock_guard lock(info_mutex_);
  infos_.clear();
}

StationServer::StationServer(ServerOptions options, ServerCallbacks callbacks)
    : impl_(std::make_unique<Impl>(std::move(options), std::move(callbacks))) {}
StationServer::~StationServer() = default;
std::uint16_t StationServer::port() const noexcept {
  return impl_->port();
}
void StationServer::send(SessionId session, const Outgoing& message) {
  impl_->send(session, message, false);
}
void StationServer::broadcast(const Outgoing& message) {
  impl_->send(0, message, true);
}
void StationServer::close(SessionId session, std::string reason) {
  impl_->close(session, std::move(reason));
}
std::vector<link::SessionInfo> StationServer::sessions() const {
  return impl_->sessions();
}
void StationServer::stop() {
  impl_->stop();
}

}  // namespace tandem::ocs
