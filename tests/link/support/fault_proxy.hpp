#pragma once
// Test support: a TCP proxy on loopback that makes a link unreliable on purpose. It understands
// WebSocket framing, so it can lose, delay and reorder whole messages (frames) and still leave a
// valid stream, and it can cut connections. Every decision comes from a random generator seeded
// per connection and direction, so a given seed makes the same decisions for the same frames.
//
// Header-only and built on plain Boost.Asio; include it from one test file only (it is heavy).

#include <array>
#include <atomic>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/post.hpp>
#include <boost/asio/steady_timer.hpp>
#include <boost/asio/write.hpp>
#include <chrono>
#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <thread>

namespace tandem::link::testing {

struct FaultPlan {
  std::uint64_t seed = 1;
  double drop = 0;     ///< probability that a data frame is lost
  double reorder = 0;  ///< probability that a data frame is held back and sent after the next one
  double delay = 0;    ///< probability that a data frame (and what follows it) waits up to max_delay
  std::chrono::milliseconds max_delay{0};
  double cut = 0;  ///< probability that the connection is cut at a data frame
  /// The first data frames of each direction of each connection pass untouched (hello, welcome).
  int spare = 1;
};

enum class FaultAction : std::uint8_t { forward, drop, reorder, delay, cut };

/// The decisions for one direction of one connection, reproducible from the seed.
class FaultDice {
public:
  FaultDice(const FaultPlan& plan, std::uint64_t connection, int direction)
      : plan_(plan), random_(plan.seed * 0x9e3779b97f4a7c15ull + connection * 2 + static_cast<unsigned>(direction)) {}

  struct Decision {
    FaultAction action = FaultAction::forward;
    std::chrono::milliseconds delay{0};
  };

  [[nodiscard]] Decision next() {
    // Draw everything every time, so that one probability does not shift the others' draws.
    const double cut = uniform_(random_), drop = uniform_(random_), reorder = uniform_(random_),
                 delay = uniform_(random_), length = uniform_(random_);
    if (frames_++ < plan_.spare) return {};
    if (cut < plan_.cut) return {FaultAction::cut, {}};
    if (drop < plan_.drop) return {FaultAction::drop, {}};
    if (reorder < plan_.reorder) return {FaultAction::reorder, {}};
    if (delay < plan_.delay) {
      return {FaultAction::delay,
              std::chrono::milliseconds(static_cast<long>(length * static_cast<double>(plan_.max_delay.count())))};
    }
    return {};
  }

private:
  FaultPlan plan_;
  std::mt19937_64 random_;
  std::uniform_real_distribution<double> uniform_{0.0, 1.0};
  int frames_ = 0;
};

struct FaultCounts {
  int connections = 0;
  int forwarded = 0;
  int dropped = 0;
  int reordered = 0;
  int delayed = 0;
  int cuts = 0;
};

class FaultProxy {
public:
  /// Listens on an ephemeral port of 127.0.0.1 and forwards to 127.0.0.1:target.
  FaultProxy(std::uint16_t target, FaultPlan plan) : plan_(plan), target_(target) {
    namespace net = boost::asio;
    acceptor_.open(net::ip::tcp::v4());
    acceptor_.set_option(net::socket_base::reuse_address(true));
    acceptor_.bind({net::ip::address_v4::loopback(), 0});
    acceptor_.listen();
    port_ = acceptor_.local_endpoint().port();
    accept();
    thread_ = std::thread([this] { ioc_.run(); });
  }
  ~FaultProxy() {
    boost::asio::post(ioc_, [this] {
      boost::system::error_code ignored;
      acceptor_.close(ignored);
      ioc_.stop();
    });
    thread_.join();
  }
  FaultProxy(const FaultProxy&) = delete;
  FaultProxy& operator=(const FaultProxy&) = delete;

  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  [[nodiscard]] FaultCounts counts() const { return {connections_, forwarded_, dropped_, reordered_, delayed_, cuts_}; }
  /// Changes the plan for connections accepted from now on (calm() : no faults at all).
  void set_plan(const FaultPlan& plan) {
    boost::asio::post(ioc_, [this, plan] { plan_ = plan; });
  }
  void calm() { set_plan(FaultPlan{}); }

private:
  using tcp = boost::asio::ip::tcp;
  using error_code = boost::system::error_code;

