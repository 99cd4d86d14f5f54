#pragma once
// Test support for the onboard over real sockets: a robot (an in-process Onboard on a SteadyClock
// with fast rates and its own library in a temporary directory) and operators (WebSocketClients
// that keep every message they receive). Waits are generous; nothing here measures time.

#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "link/support/probes.hpp"
#include "tandem/link/websocket.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"
#include "tandem/onboard/onboard.hpp"
#include "tandem/states/generic.hpp"

namespace tandem {
/// Levels by name in test failures.
inline void PrintTo(Autonomy level, std::ostream* os) {
  *os << to_string(level);
}
}  // namespace tandem

namespace tandem::onboard::testing {

using link::testing::kObserverToken;
using link::testing::kOperatorToken;
using link::testing::kSupervisorToken;
using namespace std::chrono_literals;

/// How long a test waits for something that should come (the machines are shared and slow).
inline constexpr std::chrono::milliseconds kPatience{20000};

/// What every Counter did, across its instances (one test at a time).
struct CounterLog {
  std::atomic<int> instances{0};
  std::atomic<int> enters{0};
  std::atomic<int> exits{0};
  std::atomic<int> executions{0};
  std::atomic<int> count_at_exit{-1};
  void reset() {
    instances = 0;
    enters = 0;
    exits = 0;
    executions = 0;
    count_at_exit = -1;
  }
};
inline CounterLog counter_log;

/// Counts its executions (its work in flight) into output key `count` and ends with `done` after
/// `needed` of them. One object that keeps running counts on; a new one would start from zero.
class Counter final : public State {
public:
  explicit Counter(const Parameters& p) : needed_(p.get<int>("needed")) { ++counter_log.instances; }
  static StateSpec spec() {
    return {.description = "Counts its executions and ends after a number of them.",
            .outcomes = {"done"},
            .output_keys = {{"count", "executions so far"}},
            .parameters = {{.name = "needed",
                            .type = ParamType::integer,
                            .default_value = 1000000000,
                            .doc = "executions before done"}}};
  }
  void on_enter(Context&) override { ++counter_log.enters; }
  Outcome execute(Context& ctx) override {
    ++counter_log.executions;
    ctx.set("count", ++count_);
    return count_ >= needed_ ? ctx.outcome("done") : Outcome::none();
  }
  void on_exit(Context&) override {
    ++counter_log.exits;
    counter_log.count_at_exit = count_;
  }

private:
  int needed_;
  int count_ = 0;
};

/// A state whose hardware is missing: its on_start throws.
class Fragile final : public State {
public:
  static StateSpec spec() { return {.description = "Cannot start.", .outcomes = {"done"}}; }
  void on_start(Context&) override { throw std::runtime_error("no gripper attached"); }
  Outcome execute(Context& ctx) override { return ctx.outcome("done"); }
};

[[nodiscard]] inline std::shared_ptr<const StateRegistry> test_registry() {
  auto registry = std::make_shared<StateRegistry>();
  states::register_generic_states(*registry);
  registry->add<Counter>("Counter");
  registry->add<Fragile>("Fragile");
  return registry;
}

/// A document of the tests' library, by its YAML text.
[[nodiscard]] inline model::Document document_of(const std::string& yaml) {
  auto parsed = model::parse_document(yaml, "test document");
  EXPECT_TRUE(parsed.ok()) << (parsed.diagnostics.empty() ? "" : model::format(parsed.diagnostics.front()));
  return std::move(parsed.document);
}
[[nodiscard]] inline Value json_of(const std::string& yaml) {
  return model::to_json(document_of(yaml));
}
[[nodiscard]] inline std::string hash_of(const Value& json) {
  auto parsed = model::document_from_json(json);
  EXPECT_TRUE(parsed.ok()) << (parsed.diagnostics.empty() ? "" : model::format(parsed.diagnostics.front()));
  return model::document_hash(parsed.document);
}

/// "Counting": a Counter the tests lock and switch; B' variants add states after it.
inline const std::string kCounting = R"(format: 1
name: Counting
description: Counts until the operator says done.
author: Tandem tests
date: "2026-01-15"
interface:
  outcomes: [finished]
userdata:
  count: 0
root:
  container: state_machine
  initial: count
  states:
    - name: count
      implementation: Counter
      transitions: {done: finished}
      rate: 50
)";

