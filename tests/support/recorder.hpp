#pragma once
// Test support: an observer that keeps every event as plain data, and a scriptable state that
// records its lifecycle calls, so tests can pin the exact order FlexBE defines.

#include <algorithm>
#include <deque>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "tandem/core.hpp"

namespace tandem::testing {

struct Recorded {
  EventKind kind;
  Time time;
  std::string path;
  int outcome;
  std::string outcome_name;
  CommandId command;
  bool accepted;
  std::string message;
  StateId state = 0;
  Autonomy autonomy = Autonomy::off;
  Severity severity = Severity::info;
  std::optional<Value> data{};
};

/// One line per event, short enough to compare whole sequences:
/// "entered /a", "exited /a done", "requested /a done", "feedback lock #3 refused: ...", ...
inline std::string describe(const Recorded& e) {
  const std::string outcome = e.outcome >= 0 ? " " + e.outcome_name : "";
  switch (e.kind) {
    case EventKind::behavior_started: return "started";
    case EventKind::behavior_finished: return "finished " + e.outcome_name;
    case EventKind::behavior_failed: return "failed " + e.path;
    case EventKind::behavior_preempted: return "preempted";
    case EventKind::entered: return "entered " + e.path;
    case EventKind::exited: return "exited " + e.path + outcome;
    case EventKind::outcome_requested: return "requested " + e.path + outcome;
    case EventKind::request_withdrawn: return "withdrawn " + e.path;
    case EventKind::outcome_held: return "held " + e.path + outcome;
    case EventKind::paused: return "paused";
    case EventKind::resumed: return "resumed";
    case EventKind::locked: return "locked " + e.path;
    case EventKind::unlocked: return "unlocked " + e.path;
    case EventKind::autonomy_changed: return "autonomy " + std::string(to_string(e.autonomy));
    case EventKind::feedback:
      return "feedback " + e.outcome_name + " #" + std::to_string(e.command) + (e.accepted ? " accepted" : " refused") +
             (e.accepted || e.message.empty() ? "" : ": " + e.message);
    case EventKind::log: return "log " + std::string(to_string(e.severity)) + " " + e.path + ": " + e.message;
    case EventKind::input_requested: return "input " + e.path + (e.data ? " " + e.data->dump() : "");
    case EventKind::telemetry: return "telemetry " + e.message + (e.data ? " " + e.data->dump() : "");
  }
  return "?";
}

/// A copy of `e` that outlives the call.
inline Recorded record(const Event& e) {
  Recorded r{e.kind,    e.time,     std::string(e.path),   e.outcome, std::string(e.outcome_name),
             e.command, e.accepted, std::string(e.message)};
  r.state = e.state;
  r.autonomy = e.autonomy;
  r.severity = e.severity;
  if (e.data) r.data = *e.data;
  return r;
}

class Recorder final : public Observer {
public:
  void on_event(const Event& e) override { events.push_back(record(e)); }
  [[nodiscard]] std::vector<Recorded> of(EventKind kind) const {
    std::vector<Recorded> out;
    for (const auto& e : events) {
      if (e.kind == kind) out.push_back(e);
    }
    return out;
  }
  /// "entered /a", "exited /a done", ... for the lifecycle events, in order.
  [[nodiscard]] std::vector<std::string> trace() const {
    std::vector<std::string> out;
    for (const auto& e : events) {
      if (e.kind == EventKind::entered) out.push_back("entered " + e.path);
      if (e.kind == EventKind::exited) {
        out.push_back("exited " + e.path + (e.outcome >= 0 ? " " + e.outcome_name : ""));
      }
    }
    return out;
  }
  /// The last feedback event, for checking whether a command was accepted and why not.
  [[nodiscard]] const Recorded* last_feedback() const {
    for (auto it = events.rbegin(); it != events.rend(); ++it) {
      if (it->kind == EventKind::feedback) return &*it;
    }
    return nullptr;
  }
  /// Every feedback event for command `id` (a test expects exactly one).
  [[nodiscard]] std::vector<Recorded> feedback_of(CommandId id) const {
    std::vector<Recorded> out;
    for (const auto& e : events) {
      if (e.kind == EventKind::feedback && e.command == id) out.push_back(e);
    }
    return out;
  }
  /// describe() of every event from index `from` on, in order.
  [[nodiscard]] std::vector<std::string> lines(std::size_t from = 0) const {
    std::vector<std::string> out;
    for (std::size_t i = from; i < events.size(); ++i) out.push_back(describe(events[i]));
    return out;
  }
  /// describe() of the events of the given kinds from index `from` on.
  [[nodiscard]] std::vector<std::string> lines_of(std::vector<EventKind> kinds, std::size_t from = 0) const {
    std::vector<std::string> out;
    for (std::size_t i = from; i < events.size(); ++i) {
      if (std::find(kinds.begin(), kinds.end(), events[i].kind) != kinds.end()) out.push_back(describe(events[i]));
    }
    return out;
  }
  [[nodiscard]] std::size_t mark() const noexcept { return events.size(); }
  std::vector<Recorded> events;
};

/// Shared log of lifecycle calls: "on_enter a", "execute a", ...
using CallLog = std::vector<std::string>;

/// The entries of `log` from index `from` on.
[[nodiscard]] inline CallLog since(const CallLog& log, std::size_t from) {
  return from >= log.size() ? CallLog{} : CallLog(log.begin() + static_cast<std::ptrdiff_t>(from), log.end());
}

/// Writes every event into a call log as "event <describe()>", so that lifecycle calls and events
/// can be compared as one sequence.
class Interleave final : public Observer {
public:
  explicit Interleave(std::shared_ptr<CallLog> log) : log_(std::move(log)) {}
  void on_event(const Event& e) override { log_->push_back("event " + describe(record(e))); }

private:
  std::shared_ptr<CallLog> log_;
};

/// How many entries of `log` equal `entry`.
[[nodiscard]] inline std::size_t count(const CallLog& log, const std::string& entry) {
  return static_cast<std::size_t>(std::count(log.begin(), log.end(), entry));
}

/// A state whose execute returns a scripted sequence of outcome names ("" = nothing this tick);
/// after the script it returns its last entry forever. Records every lifecycle call in `log`.
class Scripted final : public State {
public:
  Scripted(std::string label, std::shared_ptr<CallLog> log, std::vector<std::string> script)
      : label_(std::move(label)), log_(std::move(log)), script_(script.begin(), script.end()) {}

