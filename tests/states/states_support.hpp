#pragma once
// Test support for the generic states: one state of the library in a state machine of its own,
// run on a simulated clock, with every event kept (log severity and input requests included).

#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "support/recorder.hpp"
#include "tandem/states/generic.hpp"

namespace tandem::testing {

struct Seen {
  EventKind kind;
  Time time;
  std::string path;
  Severity severity;
  std::string message;
  int outcome;
  std::string outcome_name;
  std::optional<Value> data;
};

class Events final : public Observer {
 public:
  void on_event(const Event& e) override {
    all.push_back({e.kind, e.time, std::string(e.path), e.severity, std::string(e.message), e.outcome,
                   std::string(e.outcome_name), e.data ? std::optional<Value>(*e.data) : std::nullopt});
  }
  [[nodiscard]] std::vector<Seen> of(EventKind kind) const {
    std::vector<Seen> out;
    for (const auto& e : all) {
      if (e.kind == kind) out.push_back(e);
    }
    return out;
  }
  std::vector<Seen> all;
};

/// The generic states with small sandbox limits, so that limit tests run fast.
inline const StateRegistry& generic_library() {
  static const StateRegistry registry = [] {
    StateRegistry r;
    states::register_generic_states(r, {.limits = {.instructions = 200'000, .memory = 1024 * 1024}});
    return r;
  }();
  return registry;
}

/// One instantiation `state` of implementation `implementation`, alone in the root state machine:
/// each of its outcomes leads to the root outcome of the same name; the root's userdata holds
/// `userdata` and receives the state's output keys.
struct Single {
  Single(const std::string& implementation, const Parameters& parameters,
         std::vector<std::pair<std::string, Value>> userdata = {}, Options options = {},
         BehaviorOptions behavior_options = {}) {
    const auto impl = generic_library().at(implementation);
    const StateSpec spec =
        impl->instance_spec(Parameters::resolve("test state (" + implementation + ")", impl->spec, parameters));
    for (const auto& o : spec.outcomes) options.transitions.emplace_back(o, o);
    StateMachineBuilder b;
    b.outcomes(spec.outcomes);
    std::vector<std::string> outputs;
    for (const auto& k : spec.output_keys) {
      bool remapped = false;
      for (const auto& [own, outer] : options.remapping) {
        if (own == k.name) {
          outputs.push_back(outer);
          remapped = true;
        }
      }
      if (!remapped) outputs.push_back(k.name);
    }
    b.output_keys(outputs);
    for (auto& [k, v] : userdata) b.userdata(k, v);
    b.add("state", impl, parameters, std::move(options));
    behavior = std::make_unique<Behavior>(b.build(), std::move(behavior_options));
    behavior->add_observer(events);
  }

  /// Runs until the behavior ends, nothing is scheduled, or `limit` of simulated time has passed.
  BehaviorStatus run_for(Duration limit = std::chrono::seconds(60)) {
    return run(*behavior, clock, clock.now() + limit);
  }
  /// The value of root key `key` (nullptr when undefined).
  [[nodiscard]] const Value* key(const std::string& name) const { return behavior->userdata_of("/", name); }
  void submit(decltype(Command::action) action) { behavior->submit(Command{++last_id_, std::move(action)}); }
  [[nodiscard]] std::vector<std::string> logs() const {
    std::vector<std::string> out;
    for (const auto& e : events.of(EventKind::log))
      out.push_back(std::string(to_string(e.severity)) + ": " + e.message);
    return out;
  }

  Events events;
  SimulatedClock clock;
  std::unique_ptr<Behavior> behavior;

 private:
  CommandId last_id_ = 0;
};

}  // namespace tandem::testing
