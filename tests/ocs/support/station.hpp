#pragma once
// Test support for the station over real sockets: a robot (an in-process Onboard on a SteadyClock
// with a fast heartbeat and its own library in a temporary directory), a station connected to it,
// and clients of the station (WebSocketClients that keep every message, and a raw JSON client that
// sees the station's annotations). Waits are generous; nothing here measures time.

#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <future>
#include <memory>
#include <optional>
#include <random>
#include <string>

#include "link/support/probes.hpp"
#include "link/support/raw_websocket.hpp"
#include "ocs/support/http.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/link/websocket.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"
#include "tandem/ocs/station.hpp"
#include "tandem/onboard/onboard.hpp"
#include "tandem/states/generic.hpp"

namespace tandem::ocs::testing {

using link::testing::eventually;
using link::testing::Inbox;
using link::testing::kObserverToken;
using link::testing::kOperatorToken;
using link::testing::kPatience;
using link::testing::kSupervisorToken;
using link::testing::Log;
using link::testing::test_tokens;
using namespace std::chrono_literals;

[[nodiscard]] inline std::shared_ptr<const StateRegistry> test_registry() {
  auto registry = std::make_shared<StateRegistry>();
  states::register_generic_states(*registry);
  return registry;
}

/// A directory that is removed with everything in it when the test ends.
class TempDir {
public:
  TempDir() {
    std::random_device rd;
    path_ = std::filesystem::temp_directory_path() / ("tandem-ocs-" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  [[nodiscard]] std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

private:
  std::filesystem::path path_;
};

inline void write_text(const std::filesystem::path& file, const std::string& text) {
  std::filesystem::create_directories(file.parent_path());
  std::ofstream(file, std::ios::binary) << text;
}

[[nodiscard]] inline std::string read_text(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

/// "Patrol": the operator moves it on by forcing `next` (OperatorDecision without a suggestion
/// waits). A state machine, a nested state machine, a concurrency container and a last state.
inline const std::string kPatrol = R"(format: 1
name: Patrol
description: Goes from checkpoint to checkpoint when the operator says so.
interface:
  outcomes: [done, failed]
root:
  container: state_machine
  initial: first
  states:
    - name: first
      implementation: OperatorDecision
      parameters:
        outcomes: [next, abort]
      transitions: {next: inner, abort: failed}
    - name: inner
      container: state_machine
      outcomes: [finished]
      initial: a
      transitions: {finished: both}
      states:
        - name: a
          implementation: OperatorDecision
          parameters:
            outcomes: [next]
          transitions: {next: b}
        - name: b
          implementation: OperatorDecision
          parameters:
            outcomes: [next]
          transitions: {next: finished}
    - name: both
      container: concurrency
      outcomes: [done]
      transitions: {done: last}
      conditions:
        - outcome: done
          when: {left: next, right: next}
      states:
        - name: left
          implementation: OperatorDecision
          parameters:
            outcomes: [next]
        - name: right
          implementation: OperatorDecision
          parameters:
            outcomes: [next]
    - name: last
      implementation: OperatorDecision
      parameters:
        outcomes: [next]
      transitions: {next: done}
)";

/// Patrol with one more state after `last` (a B' for switches while `/last` is locked).
inline const std::string kPatrolLonger = [] {
  std::string text = kPatrol;
  const std::string from = "      transitions: {next: done}\n";
  text.replace(text.rfind(from), from.size(), "      transitions: {next: extra}\n");
  return text + R"(    - name: extra
      implementation: OperatorDecision
      parameters:
        outcomes: [next]
      transitions: {next: done}
)";
}();

/// A robot: an Onboard with a fast heartbeat (unless told otherwise), its library in `library`,
/// on `port` (0: any).
class Robot {
public:
  explicit Robot(const std::filesystem::path& library, std::uint16_t port = 0,
                 std::chrono::milliseconds heartbeat = std::chrono::milliseconds(200)) {
    onboard::Options options;
    options.server.port = port;
    options.server.robot = "rescue-1";
    options.server.tokens = test_tokens();
    options.server.idle_timeout = std::chrono::milliseconds(20000);
    options.library.push_back(library);
    options.engine.heartbeat_period = heartbeat;
    options.log = [this](Severity s, const std::string& text) { log.add(s, text); };
    onboard_ = std::make_unique<onboard::Onboard>(clock_, test_registry(), std::move(options));
    onboard_->run_in_thread();
  }
  ~Robot() {
    onboard_->stop();
    onboard_->executive().join();
  }
  Robot(const Robot&) = delete;
  Robot& operator=(const Robot&) = delete;

