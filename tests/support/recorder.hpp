#pragma once
// Test support: an observer that keeps every event as plain data, and a scriptable state that
// records its lifecycle calls, so tests can pin the exact order FlexBE defines.

#include <deque>
#include <functional>
#include <memory>
#include <string>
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
};

class Recorder final : public Observer {
public:
  void on_event(const Event& e) override {
    events.push_back({e.kind, e.time, std::string(e.path), e.outcome, std::string(e.outcome_name), e.command,
                      e.accepted, std::string(e.message)});
  }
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
  std::vector<Recorded> events;
};

/// Shared log of lifecycle calls: "on_enter a", "execute a", ...
using CallLog = std::vector<std::string>;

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
    impl->create = [label, log, script](const Parameters&) {
      return std::make_unique<Scripted>(label, log, script);
    };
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

/// Ticks the behavior on a simulated clock until it ends or `limit` passes.
inline BehaviorStatus run_sim(Behavior& b, SimulatedClock& clock, Duration limit = std::chrono::seconds(60)) {
  return run(b, clock, clock.now() + limit);
}

}  // namespace tandem::testing
