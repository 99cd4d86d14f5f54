#pragma once
// The onboard executive (paper, Sections V and VI, the robot's side): one tick thread runs the
// current behavior; operator commands, starts and switches arrive from any thread and are applied
// at tick boundaries; new versions are prepared (parsed, checked, built) on a worker thread while
// the running behavior keeps ticking. Nothing a behavior does takes the executive down.

#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <future>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "tandem/core/behavior.hpp"
#include "tandem/core/clock.hpp"
#include "tandem/core/switch.hpp"

namespace tandem::engine {

/// What the executive reports to operators about the behavior's life.
enum class Status : std::uint8_t { ready, started, running, finished, failed, switching, switched, error };
[[nodiscard]] std::string_view to_string(Status status) noexcept;

/// Why a start or a switch was refused (Status::error), so that a link can tell its clients
/// without reading the words of `detail`.
enum class Refusal : std::uint8_t {
  none,              ///< not refused
  preparation,       ///< the version could not be checked or built (detail: the diagnostics)
  busy,              ///< a start while a behavior runs
  not_running,       ///< a switch while no behavior runs
  switch_condition,  ///< a switch whose conditions do not hold (detail: which, where)
};

struct StatusReport {
  Status status = Status::ready;
  std::string behavior;           ///< the behavior's name
  std::uint32_t behavior_id = 0;  ///< id of the running version (hash of its document)
  std::string detail;             ///< outcome when finished; reason when failed or refused
  CommandId command = 0;          ///< the start or switch command this answers, if any
  Refusal refusal = Refusal::none;
  std::optional<Autonomy> autonomy;  ///< started: the level the behavior starts with
};

/// Once per heartbeat period: enough for a station to tell whether its mirror is in sync (the
/// link sends a checksum of `active`, never the list).
struct Heartbeat {
  std::uint32_t behavior_id = 0;
  std::vector<StateId> active;  ///< every active node, outermost first
  Autonomy autonomy = Autonomy::off;
  bool running = false;
};

/// Receives everything the executive reports, on the tick thread; must not block.
class Listener {
public:
  virtual ~Listener() = default;
  virtual void on_event(const Event& /*event*/) {}
  virtual void on_status(const StatusReport& /*report*/) {}
  virtual void on_heartbeat(const Heartbeat& /*beat*/) {}
};

/// A version of a behavior, ready to run.
struct Prepared {
  std::unique_ptr<Behavior> behavior;
  std::string name;
  std::uint32_t id = 0;
};

/// Builds a version on the worker thread; throws (any exception) with the reason when it cannot.
using Preparation = std::function<Prepared()>;

/// What happens when no operator has been heard for `timeout`: the robot keeps running what it may
/// do alone and waiting transitions keep waiting; optionally the autonomy level drops to `drop_to`.
struct LinkLossPolicy {
  Duration timeout = std::chrono::seconds(10);
  std::optional<Autonomy> drop_to{};  ///< nullopt: keep the level
};

struct Options {
  Duration heartbeat_period = std::chrono::seconds(1);
  LinkLossPolicy link_loss{};
};

/// A consistent picture of the running behavior, for attach and sync.
struct Snapshot {
  std::string behavior;
  std::uint32_t behavior_id = 0;
  BehaviorStatus status = BehaviorStatus::idle;
  Autonomy autonomy = Autonomy::off;
  bool paused = false;
  struct ActiveState {
    StateId id;
    std::string path;
    int requested = -1;  ///< outcome index of a pending request
    int held = -1;       ///< outcome index held by a lock
    bool locked = false;
  };
  std::vector<ActiveState> active;  ///< every active node, outermost first
};

class Executive {
public:
  explicit Executive(Clock& clock, Options options = {});
  Executive(const Executive&) = delete;
  Executive& operator=(const Executive&) = delete;
  ~Executive();

  /// Listeners are added before run() starts.
  void add_listener(Listener& listener);

  // ---- thread-safe: any thread ----
  /// An operator command for the running behavior (refused with feedback when none runs).
  void submit(Command command);
  /// Prepares a behavior on the worker thread, then starts it at a tick boundary (refused while
  /// another one runs). `autonomy` overrides the behavior's initial level.
  void start(Preparation prepare, CommandId command, std::optional<Autonomy> autonomy = std::nullopt);
  /// Prepares B' on the worker thread while B keeps ticking; at a tick boundary checks the switch
  /// conditions and moves the running state over, or reports exactly why not.
  void switch_to(Preparation prepare, CommandId command);
  /// Runs `fn` on the tick thread at the next boundary, with the current behavior (or nullptr).
  void post(std::function<void(const Behavior*)> fn);
  /// Frees `garbage` on the worker thread: a version switched away from (its states, its document)
  /// takes a large part of a millisecond to free, which is not the tick thread's to spend.
  void release(std::shared_ptr<const void> garbage);
  /// A consistent snapshot, taken on the tick thread.
  [[nodiscard]] std::future<Snapshot> snapshot();
  /// Any message from an operator resets the link-loss timer.
  void heard_operator();
  /// Whether an operator's connection is open: while one is, the link is not lost however quiet
  /// the operator is (the transport closes a connection that stops answering). The link-loss timer
  /// starts again when the last one closes.
  void set_operator_connected(bool connected);

  /// The tick loop on the calling thread, until stop(). Waits for the next due state, a command, or
  /// the next heartbeat; with a simulated clock, sleeping advances simulated time instead.
  void run();
  /// Starts run() on a thread of its own.
  void run_in_thread();
  /// Asks the loop to end; it ends after the iteration under way. Returns at once.
  void stop();
  /// Waits until the loop started by run_in_thread() has ended (after stop()).
  void join();
  /// One iteration of the loop without waiting: tests drive the executive with this.
  void spin_once();

private:
  using Task = std::function<void()>;
  void enqueue(Task task);
  void enqueue_work(Task task);
  void worker_loop();
  void drain();
  void tick();
  void report(Status status, std::string detail = {}, CommandId command = 0, Refusal refusal = Refusal::none,
              std::optional<Autonomy> autonomy = std::nullopt);
  void beat();
  void check_link();
  void heard();
  void on_behavior_event(const Event& e);
  [[nodiscard]] Time wake_time() const;
  [[nodiscard]] Snapshot take_snapshot() const;

  class Relay;
  Clock& clock_;
  Options options_;
  std::unique_ptr<Relay> relay_;
  std::vector<Listener*> listeners_;

  std::unique_ptr<Behavior> behavior_;
  std::string name_;
  std::uint32_t id_ = 0;
  bool reported_end_ = false;
  Time next_beat_{};
  Time last_heard_{};
  bool link_lost_ = false;
  bool operator_connected_ = false;
  bool switch_pending_ = false;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Task> inbox_;
  bool stopping_ = false;

  std::mutex work_mutex_;
  std::condition_variable work_wake_;
  std::deque<Task> work_;
  bool work_stopping_ = false;
  std::thread worker_;
  std::thread loop_;
};

}  // namespace tandem::engine
