#pragma once
// The runtime tree of a behavior. A Node is a state instantiation (paper, Section IV: s in S_SM):
// a leaf wrapping a State implementation, or a container (state machine, concurrency, priority).
// Node::tick implements the per-tick order of DESIGN.md section 3 once, for leaves and containers
// alike: pause/resume -> enter -> preempt -> lock -> forced outcome -> execute -> autonomy gate ->
// repeat -> exit.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/core/autonomy.hpp"
#include "tandem/core/clock.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/outcome.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/core/userdata.hpp"

namespace tandem {

class Behavior;
class Container;

enum class NodeKind : std::uint8_t { state, state_machine, concurrency, priority };
[[nodiscard]] std::string_view to_string(NodeKind kind) noexcept;

/// Key remapping of an instantiation: the state's own key -> the key of its container.
using Remapping = std::vector<std::pair<std::string, std::string>>;

/// What one tick needs to know, passed down the active path.
struct TickContext {
  Behavior& behavior;
  Time now;
  bool preempt = false;
};

class Node {
public:
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;
  virtual ~Node() = default;

  [[nodiscard]] NodeKind kind() const noexcept { return kind_; }
  [[nodiscard]] bool is_container() const noexcept { return kind_ != NodeKind::state; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  /// "/" for the root, "/a/b" for state b in container a.
  [[nodiscard]] const std::string& path() const noexcept { return path_; }
  [[nodiscard]] StateId id() const noexcept { return id_; }
  [[nodiscard]] Container* parent() const noexcept { return parent_; }

  [[nodiscard]] virtual const std::vector<std::string>& outcomes() const noexcept = 0;
  [[nodiscard]] std::optional<std::size_t> outcome_index(std::string_view name) const noexcept;
  [[nodiscard]] virtual const std::vector<std::string>& input_keys() const noexcept = 0;
  [[nodiscard]] virtual const std::vector<std::string>& output_keys() const noexcept = 0;
  [[nodiscard]] const Remapping& remapping() const noexcept { return remapping_; }
  /// The container key that this state's `key` refers to.
  [[nodiscard]] std::string_view remapped(std::string_view key) const noexcept;

  [[nodiscard]] std::optional<Autonomy> required_autonomy(std::size_t outcome) const noexcept;
  [[nodiscard]] Duration period() const noexcept { return period_; }

  // Run-time status, for observers and commands.
  [[nodiscard]] bool active() const noexcept { return active_; }
  [[nodiscard]] bool entered() const noexcept { return active_ && !entering_; }
  [[nodiscard]] bool locked() const noexcept { return locked_; }
  [[nodiscard]] bool paused() const noexcept { return suspensions_ > 0; }
  [[nodiscard]] bool breakpoint() const noexcept { return breakpoint_; }
  [[nodiscard]] Outcome requested() const noexcept { return requested_; }
  [[nodiscard]] Outcome held() const noexcept { return held_; }

  // ---- engine-facing: used by containers, Behavior and the switch procedure ----

  /// One tick of this node; the parent calls it only while the node is active and due.
  [[nodiscard]] Outcome tick(TickContext& tc);
  /// Whether the node wants a tick at `now`: woken by a command, or its rate says so.
  [[nodiscard]] bool due(Time now) const noexcept { return woken_ <= now || scheduled(now); }
  /// The earliest time this node or an active descendant wants a tick (Time::max() for never:
  /// a held outcome waits for unlock, a blocked container outcome for the operator).
  [[nodiscard]] Time next_due() const noexcept;
  /// Becomes active: on_enter follows on its next tick.
  void activate(Time now) noexcept;
  /// Leaves the node without an outcome (repeat, container left): on_exit if entered.
  void leave(TickContext& tc);

  virtual void start(Behavior& behavior) = 0;  ///< on_start of this node and its descendants
  virtual void stop(Behavior& behavior) = 0;   ///< on_stop of this node and its descendants; never throws

  /// Pause bookkeeping: counted, because a behavior pause and a priority container may overlap.
  void suspend(Behavior& behavior);
  void unsuspend(Behavior& behavior, Time now);

  void set_locked(bool locked) noexcept { locked_ = locked; }
  void set_breakpoint(bool on) noexcept { breakpoint_ = on; }
  void force(Outcome outcome) noexcept { forced_ = outcome; }
  void request_repeat() noexcept { repeat_ = true; }
  /// Makes the node due at `now`, so a command takes effect on the next tick.
  void wake(Time now) noexcept { woken_ = std::min(woken_, now); }

  /// Active descendants (for containers) in order; empty for leaves.
  virtual void active_children(std::vector<Node*>& out) const = 0;

  // Build-time configuration (used by the builders).
  void configure(std::string name, std::vector<std::optional<Autonomy>> autonomy, Remapping remapping, Duration period);
  void assign_path(Container* parent, std::string path);

protected:
  explicit Node(NodeKind kind) noexcept : kind_(kind) {}

  virtual void enter(TickContext& tc) = 0;                 ///< on_enter (leaf) / activate children (container)
  [[nodiscard]] virtual Outcome run(TickContext& tc) = 0;  ///< execute (leaf) / tick children (container)
  virtual void exit(TickContext& tc) = 0;                  ///< on_exit (leaf) / leave running children (container)
  /// on_pause/on_resume when `edge` (the first suspension or the last release); containers pass
  /// every suspension on to their active children, which count it themselves.
  virtual void pause_hook(Behavior& behavior, bool pause, bool edge) = 0;
  virtual void reset_runtime() noexcept {}                            ///< forget run-time status when the node is left
  [[nodiscard]] virtual bool scheduled(Time now) const noexcept = 0;  ///< leaves: rate; containers: true
  [[nodiscard]] virtual Time schedule() const noexcept = 0;           ///< when the node's own work is due

  void emit(TickContext& tc, EventKind kind, Outcome outcome = {}) const;
  [[nodiscard]] bool gate_blocks(const TickContext& tc, Outcome outcome) const noexcept;

  [[nodiscard]] bool entering() const noexcept { return entering_; }

private:
  friend class Behavior;
  friend class SwitchProcedure;
  void exit_with(TickContext& tc, Outcome outcome);
  void deactivate(TickContext& tc);

  NodeKind kind_;
  std::string name_;
  std::string path_ = "/";
  StateId id_ = state_id_of("/");
  Container* parent_ = nullptr;
  std::vector<std::int8_t> autonomy_;  ///< per outcome: -1 none, else the required level
  Remapping remapping_;
  Duration period_ = period_of(10.0);

  bool active_ = false;
  bool entering_ = false;
  bool locked_ = false;
  bool breakpoint_ = false;
  bool repeat_ = false;
  bool held_forced_ = false;
  std::uint16_t suspensions_ = 0;
  Time woken_ = Time::max();
  Outcome forced_;
  Outcome held_;
  Outcome requested_;
};

/// A state instantiation of a State implementation.
class Leaf final : public Node {
public:
  /// `implementation`'s declaration must be valid (validate_spec; implementation_of and
  /// StateRegistry::add make sure of it): a behavior has many instances of one implementation, and
  /// only the interface `specialize` gives an instance is validated here.
  Leaf(std::shared_ptr<const Implementation> implementation, Parameters parameters);