  class Pipe;

  /// One direction of a connection: reads from `from`, parses frames, decides, writes to `to`.
  struct Direction {
    Direction(boost::asio::io_context& ioc, tcp::socket& from, tcp::socket& to, FaultDice dice)
        : from(from), to(to), dice(dice), write_timer(ioc), hold_timer(ioc) {}
    tcp::socket& from;
    tcp::socket& to;
    FaultDice dice;
    std::array<char, 16384> chunk{};
    std::string pending;  // bytes read and not yet framed
    bool http_done = false;
    struct Out {
      std::string bytes;
      std::chrono::steady_clock::time_point due;
    };
    std::deque<Out> out;
    bool writing = false;
    std::optional<std::string> held;  // a frame waiting to be sent after the next one
    boost::asio::steady_timer write_timer;
    boost::asio::steady_timer hold_timer;
  };

  class Pipe : public std::enable_shared_from_this<Pipe> {
  public:
    Pipe(FaultProxy& proxy, tcp::socket client, std::uint64_t index)
        : proxy_(proxy),
          client_(std::move(client)),
          server_(proxy.ioc_),
          up_(proxy.ioc_, client_, server_, FaultDice(proxy.plan_, index, 0)),
          down_(proxy.ioc_, server_, client_, FaultDice(proxy.plan_, index, 1)) {}

    void start() {
      server_.async_connect({boost::asio::ip::address_v4::loopback(), proxy_.target_},
                            [self = shared_from_this()](const error_code& ec) {
                              if (ec) {
                                self->shut();
                                return;
                              }
                              const tcp::no_delay nodelay(true);
                              error_code ignored;
                              self->client_.set_option(nodelay, ignored);
                              self->server_.set_option(nodelay, ignored);
                              self->read(self->up_);
                              self->read(self->down_);
                            });
    }

  private:
    void read(Direction& d) {
      d.from.async_read_some(boost::asio::buffer(d.chunk),
                             [self = shared_from_this(), &d](const error_code& ec, std::size_t n) {
                               if (ec || self->dead_) {
                                 self->shut();
                                 return;
                               }
                               d.pending.append(d.chunk.data(), n);
                               self->frames(d);
                               if (!self->dead_) self->read(d);
                             });
    }

    void frames(Direction& d) {
      if (!d.http_done) {
        const auto end = d.pending.find("\r\n\r\n");
        if (end == std::string::npos) return;
        queue(d, d.pending.substr(0, end + 4), {});
        d.pending.erase(0, end + 4);
        d.http_done = true;
      }
      while (!dead_) {
        const auto size = frame_size(d.pending);
        if (!size) return;
        std::string frame = d.pending.substr(0, *size);
        d.pending.erase(0, *size);
        const auto b0 = static_cast<unsigned char>(frame[0]);
        const unsigned opcode = b0 & 0x0fu;
        const bool data = (b0 & 0x80u) != 0 && (opcode == 1 || opcode == 2);
        if (!data) {  // control frames and fragments pass untouched
          queue(d, std::move(frame), {});
          continue;
        }
        decide(d, std::move(frame));
      }
    }