  static StateSpec spec_with(std::vector<std::string> outcomes) {
    StateSpec s;
    s.description = "returns scripted outcomes";
    s.outcomes = std::move(outcomes);
    return s;
  }
  /// An Implementation named `name` with the given outcomes, creating Scripted states.
  static std::shared_ptr<const Implementation> implementation(std::string name, std::vector<std::string> outcomes,
                                                              std::shared_ptr<CallLog> log,
                                                              std::vector<std::string> script, std::string label = "") {
    auto impl = std::make_shared<Implementation>();
    impl->name = name;
    impl->spec = spec_with(std::move(outcomes));
    if (label.empty()) label = name;
    impl->create = [label, log, script](const Parameters&) { return std::make_unique<Scripted>(label, log, script); };
    return impl;
  }

  void on_start(Context&) override { log_->push_back("on_start " + label_); }
  void on_enter(Context&) override { log_->push_back("on_enter " + label_); }
  Outcome execute(Context& ctx) override {
    log_->push_back("execute " + label_);
    std::string next = script_.empty() ? last_ : script_.front();
    if (!script_.empty()) {
      last_ = next;
      script_.pop_front();
    }
    return next.empty() ? Outcome::none() : ctx.outcome(next);
  }
  void on_exit(Context&) override { log_->push_back("on_exit " + label_); }
  void on_stop(Context&) override { log_->push_back("on_stop " + label_); }
  void on_pause(Context&) override { log_->push_back("on_pause " + label_); }
  void on_resume(Context&) override { log_->push_back("on_resume " + label_); }

private:
  std::string label_;
  std::shared_ptr<CallLog> log_;
  std::deque<std::string> script_;
  std::string last_;
};

/// Callbacks of a Probe; any of them may be left empty. `execute` defaults to "nothing yet".
struct Hooks {
  std::function<Outcome(Context&)> execute{};
  std::function<void(Context&)> on_start{}, on_enter{}, on_exit{}, on_stop{}, on_pause{}, on_resume{};
};

/// A state with a free declaration (keys, parameters) whose callbacks run the given hooks. It logs
/// its lifecycle calls in `log` exactly like Scripted, before running the hook.
class Probe final : public State {
public:
  Probe(std::string label, std::shared_ptr<CallLog> log, Hooks hooks)
      : label_(std::move(label)), log_(std::move(log)), hooks_(std::move(hooks)) {}

  static std::shared_ptr<const Implementation> implementation(std::string name, StateSpec spec,
                                                              std::shared_ptr<CallLog> log, Hooks hooks,
                                                              std::string label = "") {
    auto impl = std::make_shared<Implementation>();
    impl->name = name;
    impl->spec = std::move(spec);
    if (label.empty()) label = name;
    impl->create = [label, log, hooks](const Parameters&) { return std::make_unique<Probe>(label, log, hooks); };
    return impl;
  }