  [[nodiscard]] const Implementation& implementation() const noexcept { return *implementation_; }
  [[nodiscard]] const std::shared_ptr<const Implementation>& implementation_ptr() const noexcept {
    return implementation_;
  }
  [[nodiscard]] const Parameters& parameters() const noexcept { return parameters_; }
  [[nodiscard]] State& state() noexcept { return *state_; }

  [[nodiscard]] const std::vector<std::string>& outcomes() const noexcept override { return outcomes_; }
  [[nodiscard]] const std::vector<std::string>& input_keys() const noexcept override { return inputs_; }
  [[nodiscard]] const std::vector<std::string>& output_keys() const noexcept override { return outputs_; }

  void start(Behavior& behavior) override;
  void stop(Behavior& behavior) override;
  void active_children(std::vector<Node*>& /*out*/) const override {}

  /// A userdata key of this state, resolved to a slot of its container's userdata.
  struct Binding {
    std::string key;
    Userdata* scope = nullptr;
    std::uint32_t slot = 0;
    bool readable = false;
    bool writable = false;
  };
  void bind(std::vector<Binding> bindings) { bindings_ = std::move(bindings); }
  [[nodiscard]] const Binding* binding(std::string_view key) const noexcept;

  // Operator input (input states).
  void set_input_request(std::optional<Value> request) { input_request_ = std::move(request); }
  [[nodiscard]] const std::optional<Value>& input_request() const noexcept { return input_request_; }
  void set_answer(Value answer) { answer_ = std::move(answer); }
  [[nodiscard]] std::optional<Value> take_answer() noexcept { return std::exchange(answer_, std::nullopt); }