  [[nodiscard]] std::uint16_t port() const noexcept { return onboard_->port(); }
  [[nodiscard]] onboard::Onboard& onboard() noexcept { return *onboard_; }
  /// The active state ids as the robot has them, taken on its tick thread.
  [[nodiscard]] std::vector<StateId> active() {
    std::vector<StateId> out;
    for (const auto& a : onboard_->executive().snapshot().get().active) out.push_back(a.id);
    return out;
  }
  [[nodiscard]] std::vector<std::string> active_paths() {
    std::vector<std::string> out;
    for (const auto& a : onboard_->executive().snapshot().get().active) out.push_back(a.path);
    return out;
  }

  Log log;

private:
  SteadyClock clock_;
  std::unique_ptr<onboard::Onboard> onboard_;
};

[[nodiscard]] inline link::ClientOptions robot_link(std::uint16_t port, const std::string& token = kSupervisorToken) {
  link::ClientOptions o;
  o.port = port;
  o.token = token;
  o.reconnect_min = std::chrono::milliseconds(20);
  o.reconnect_max = std::chrono::milliseconds(300);
  o.retransmit_after = std::chrono::milliseconds(1000);
  return o;
}

[[nodiscard]] inline StationOptions station_options(std::optional<std::uint16_t> robot_port,
                                                    const std::filesystem::path& library) {
  StationOptions o;
  o.name = "test station";
  if (robot_port) o.robot = robot_link(*robot_port);
  o.server.tokens = test_tokens();
  o.library = library;
  o.command_timeout = std::chrono::milliseconds(30000);
  return o;
}

/// A station with its log kept.
class StationUnderTest {
public:
  explicit StationUnderTest(StationOptions options) {
    options.log = [this](Severity s, const std::string& text) { log.add(s, text); };
    station_ = std::make_unique<Station>(test_registry(), std::move(options));
  }
  [[nodiscard]] Station& operator*() noexcept { return *station_; }
  [[nodiscard]] Station* operator->() noexcept { return station_.get(); }
  [[nodiscard]] std::uint16_t port() const noexcept { return station_->port(); }
  /// Waits until the station's mirror attached and agrees with the robot's heartbeat.
  [[nodiscard]] bool wait_in_sync() const {
    return eventually([&] { return station_->in_sync(); });
  }
  /// The mirror's active paths (GET /api/mirror's picture).
  [[nodiscard]] std::vector<std::string> active_paths() const {
    std::vector<std::string> out;
    const Value mirror = station_->mirror();
    for (const auto& a : mirror["active"]) out.push_back(a["path"].get<std::string>());
    return out;
  }

  Log log;

private:
  std::unique_ptr<Station> station_;
};

/// A protocol client of the station (or of a robot): keeps every message it receives.
class Client {
public:
  Client(std::uint16_t port, const std::string& token, link::Encoding encoding = link::Encoding::msgpack) {
    link::ClientOptions o = robot_link(port, token);
    o.name = "test client";
    o.encoding = encoding;
    link::ClientCallbacks cb;
    cb.on_connected = [this](const link::Welcome& w) { welcomes.push(w); };
    cb.on_refused = [this](const link::Refusal& r) { refusals.push(r); };
    cb.on_message = [this](link::Message m) { messages.push(std::move(m)); };
    client_ = std::make_unique<link::WebSocketClient>(std::move(o), std::move(cb));
    client_->start();
  }
  ~Client() { client_->stop(); }
  Client(const Client&) = delete;
  Client& operator=(const Client&) = delete;