    void decide(Direction& d, std::string frame) {
      const auto decision = d.dice.next();
      switch (decision.action) {
        case FaultAction::cut:
          ++proxy_.cuts_;
          shut();
          return;
        case FaultAction::drop: ++proxy_.dropped_; return;
        case FaultAction::reorder:
          if (!d.held) {
            ++proxy_.reordered_;
            d.held = std::move(frame);
            d.hold_timer.expires_after(std::chrono::milliseconds(30));  // no next frame: send it anyway
            d.hold_timer.async_wait([self = shared_from_this(), &d](const error_code& ec) {
              if (!ec && d.held && !self->dead_) {
                auto held = std::move(*d.held);
                d.held.reset();
                self->queue(d, std::move(held), {});
              }
            });
            return;
          }
          break;
        case FaultAction::delay: ++proxy_.delayed_; break;
        case FaultAction::forward: break;
      }
      ++proxy_.forwarded_;
      queue(d, std::move(frame), decision.delay);
      if (d.held) {  // the held frame goes after this one
        d.hold_timer.cancel();
        auto held = std::move(*d.held);
        d.held.reset();
        queue(d, std::move(held), {});
      }
    }

    void queue(Direction& d, std::string bytes, std::chrono::milliseconds delay) {
      d.out.push_back({std::move(bytes), std::chrono::steady_clock::now() + delay});
      write(d);
    }

    void write(Direction& d) {
      if (d.writing || d.out.empty() || dead_) return;
      d.writing = true;
      d.write_timer.expires_at(d.out.front().due);
      d.write_timer.async_wait([self = shared_from_this(), &d](const error_code&) {
        if (self->dead_) return;
        boost::asio::async_write(d.to, boost::asio::buffer(d.out.front().bytes),
                                 [self, &d](const error_code& ec, std::size_t) {
                                   d.writing = false;
                                   if (ec || self->dead_) {
                                     self->shut();
                                     return;
                                   }
                                   d.out.pop_front();
                                   self->write(d);
                                 });
      });
    }

    /// The size of the first complete frame in `bytes`, nullopt while it is incomplete.
    static std::optional<std::size_t> frame_size(const std::string& bytes) {
      if (bytes.size() < 2) return std::nullopt;
      const auto b1 = static_cast<unsigned char>(bytes[1]);
      std::size_t header = 2;
      std::uint64_t length = b1 & 0x7fu;
      if (length == 126) {
        if (bytes.size() < 4) return std::nullopt;
        length = (static_cast<unsigned char>(bytes[2]) << 8) | static_cast<unsigned char>(bytes[3]);
        header = 4;
      } else if (length == 127) {
        if (bytes.size() < 10) return std::nullopt;
        length = 0;
        for (int i = 0; i < 8; ++i) length = (length << 8) | static_cast<unsigned char>(bytes[2 + i]);
        header = 10;
      }
      if ((b1 & 0x80u) != 0) header += 4;  // the mask of client frames
      if (bytes.size() < header + length) return std::nullopt;
      return header + length;
    }

    void shut() {
      if (dead_) return;
      dead_ = true;
      error_code ignored;
      client_.shutdown(tcp::socket::shutdown_both, ignored);
      server_.shutdown(tcp::socket::shutdown_both, ignored);
      client_.close(ignored);
      server_.close(ignored);
      up_.write_timer.cancel();
      up_.hold_timer.cancel();
      down_.write_timer.cancel();
      down_.hold_timer.cancel();
    }

    FaultProxy& proxy_;
    tcp::socket client_;
    tcp::socket server_;
    Direction up_;
    Direction down_;
    bool dead_ = false;
  };

  void accept() {
    acceptor_.async_accept([this](const error_code& ec, tcp::socket socket) {
      if (ec) return;
      ++connections_;
      std::make_shared<Pipe>(*this, std::move(socket), next_index_++)->start();
      accept();
    });
  }

  FaultPlan plan_;
  std::uint16_t target_;
  std::uint16_t port_ = 0;
  std::uint64_t next_index_ = 0;
  std::atomic<int> connections_{0}, forwarded_{0}, dropped_{0}, reordered_{0}, delayed_{0}, cuts_{0};
  boost::asio::io_context ioc_{1};
  tcp::acceptor acceptor_{ioc_};
  std::thread thread_;
};

}  // namespace tandem::link::testing