  /// Moves the running State object out, for the switch procedure.
  [[nodiscard]] std::unique_ptr<State> release_state() noexcept { return std::move(state_); }

protected:
  void enter(TickContext& tc) override;
  [[nodiscard]] Outcome run(TickContext& tc) override;
  void exit(TickContext& tc) override;
  void pause_hook(Behavior& behavior, bool pause, bool edge) override;
  void reset_runtime() noexcept override;
  [[nodiscard]] bool scheduled(Time now) const noexcept override { return now >= next_due_; }
  [[nodiscard]] Time schedule() const noexcept override { return next_due_; }

private:
  friend class Node;
  friend class SwitchProcedure;
  Time next_due_ = Time::max();
  std::shared_ptr<const Implementation> implementation_;
  Parameters parameters_;
  std::unique_ptr<State> state_;
  std::vector<std::string> outcomes_, inputs_, outputs_;
  std::vector<Binding> bindings_;
  std::optional<Value> input_request_;
  std::optional<Value> answer_;
};

/// Declared interface of a container: its outcomes, keys and default userdata.
struct ContainerInterface {
  std::vector<std::string> outcomes;
  std::vector<std::string> input_keys;
  std::vector<std::string> output_keys;
  std::vector<std::pair<std::string, Value>> userdata;  ///< defaults
};

class Container : public Node {
public:
  [[nodiscard]] const std::vector<std::string>& outcomes() const noexcept override { return interface_.outcomes; }
  [[nodiscard]] const std::vector<std::string>& input_keys() const noexcept override { return interface_.input_keys; }
  [[nodiscard]] const std::vector<std::string>& output_keys() const noexcept override { return interface_.output_keys; }
  [[nodiscard]] const ContainerInterface& interface() const noexcept { return interface_; }

  [[nodiscard]] std::size_t size() const noexcept { return children_.size(); }
  [[nodiscard]] Node& child(std::size_t i) const noexcept { return *children_[i]; }
  [[nodiscard]] std::optional<std::size_t> child_index(std::string_view name) const noexcept;
  /// Swaps in another node at index `i` (the switch procedure); returns the old one.
  [[nodiscard]] std::unique_ptr<Node> replace_child(std::size_t i, std::unique_ptr<Node> node);

  [[nodiscard]] Userdata& userdata() noexcept { return userdata_; }
  [[nodiscard]] const Userdata& userdata() const noexcept { return userdata_; }

  void start(Behavior& behavior) override;
  void stop(Behavior& behavior) override;

protected:
  [[nodiscard]] bool scheduled(Time /*now*/) const noexcept override { return true; }
  Container(NodeKind kind, ContainerInterface interface, std::vector<std::unique_ptr<Node>> children);