  void on_start(Context& ctx) override { call("on_start", hooks_.on_start, ctx); }
  void on_enter(Context& ctx) override { call("on_enter", hooks_.on_enter, ctx); }
  Outcome execute(Context& ctx) override {
    log_->push_back("execute " + label_);
    return hooks_.execute ? hooks_.execute(ctx) : Outcome::none();
  }
  void on_exit(Context& ctx) override { call("on_exit", hooks_.on_exit, ctx); }
  void on_stop(Context& ctx) override { call("on_stop", hooks_.on_stop, ctx); }
  void on_pause(Context& ctx) override { call("on_pause", hooks_.on_pause, ctx); }
  void on_resume(Context& ctx) override { call("on_resume", hooks_.on_resume, ctx); }

private:
  void call(const char* what, const std::function<void(Context&)>& hook, Context& ctx) {
    log_->push_back(std::string(what) + " " + label_);
    if (hook) hook(ctx);
  }
  std::string label_;
  std::shared_ptr<CallLog> log_;
  Hooks hooks_;
};

/// Ticks the behavior on a simulated clock until it ends or `limit` passes.
inline BehaviorStatus run_sim(Behavior& b, SimulatedClock& clock, Duration limit = std::chrono::seconds(60)) {
  return run(b, clock, clock.now() + limit);
}

/// A behavior under test with its recorder, call log and simulated clock, declared so that the
/// recorder outlives the behavior. `tick()` ticks at the current time and then advances the clock
/// by one period of the default rate (100 ms), so every 10 Hz state is due at every tick.
class Harness {
public:
  static constexpr Duration step = std::chrono::milliseconds(100);

  std::shared_ptr<CallLog> log = std::make_shared<CallLog>();
  Recorder rec;
  /// When set before start(), events are also written into `log` (see Interleave).
  bool interleaved = false;
  Interleave tee{log};
  SimulatedClock clock;
  std::unique_ptr<Behavior> behavior;

  /// A Scripted implementation named `name` (also its label in the call log).
  [[nodiscard]] std::shared_ptr<const Implementation> scripted(std::string name, std::vector<std::string> outcomes,
                                                               std::vector<std::string> script) const {
    return Scripted::implementation(std::move(name), std::move(outcomes), log, std::move(script));
  }
  [[nodiscard]] std::shared_ptr<const Implementation> probe(std::string name, StateSpec spec, Hooks hooks) const {
    return Probe::implementation(std::move(name), std::move(spec), log, std::move(hooks));
  }

  /// Builds the behavior, attaches the recorder and starts it (no tick yet).
  Behavior& start(std::unique_ptr<Container> root, BehaviorOptions options = {}) {
    behavior = std::make_unique<Behavior>(std::move(root), std::move(options));
    behavior->add_observer(rec);
    if (interleaved) behavior->add_observer(tee);
    behavior->start(clock.now());
    return *behavior;
  }
  BehaviorStatus tick() {
    const BehaviorStatus s = behavior->tick(clock.now());
    clock.advance(step);
    return s;
  }
  BehaviorStatus ticks(int n) {
    BehaviorStatus s = behavior->status();
    for (int i = 0; i < n; ++i) s = tick();
    return s;
  }
  /// Queues a command with a fresh id; it applies at the next tick. Returns the id.
  template <typename Action>
  CommandId send(Action action) {
    const CommandId id = next_id_++;
    behavior->submit(Command{id, std::move(action)});
    return id;
  }
  /// The only feedback for `id`: its accepted flag and message as "accepted" or "refused: <why>";
  /// "none" or "N feedback events" when there is not exactly one.
  [[nodiscard]] std::string feedback(CommandId id) const {
    const auto fb = rec.feedback_of(id);
    if (fb.empty()) return "none";
    if (fb.size() > 1) return std::to_string(fb.size()) + " feedback events";
    return fb.front().accepted ? "accepted" : "refused: " + fb.front().message;
  }
  [[nodiscard]] Node& node(std::string_view path) const {
    Node* n = behavior->find(path);
    if (!n) throw LogicError("test: no state at '" + std::string(path) + "'");
    return *n;
  }
  /// The paths of the active states (see Behavior::active_states).
  [[nodiscard]] std::vector<std::string> active() const {
    std::vector<std::string> out;
    for (const Node* n : behavior->active_states()) out.push_back(n->path());
    return out;
  }

private:
  CommandId next_id_ = 1;
};

}  // namespace tandem::testing