/// "Nested": the Counter inside a container, for locks on a container.
inline const std::string kNested = R"(format: 1
name: Nested
description: Counts inside a container.
author: Tandem tests
date: "2026-01-15"
interface:
  outcomes: [finished]
root:
  container: state_machine
  initial: outer
  states:
    - name: outer
      container: state_machine
      outcomes: [done]
      userdata:
        count: 0
      transitions: {done: finished}
      initial: count
      states:
        - name: count
          implementation: Counter
          transitions: {done: done}
          rate: 50
)";

/// "Asking": an operator decision whose suggestion needs more than high autonomy to be taken alone.
inline const std::string kAsking = R"(format: 1
name: Asking
description: Asks the operator before going on.
author: Tandem tests
date: "2026-01-15"
interface:
  outcomes: [finished, aborted]
root:
  container: state_machine
  initial: ask
  states:
    - name: ask
      implementation: OperatorDecision
      parameters:
        outcomes: [proceed, abort]
        hint: Go on?
        suggestion: proceed
      transitions: {proceed: wait, abort: aborted}
      autonomy: {proceed: high}
      rate: 50
    - name: wait
      implementation: Wait
      parameters:
        seconds: 0.05
      transitions: {done: finished}
      rate: 50
)";

/// "Waiting": waits long, so that it runs until the test ends it.
inline const std::string kWaiting = R"(format: 1
name: Waiting
description: Waits for a long time.
author: Tandem tests
date: "2026-01-15"
interface:
  outcomes: [finished]
root:
  container: state_machine
  initial: wait
  states:
    - name: wait
      implementation: Wait
      parameters:
        seconds: 100000
      transitions: {done: finished}
      autonomy: {done: low}
      rate: 50
)";

/// A fresh directory under the system's temporary directory, removed with the object.
class TempDir {
public:
  TempDir() {
    std::random_device random;
    path_ = std::filesystem::temp_directory_path() /
            ("tandem-onboard-test-" + std::to_string(random()) + "-" + std::to_string(random()));
    std::filesystem::create_directories(path_);
  }
  ~TempDir() {
    std::error_code ignored;
    std::filesystem::remove_all(path_, ignored);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  [[nodiscard]] const std::filesystem::path& path() const noexcept { return path_; }
  void write(const std::string& name, const std::string& text) const { std::ofstream(path_ / name) << text; }

private:
  std::filesystem::path path_;
};

/// An Onboard running on its own thread, with the test library and the test tokens.
class Robot {
public:
  explicit Robot(const std::filesystem::path& library, const std::function<void(Options&)>& tweak = {}) {
    Options options;
    options.server.robot = "rescue-1";
    options.server.tokens = link::testing::test_tokens();
    options.library = {library};
    options.engine.heartbeat_period = 100ms;
    options.engine.link_loss.timeout = 600s;
    options.log = [this](Severity s, const std::string& text) { log.add(s, text); };
    if (tweak) tweak(options);
    onboard = std::make_unique<Onboard>(clock, test_registry(), std::move(options));
    onboard->run_in_thread();
  }
  [[nodiscard]] std::uint16_t port() const noexcept { return onboard->port(); }