  /// Sends a command and waits for its feedback (nullopt when none came in time).
  [[nodiscard]] std::optional<link::CommandFeedback> command(link::Message message) {
    auto done = std::make_shared<std::promise<link::CommandFeedback>>();
    auto answer = done->get_future();
    client_->send(std::move(message), [done](const link::CommandFeedback& f) { done->set_value(f); });
    if (answer.wait_for(kPatience) != std::future_status::ready) return std::nullopt;
    return answer.get();
  }
  [[nodiscard]] bool accepted(link::Message message) {
    const auto f = command(std::move(message));
    if (!f) ADD_FAILURE() << "no feedback";
    if (f && !f->accepted) ADD_FAILURE() << "refused: " << f->reason;
    return f && f->accepted;
  }
  /// The next message of type T, dropping the others before it.
  template <class T>
  [[nodiscard]] std::optional<T> next(std::chrono::milliseconds patience = kPatience) {
    const auto m = messages.pop_if([](const link::Message& x) { return std::holds_alternative<T>(x); }, patience);
    if (!m) return std::nullopt;
    return std::get<T>(*m);
  }
  /// The next message of type T for which `match` holds.
  template <class T, class F>
  [[nodiscard]] std::optional<T> next_where(F match, std::chrono::milliseconds patience = kPatience) {
    const auto m = messages.pop_if(
        [&](const link::Message& x) {
          const T* t = std::get_if<T>(&x);
          return t && match(*t);
        },
        patience);
    if (!m) return std::nullopt;
    return std::get<T>(*m);
  }
  [[nodiscard]] link::WebSocketClient& link() noexcept { return *client_; }

  Inbox<link::Welcome> welcomes;
  Inbox<link::Refusal> refusals;
  Inbox<link::Message> messages;

private:
  std::unique_ptr<link::WebSocketClient> client_;
};

/// A browser-like client: JSON text frames, read raw, so that the station's annotations show.
class JsonClient {
public:
  JsonClient(std::uint16_t port, const std::string& token) : ws_(port) {
    const Value hello = {{"type", "hello"},
                         {"version", link::protocol_version},
                         {"token", token},
                         {"client", "browser"},
                         {"encoding", "json"}};
    if (!ws_.upgraded() || !ws_.send_text(hello.dump())) return;
    if (auto w = next()) welcome_ = *w;
  }
  /// The welcome (or refusal) the station answered the hello with; null when none.
  [[nodiscard]] const Value& welcome() const noexcept { return welcome_; }
  void send(const Value& message) { ws_.send_text(message.dump()); }
  /// Any text frame, broken or not; and any binary frame.
  void send_text(const std::string& text) { ws_.send_text(text); }
  void send_binary(const std::string& bytes) { ws_.send_binary(bytes); }
  /// The next message, nullopt when none came in time.
  [[nodiscard]] std::optional<Value> next(std::chrono::milliseconds patience = kPatience) {
    const auto frame = ws_.receive(patience);
    if (!frame || frame->opcode != link::testing::Opcode::text) return std::nullopt;
    Value v = Value::parse(frame->payload, nullptr, false);
    if (v.is_discarded()) return std::nullopt;
    return v;
  }
  /// The next message for which `match` holds, dropping the others.
  template <class F>
  [[nodiscard]] std::optional<Value> next_where(F match, std::chrono::milliseconds patience = kPatience) {
    const auto deadline = std::chrono::steady_clock::now() + patience;
    while (std::chrono::steady_clock::now() < deadline) {
      const auto left =
          std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
      auto v = next(left);
      if (!v) return std::nullopt;
      if (match(*v)) return v;
    }
    return std::nullopt;
  }

private:
  link::testing::RawWebSocket ws_;
  Value welcome_;
};

/// Starts `text`'s behavior on the robot directly, as another operator would.
inline void start_on_robot(std::uint16_t robot_port, const std::string& behavior) {
  Client supervisor(robot_port, kSupervisorToken);
  link::Start start;
  start.behavior = behavior;
  ASSERT_TRUE(supervisor.accepted(std::move(start)));
}

[[nodiscard]] inline bool contains(const std::vector<std::string>& paths, const std::string& path) {
  return std::find(paths.begin(), paths.end(), path) != paths.end();
}

}  // namespace tandem::ocs::testing