  void enter(TickContext& tc) override;  ///< copies input keys in from the parent's userdata
  void exit(TickContext& tc) override;   ///< copies output keys out to the parent's userdata
  void pause_hook(Behavior& behavior, bool pause, bool edge) override;

  friend class SwitchProcedure;
  ContainerInterface interface_;
  std::vector<std::unique_ptr<Node>> children_;
  Userdata userdata_;
  Outcome reached_;  ///< the container outcome its children reached, kept while it waits (gate, lock)
};

/// Where an outcome of a child of a state machine leads.
struct Target {
  static constexpr std::int32_t unconnected = -1;
  std::int32_t sibling = unconnected;  ///< index of the next child, or
  std::int32_t outcome = unconnected;  ///< index of the container's outcome
};

class StateMachine : public Container {
public:
  StateMachine(ContainerInterface interface, std::vector<std::unique_ptr<Node>> children,
               std::vector<std::vector<Target>> transitions, std::size_t initial,
               NodeKind kind = NodeKind::state_machine);

  [[nodiscard]] std::size_t initial() const noexcept { return initial_; }
  [[nodiscard]] const Target& target(std::size_t child, std::size_t outcome) const noexcept {
    return transitions_[child][outcome];
  }
  /// The active child, or nullptr (between its outcome and the container's).
  [[nodiscard]] Node* active_child() const noexcept {
    return active_ >= 0 ? children_[static_cast<std::size_t>(active_)].get() : nullptr;
  }
  /// Makes child `i` the active one without entering it (the switch procedure).
  void set_active_child(std::int32_t i) noexcept { active_ = i; }

  void active_children(std::vector<Node*>& out) const override;

protected:
  void enter(TickContext& tc) override;
  [[nodiscard]] Outcome run(TickContext& tc) override;
  void exit(TickContext& tc) override;
  void reset_runtime() noexcept override;
  [[nodiscard]] Time schedule() const noexcept override;

private:
  friend class SwitchProcedure;
  std::vector<std::vector<Target>> transitions_;
  std::size_t initial_;
  std::int32_t active_ = -1;
};

/// While active, pauses the other branches of every enclosing concurrency container.
class Priority final : public StateMachine {
public:
  Priority(ContainerInterface interface, std::vector<std::unique_ptr<Node>> children,
           std::vector<std::vector<Target>> transitions, std::size_t initial);

protected:
  void enter(TickContext& tc) override;
  void exit(TickContext& tc) override;

private:
  friend class SwitchProcedure;
  void suspend_others(TickContext& tc, bool suspend);
  bool suspending_ = false;
};

/// An outcome condition of a concurrency container: all (child, outcome) pairs must hold.
struct Condition {
  std::size_t outcome = 0;
  std::vector<std::pair<std::size_t, std::size_t>> when;  ///< (child index, child outcome index)
};

class Concurrency final : public Container {
public:
  Concurrency(ContainerInterface interface, std::vector<std::unique_ptr<Node>> children,
              std::vector<Condition> conditions);

  [[nodiscard]] const std::vector<Condition>& conditions() const noexcept { return conditions_; }
  /// The outcome child `i` finished with, or none while it runs.
  [[nodiscard]] Outcome result(std::size_t i) const noexcept { return results_[i]; }
  void set_result(std::size_t i, Outcome o) noexcept { results_[i] = o; }

  void active_children(std::vector<Node*>& out) const override;

protected:
  void enter(TickContext& tc) override;
  [[nodiscard]] Outcome run(TickContext& tc) override;
  void exit(TickContext& tc) override;
  void reset_runtime() noexcept override;
  [[nodiscard]] Time schedule() const noexcept override;

private:
  friend class SwitchProcedure;
  [[nodiscard]] Outcome satisfied() const noexcept;
  std::vector<Condition> conditions_;
  std::vector<Outcome> results_;
};

}  // namespace tandem
