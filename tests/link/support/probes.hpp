#pragma once
// Test support: callbacks that collect what a server or a client reports, and ways to wait for it
// with generous timeouts (the machines are shared and slow; nothing here measures time).

#include <gtest/gtest.h>

#include <chrono>
#include <condition_variable>
#include <deque>
#include <functional>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "tandem/link/websocket.hpp"

namespace tandem::link::testing {

inline constexpr std::chrono::seconds kPatience{30};

inline const std::string kSupervisorToken = "3f9a0c2e6b7d41e8a5c0f2d9e4b1a7c3";
inline const std::string kOperatorToken = "b8e1d4c7a2f5093e6d1c8b4a7f2e5d90";
inline const std::string kObserverToken = "0c7d2e9f4a1b8c3d6e5f0a9b2c7d4e1f";

inline TokenStore test_tokens() {
  return TokenStore::parse(kSupervisorToken + " supervisor Alice\n" + kOperatorToken + " operator Bob\n" +
                           kObserverToken + " observer Carol\n");
}

/// Polls `condition` until it holds or the patience runs out; true when it holds.
inline bool eventually(const std::function<bool()>& condition, std::chrono::milliseconds patience = kPatience) {
  const auto deadline = std::chrono::steady_clock::now() + patience;
  while (!condition()) {
    if (std::chrono::steady_clock::now() > deadline) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

/// A thread-safe queue the callbacks fill and the test reads.
template <class T>
class Inbox {
public:
  void push(T value) {
    {
      const std::lock_guard lock(mutex_);
      items_.push_back(std::move(value));
      ++total_;
    }
    changed_.notify_all();
  }
  /// The next item, waiting for it; nullopt when none came in time.
  [[nodiscard]] std::optional<T> pop(std::chrono::milliseconds patience = kPatience) {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, patience, [&] { return !items_.empty(); })) return std::nullopt;
    T value = std::move(items_.front());
    items_.pop_front();
    return value;
  }
  /// The next item that satisfies `match`, dropping the others; nullopt when none came in time.
  [[nodiscard]] std::optional<T> pop_if(const std::function<bool(const T&)>& match,
                                        std::chrono::milliseconds patience = kPatience) {
    const auto deadline = std::chrono::steady_clock::now() + patience;
    std::unique_lock lock(mutex_);
    while (true) {
      while (!items_.empty()) {
        T value = std::move(items_.front());
        items_.pop_front();
        if (match(value)) return value;
      }
      if (changed_.wait_until(lock, deadline) == std::cv_status::timeout && items_.empty()) return std::nullopt;
    }
  }
  [[nodiscard]] std::size_t total() const {
    const std::lock_guard lock(mutex_);
    return total_;
  }
  [[nodiscard]] std::vector<T> snapshot() const {
    const std::lock_guard lock(mutex_);
    return {items_.begin(), items_.end()};
  }

private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<T> items_;
  std::size_t total_ = 0;
};

class Log {
public:
  void add(Severity severity, const std::string& text) {
    const std::lock_guard lock(mutex_);
    lines_.push_back(std::string(to_string(severity)) + ": " + text);
  }
  [[nodiscard]] bool contains(std::string_view part) const {
    const std::lock_guard lock(mutex_);
    for (const auto& line : lines_) {
      if (line.find(part) != std::string::npos) return true;
    }
    return false;
  }
  [[nodiscard]] std::string text() const {
    const std::lock_guard lock(mutex_);
    std::string out;
    for (const auto& line : lines_) out += line + "\n";
    return out;
  }

private:
  mutable std::mutex mutex_;
  std::vector<std::string> lines_;
};

struct ServerProbe {
  Inbox<SessionInfo> opened;
  Inbox<std::pair<SessionInfo, Message>> messages;
  Inbox<std::pair<SessionInfo, std::string>> closed;
  Log log;
  /// Called on the io thread for each delivered message, before it is queued (answers, counts).
  std::function<void(const SessionInfo&, const Message&)> on_message;

  [[nodiscard]] ServerCallbacks callbacks() {
    ServerCallbacks c;
    c.on_open = [this](const SessionInfo& s) { opened.push(s); };
    c.on_message = [this](const SessionInfo& s, Message m) {
      if (on_message) on_message(s, m);
      messages.push({s, std::move(m)});
    };
    c.on_close = [this](const SessionInfo& s, const std::string& reason) { closed.push({s, reason}); };
    c.on_log = [this](Severity severity, const std::string& text) { log.add(severity, text); };
    return c;
  }
};

struct ClientProbe {
  Inbox<Welcome> connected;
  Inbox<std::string> disconnected;
  Inbox<Refusal> refused;
  Inbox<Message> messages;
  Log log;

  [[nodiscard]] ClientCallbacks callbacks() {
    ClientCallbacks c;
    c.on_connected = [this](const Welcome& w) { connected.push(w); };
    c.on_disconnected = [this](const std::string& reason) { disconnected.push(reason); };
    c.on_refused = [this](const Refusal& r) { refused.push(r); };
    c.on_message = [this](Message m) { messages.push(std::move(m)); };
    c.on_log = [this](Severity severity, const std::string& text) { log.add(severity, text); };
    return c;
  }

  /// The next message of type T, skipping others.
  template <class T>
  [[nodiscard]] std::optional<T> next(std::chrono::milliseconds patience = kPatience) {
    const auto m = messages.pop_if([](const Message& x) { return std::holds_alternative<T>(x); }, patience);
    if (!m) return std::nullopt;
    return std::get<T>(*m);
  }
};

[[nodiscard]] inline ServerOptions server_options() {
  ServerOptions o;
  o.robot = "rescue-1";
  o.tokens = test_tokens();
  return o;
}

[[nodiscard]] inline ClientOptions client_options(std::uint16_t port, const std::string& token,
                                                  Encoding encoding = Encoding::msgpack) {
  ClientOptions o;
  o.port = port;
  o.token = token;
  o.name = "test client";
  o.encoding = encoding;
  o.reconnect_min = std::chrono::milliseconds(10);
  o.reconnect_max = std::chrono::milliseconds(200);
  return o;
}

}  // namespace tandem::link::testing