  link::testing::Log log;
  SteadyClock clock;
  std::unique_ptr<Onboard> onboard;
};

/// An operator's client that keeps every message it receives, in order.
class Operator {
public:
  Operator(std::uint16_t port, const std::string& token, const std::function<void(link::ClientOptions&)>& tweak = {}) {
    auto options = link::testing::client_options(port, token);
    if (tweak) tweak(options);
    link::ClientCallbacks callbacks;
    callbacks.on_connected = [this](const link::Welcome& w) {
      const std::lock_guard lock(mutex_);
      welcomes_.push_back(w);
      changed_.notify_all();
    };
    callbacks.on_disconnected = [this](const std::string&) {
      const std::lock_guard lock(mutex_);
      ++disconnections_;
      changed_.notify_all();
    };
    callbacks.on_refused = [this](const link::Refusal& r) {
      const std::lock_guard lock(mutex_);
      refusals_.push_back(r);
      changed_.notify_all();
    };
    callbacks.on_message = [this](link::Message m) {
      const std::lock_guard lock(mutex_);
      messages_.push_back(std::move(m));
      changed_.notify_all();
    };
    client_ = std::make_unique<link::WebSocketClient>(std::move(options), std::move(callbacks));
    client_->start();
  }
  ~Operator() { client_->stop(); }
  Operator(const Operator&) = delete;
  Operator& operator=(const Operator&) = delete;

  /// Waits for the `n`th welcome of this client (reconnects give more); nullopt when none came.
  [[nodiscard]] std::optional<link::Welcome> welcomed(std::size_t n = 1) {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, kPatience, [&] { return welcomes_.size() >= n || !refusals_.empty(); })) {
      return std::nullopt;
    }
    if (welcomes_.size() < n) return std::nullopt;
    return welcomes_[n - 1];
  }
  [[nodiscard]] std::optional<link::Refusal> refused() {
    std::unique_lock lock(mutex_);
    if (!changed_.wait_for(lock, kPatience, [&] { return !refusals_.empty() || !welcomes_.empty(); })) {
      return std::nullopt;
    }
    if (refusals_.empty()) return std::nullopt;
    return refusals_.front();
  }
  [[nodiscard]] int disconnections() const {
    const std::lock_guard lock(mutex_);
    return disconnections_;
  }
  [[nodiscard]] link::WebSocketClient& client() noexcept { return *client_; }
  void stop() { client_->stop(); }

  /// Sends and waits for the feedback; a feedback refused with "no feedback" when none came.
  link::CommandFeedback command(link::Message message) {
    auto done = std::make_shared<std::promise<link::CommandFeedback>>();
    auto answer = done->get_future();
    const CommandId id =
        client_->send(std::move(message), [done](const link::CommandFeedback& f) { done->set_value(f); });
    if (answer.wait_for(kPatience) != std::future_status::ready)
      return link::CommandFeedback::refuse(id, link::FeedbackCode::unavailable, "no feedback");
    return answer.get();
  }

  /// The index the next message will have: waits from here see only what came later.
  [[nodiscard]] std::size_t mark() const {
    const std::lock_guard lock(mutex_);
    return messages_.size();
  }
  /// Waits for a message of type T at or after `from` that satisfies `match`.
  template <class T>
  [[nodiscard]] std::optional<T> wait_for(const std::function<bool(const T&)>& match = {}, std::size_t from = 0,
                                          std::chrono::milliseconds patience = kPatience) {
    std::unique_lock lock(mutex_);
    std::optional<T> found;
    changed_.wait_for(lock, patience, [&] {
      for (std::size_t i = from; i < messages_.size(); ++i) {
        if (const T* m = std::get_if<T>(&messages_[i]); m && (!match || match(*m))) {
          found = *m;
          return true;
        }
      }
      return false;
    });
    return found;
  }
  /// The messages of type T received so far (at or after `from`) that satisfy `match`.
  template <class T>
  [[nodiscard]] std::vector<T> all(const std::function<bool(const T&)>& match = {}, std::size_t from = 0) const {
    const std::lock_guard lock(mutex_);
    std::vector<T> out;
    for (std::size_t i = from; i < messages_.size(); ++i) {
      if (const T* m = std::get_if<T>(&messages_[i]); m && (!match || match(*m))) out.push_back(*m);
    }
    return out;
  }
  /// Waits for the status of kind `kind` (after `from`).
  std::optional<link::Status> status(link::StatusKind kind, std::size_t from = 0) {
    return wait_for<link::Status>([kind](const link::Status& s) { return s.kind == kind; }, from);
  }

  // ---- commands that answer with more than feedback ----

  /// Attach: the snapshot, or nullopt when the command was refused or nothing came.
  std::optional<link::Snapshot> attach() {
    const auto from = mark();
    const auto f = command(link::Attach{});
    if (!f.accepted) return std::nullopt;
    return wait_for<link::Snapshot>([&](const link::Snapshot& s) { return s.command == f.command; }, from);
  }
  /// A userdata key as the active state (or `path`) sees it; nullopt when refused or absent.
  std::optional<Value> userdata(const std::string& key, const std::string& path = {}) {
    const auto from = mark();
    const auto f = command(link::UserdataRequest{0, path, key});
    if (!f.accepted) return std::nullopt;
    const auto v =
        wait_for<link::UserdataValue>([&](const link::UserdataValue& u) { return u.command == f.command; }, from);
    if (!v || !v->found) return std::nullopt;
    return v->value;
  }
  /// The running version's document.
  std::optional<link::Structure> structure() {
    const auto from = mark();
    const auto f = command(link::StructureRequest{});
    if (!f.accepted) return std::nullopt;
    return wait_for<link::Structure>([&](const link::Structure& s) { return s.command == f.command; }, from);
  }
  /// Starts a behavior of the robot's library by name and waits for it to run.
  link::CommandFeedback start(const std::string& name, std::optional<Autonomy> autonomy = std::nullopt) {
    link::Start s;
    s.behavior = name;
    s.autonomy = autonomy;
    return command(std::move(s));
  }

