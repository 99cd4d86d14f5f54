#pragma once
// Test support: a minimal, blocking WebSocket client over a plain POSIX socket, for the tests that
// must misbehave on purpose (stay silent, send garbage, send the same command twice, never read)
// or look at raw frames (their opcode, the close code). Not a general client: no fragmentation.

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace tandem::link::testing {

enum class Opcode : std::uint8_t { text = 1, binary = 2, close = 8, ping = 9, pong = 10 };

struct RawFrame {
  Opcode opcode = Opcode::binary;
  std::string payload;
  /// The status code of a close frame (1008: policy violation), 0 for other frames.
  [[nodiscard]] int close_code() const {
    if (opcode != Opcode::close || payload.size() < 2) return 0;
    return (static_cast<unsigned char>(payload[0]) << 8) | static_cast<unsigned char>(payload[1]);
  }
};

class RawWebSocket {
public:
  /// Connects to 127.0.0.1:port and performs the WebSocket upgrade; see upgraded().
  explicit RawWebSocket(std::uint16_t port, bool upgrade = true) {
    fd_ = ::socket(AF_INET, SOCK_STREAM, 0);
    if (fd_ < 0) return;
    sockaddr_in address{};
    address.sin_family = AF_INET;
    address.sin_port = htons(port);
    address.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    if (::connect(fd_, reinterpret_cast<const sockaddr*>(&address), sizeof address) != 0) {
      close_socket();
      return;
    }
    const int one = 1;
    ::setsockopt(fd_, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    if (upgrade) upgraded_ = do_upgrade(port);
  }
  ~RawWebSocket() { close_socket(); }
  RawWebSocket(const RawWebSocket&) = delete;
  RawWebSocket& operator=(const RawWebSocket&) = delete;

  [[nodiscard]] bool connected() const noexcept { return fd_ >= 0; }
  [[nodiscard]] bool upgraded() const noexcept { return upgraded_; }

  /// Sends one masked frame; false when the connection is gone.
  bool send(Opcode opcode, std::string_view payload) {
    std::string frame;
    frame += static_cast<char>(0x80u | static_cast<unsigned>(opcode));
    const std::size_t n = payload.size();
    if (n < 126) {
      frame += static_cast<char>(0x80u | n);
    } else if (n < 65536) {
      frame += static_cast<char>(0x80u | 126u);
      frame += static_cast<char>((n >> 8) & 0xffu);
      frame += static_cast<char>(n & 0xffu);
    } else {
      frame += static_cast<char>(0x80u | 127u);
      for (int shift = 56; shift >= 0; shift -= 8) frame += static_cast<char>((n >> shift) & 0xffu);
    }
    const unsigned char mask[4] = {0x37, 0xfa, 0x21, 0x3d};
    for (const unsigned char m : mask) frame += static_cast<char>(m);
    for (std::size_t i = 0; i < n; ++i)
      frame += static_cast<char>(static_cast<unsigned char>(payload[i]) ^ mask[i % 4]);
    return write_all(frame);
  }
  bool send_binary(std::string_view payload) { return send(Opcode::binary, payload); }
  bool send_text(std::string_view payload) { return send(Opcode::text, payload); }

  /// The next data or close frame, nullopt when nothing came within `timeout` or the connection
  /// ended. Like any client, it answers pings, and answers a close frame with one.
  [[nodiscard]] std::optional<RawFrame> receive(std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (true) {
      if (auto frame = parse()) {
        if (frame->opcode == Opcode::ping) {
          send(Opcode::pong, frame->payload);
          continue;
        }
        if (frame->opcode == Opcode::pong) continue;
        if (frame->opcode == Opcode::close) send(Opcode::close, frame->payload.substr(0, 2));
        return frame;
      }
      if (!fill(deadline)) return std::nullopt;
    }
  }

  /// Whether the peer closed the TCP connection within `timeout` (frames on the way are skipped).
  [[nodiscard]] bool wait_closed(std::chrono::milliseconds timeout = std::chrono::seconds(20)) {
    const auto deadline = std::chrono::steady_clock::now() + timeout;
    while (!eof_) {
      if (receive(std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()))) {
        continue;
      }
      if (!eof_) return false;
    }
    return true;
  }

private:
  bool do_upgrade(std::uint16_t port) {
    const std::string request = "GET / HTTP/1.1\r\nHost: 127.0.0.1:" + std::to_string(port) +
                                "\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
                                "Sec-WebSocket-Key: dGhlIHNhbXBsZSBub25jZQ==\r\nSec-WebSocket-Version: 13\r\n\r\n";
    if (!write_all(request)) return false;
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
    while (buffer_.find("\r\n\r\n") == std::string::npos) {
      if (!fill(deadline)) return false;
    }
    const auto end = buffer_.find("\r\n\r\n") + 4;
    const bool switching = buffer_.rfind("HTTP/1.1 101", 0) == 0;
    buffer_.erase(0, end);
    return switching;
  }

  std::optional<RawFrame> parse() {
    if (buffer_.size() < 2) return std::nullopt;
    const auto b0 = static_cast<unsigned char>(buffer_[0]);
    const auto b1 = static_cast<unsigned char>(buffer_[1]);
    std::size_t header = 2;
    std::uint64_t length = b1 & 0x7fu;
    if (length == 126) {
      if (buffer_.size() < 4) return std::nullopt;
      length = (static_cast<unsigned char>(buffer_[2]) << 8) | static_cast<unsigned char>(buffer_[3]);
      header = 4;
    } else if (length == 127) {
      if (buffer_.size() < 10) return std::nullopt;
      length = 0;
      for (int i = 0; i < 8; ++i) length = (length << 8) | static_cast<unsigned char>(buffer_[2 + i]);
      header = 10;
    }
    if ((b1 & 0x80u) != 0) header += 4;  // servers do not mask, but accept it
    if (buffer_.size() < header + length) return std::nullopt;
    RawFrame frame{static_cast<Opcode>(b0 & 0x0fu), buffer_.substr(header, length)};
    buffer_.erase(0, header + length);
    return frame;
  }

  bool fill(std::chrono::steady_clock::time_point deadline) {
    if (fd_ < 0 || eof_) return false;
    const auto left =
        std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) return false;
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, static_cast<int>(left.count())) <= 0) return false;
    char chunk[65536];
    const auto n = ::recv(fd_, chunk, sizeof chunk, 0);
    if (n <= 0) {
      eof_ = true;
      return false;
    }
    buffer_.append(chunk, static_cast<std::size_t>(n));
    return true;
  }

  bool write_all(std::string_view bytes) {
    while (!bytes.empty() && fd_ >= 0) {
      const auto n = ::send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL);
      if (n <= 0) return false;
      bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return fd_ >= 0;
  }

  void close_socket() {
    if (fd_ >= 0) ::close(fd_);
    fd_ = -1;
  }

  int fd_ = -1;
  bool upgraded_ = false;
  bool eof_ = false;
  std::string buffer_;
};

}  // namespace tandem::link::testing
