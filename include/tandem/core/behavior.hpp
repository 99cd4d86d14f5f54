#pragma once
// A running behavior (paper, Section IV: B and its state machine B_SM): the tree of state
// instantiations, the current autonomy level, the operator's queued commands and the observers.
// No threads and no clock of its own: whoever owns it calls tick(now) and sleeps until next_due().

#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tandem/core/command.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/node.hpp"

namespace tandem {

/// `switched`: a newer version took over the running state (switch_behavior).
enum class BehaviorStatus : std::uint8_t { idle, running, finished, failed, preempted, switched };
[[nodiscard]] std::string_view to_string(BehaviorStatus status) noexcept;

struct BehaviorOptions {
  std::string name = "behavior";
  Autonomy autonomy = Autonomy::high;
  /// Values for the root's keys; they override the root's default userdata.
  std::vector<std::pair<std::string, Value>> inputs{};
  /// Paths of states whose every outcome waits for the operator.
  std::vector<std::string> breakpoints{};
  /// Kept alive until the tree is gone: what the tree's code lives in (a compiled behavior's library).
  std::shared_ptr<const void> owner{};
};

class Behavior {
public:
  /// Takes the tree, resolves every userdata binding and assigns paths and ids. Throws LogicError
  /// when the tree is inconsistent (a duplicate id, an unknown breakpoint path).
  explicit Behavior(std::unique_ptr<Container> root, BehaviorOptions options = {});
  Behavior(const Behavior&) = delete;
  Behavior& operator=(const Behavior&) = delete;
  ~Behavior();

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  void add_observer(Observer& observer);
  void remove_observer(const Observer& observer);

  /// Calls on_start of every state and activates the root. A throwing on_start fails the behavior.
  void start(Time now);
  /// Queues an operator command; it is applied at the start of the next tick. A command given to a
  /// behavior that has ended is refused at once (its feedback says so).
  void submit(Command command);
  /// Applies queued commands, then ticks the active states that are due.
  BehaviorStatus tick(Time now);
  /// When the next tick is wanted: Time::max() when nothing is scheduled (only the operator can
  /// move the behavior on), or the behavior has ended.
  [[nodiscard]] Time next_due() const noexcept;
  [[nodiscard]] bool has_pending_commands() const noexcept { return !commands_.empty(); }

  [[nodiscard]] BehaviorStatus status() const noexcept { return status_; }
  [[nodiscard]] bool running() const noexcept { return status_ == BehaviorStatus::running; }
  /// The root outcome the behavior finished with ("" unless finished).
  [[nodiscard]] const std::string& outcome() const noexcept { return outcome_; }
  /// Why the behavior failed, naming the state ("" unless failed).
  [[nodiscard]] const std::string& failure() const noexcept { return failure_; }
  [[nodiscard]] const std::string& failure_path() const noexcept { return failure_path_; }

  [[nodiscard]] Autonomy autonomy() const noexcept { return autonomy_; }
  /// Sets the level the behavior starts with; once it runs, the level changes by command only.
  void set_initial_autonomy(Autonomy level);
  [[nodiscard]] bool paused() const noexcept { return paused_; }
  [[nodiscard]] Container& root() noexcept { return *root_; }
  [[nodiscard]] const Container& root() const noexcept { return *root_; }

  [[nodiscard]] Node* find(std::string_view path) const noexcept;
  [[nodiscard]] Node* find(StateId id) const noexcept;
  /// Every active node, outermost first (the root included).
  [[nodiscard]] std::vector<Node*> active_nodes() const;
  /// The active leaves and the active containers with no active child (waiting on their outcome).
  [[nodiscard]] std::vector<Node*> active_states() const;
  /// The value `key` has for the state or container at `path`, read through its remapping
  /// (nullptr when it has none); throws LogicError for an unknown path.
  [[nodiscard]] const Value* userdata_of(std::string_view path, std::string_view key) const;
  /// The root's output keys and their values, once the behavior has finished.
  [[nodiscard]] std::vector<std::pair<std::string, Value>> outputs() const;

  /// Ends the behavior (on_stop for every state) if it has started and not yet stopped.
  void stop();

  // Used by nodes and contexts.
  void emit(const Event& event) const;
  void log(Severity severity, std::string_view path, std::string_view message) const;
  [[nodiscard]] Time now() const noexcept { return now_; }
  void set_current(const Node* node) noexcept { current_ = node; }

private:
  friend class SwitchProcedure;
  void bind(Container& container, Container* parent);
  void index(Node& node, Container* parent, std::string path);
  void apply(const Command& command);
  void feedback(const Command& command, bool accepted, std::string_view message);
  /// Refuses every queued command: the behavior has ended, so none of them can apply.
  void refuse_pending();
  void fail(std::string path, std::string message);
  void finish(Outcome outcome);
  [[nodiscard]] Node* target_of(const std::string& path, std::string& error, bool require_active) const;

  std::string name_;
  std::shared_ptr<const void> owner_;  ///< declared before root_: released after the tree
  std::unique_ptr<Container> root_;
  std::vector<Observer*> observers_;
  std::vector<Command> commands_;
  std::unordered_map<std::string_view, Node*> by_path_;
  std::unordered_map<StateId, Node*> by_id_;
  std::vector<std::pair<std::string, Value>> inputs_;
  Autonomy autonomy_;
  BehaviorStatus status_ = BehaviorStatus::idle;
  bool preempting_ = false;
  bool paused_ = false;
  bool stopped_ = false;
  Time now_{};
  const Node* current_ = nullptr;
  std::string outcome_, failure_, failure_path_;
};

/// The run loop: starts the behavior if needed, ticks it and sleeps until the next state is due,
/// until it ends, nothing is scheduled any more, or `limit` is reached. Returns the status.
BehaviorStatus run(Behavior& behavior, Clock& clock, Time limit = Time::max());

}  // namespace tandem