private:
  mutable std::mutex mutex_;
  std::condition_variable changed_;
  std::vector<link::Welcome> welcomes_;
  std::vector<link::Refusal> refusals_;
  std::vector<link::Message> messages_;
  int disconnections_ = 0;
  std::unique_ptr<link::WebSocketClient> client_;
};

/// Matchers for the compact events, by state path.
[[nodiscard]] inline std::function<bool(const link::Entered&)> entered(const std::string& path) {
  return [id = state_id_of(path)](const link::Entered& e) { return e.state == id; };
}
[[nodiscard]] inline std::function<bool(const link::Transition&)> left(const std::string& path) {
  return [id = state_id_of(path)](const link::Transition& t) { return t.state == id; };
}
[[nodiscard]] inline bool is_active(const link::Snapshot& s, const std::string& path) {
  return std::find(s.active.begin(), s.active.end(), state_id_of(path)) != s.active.end();
}

/// The fixture: a library directory with the test documents and the examples, and a robot.
class OnboardTest : public ::testing::Test {
protected:
  void SetUp() override {
    counter_log.reset();
    library.write("counting.yaml", kCounting);
    library.write("asking.yaml", kAsking);
    library.write("waiting.yaml", kWaiting);
    library.write("nested.yaml", kNested);
    for (const auto& entry :
         std::filesystem::directory_iterator(std::filesystem::path(TANDEM_SOURCE_DIR) / "examples" / "behaviors")) {
      if (entry.is_regular_file() && entry.path().extension() == ".yaml") {
        std::filesystem::copy_file(entry.path(), library.path() / entry.path().filename());
      }
    }
  }
  Robot& robot(const std::function<void(Options&)>& tweak = {}) {
    robot_ = std::make_unique<Robot>(library.path(), tweak);
    return *robot_;
  }
  std::unique_ptr<Operator> connect(const std::string& token = kSupervisorToken,
                                    const std::function<void(link::ClientOptions&)>& tweak = {},
                                    std::optional<std::uint16_t> port = std::nullopt) {
    auto op = std::make_unique<Operator>(port.value_or(robot_->port()), token, tweak);
    EXPECT_TRUE(op->welcomed()) << "the robot welcomes the client";
    return op;
  }
  /// Starts `name` and waits until it runs; fails the test otherwise.
  void start_running(Operator& op, const std::string& name, std::optional<Autonomy> autonomy = std::nullopt) {
    const auto from = op.mark();
    const auto f = op.start(name, autonomy);
    ASSERT_TRUE(f.accepted) << f.reason;
    ASSERT_TRUE(op.status(link::StatusKind::running, from)) << "'" << name << "' runs";
  }

  TempDir library;
  std::unique_ptr<Robot> robot_;
};

}  // namespace tandem::onboard::testing
