#pragma once
// A state implementation (paper, Section IV): the robot's capability behind a uniform lifecycle.
// Subclasses declare their interface with `static StateSpec spec()` and are registered by name
// (see registry.hpp). `execute` must return quickly: long actions run asynchronously and are polled.

#include <optional>
#include <string>
#include <string_view>

#include "tandem/core/clock.hpp"
#include "tandem/core/error.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/outcome.hpp"
#include "tandem/core/parameters.hpp"
#include "tandem/core/value.hpp"

namespace tandem {

class Behavior;
class Leaf;

/// What a state sees of the behavior while one of its callbacks runs: its userdata keys (through
/// the instantiation's remapping), its parameters, the clock, the log and the operator.
class Context {
public:
  Context(Leaf& leaf, Behavior& behavior) noexcept : leaf_(&leaf), behavior_(&behavior) {}

  [[nodiscard]] const std::string& path() const noexcept;
  [[nodiscard]] Time now() const noexcept;
  [[nodiscard]] const Parameters& parameters() const noexcept;
  template <typename T>
  [[nodiscard]] T param(std::string_view name) const {
    try {
      return parameters().get<T>(name);
    } catch (const LogicError& e) {
      throw RuntimeError(path(), e.what());
    }
  }

  /// The value of input key `key`. Throws RuntimeError naming the state and the key when the key is
  /// not a declared input key or holds no value yet.
  [[nodiscard]] const Value& get(std::string_view key) const;
  /// The value of input key `key`, or nullptr when it holds no value; throws when not declared.
  [[nodiscard]] const Value* find(std::string_view key) const;
  template <typename T>
  [[nodiscard]] T input(std::string_view key) const {
    const Value& v = get(key);
    try {
      return v.get<T>();
    } catch (const nlohmann::json::exception&) {
      throw RuntimeError(path(), "input key '" + std::string(key) + "' holds " + type_name(v) + " " + v.dump() +
                                     ", which does not convert to the type this state reads");
    }
  }
  /// Writes output key `key`. Throws RuntimeError naming the state and the key when the key is not a
  /// declared output key (an input-only key is read-only).
  void set(std::string_view key, Value value);

  /// The outcome called `name`; throws LogicError when the state does not declare it.
  [[nodiscard]] Outcome outcome(std::string_view name) const;

  void log(Severity severity, std::string_view message) const;

  /// Publishes the latest value of a telemetry topic ("sim/robot"): what the robot's capabilities
  /// want operators to see besides the behavior. Observers decide what goes on the link and how
  /// often (the onboard sends each topic at most at its telemetry rate, always the latest value).
  void publish(std::string_view topic, const Value& data) const;

  /// Asks the operator for data (an input state). The answer arrives through `take_answer()`.
  void request_input(const Value& request) const;
  /// The operator's answer to the last request, once; nullopt while none has arrived.
  [[nodiscard]] std::optional<Value> take_answer() const;

private:
  Leaf* leaf_;
  Behavior* behavior_;
};

class State {
public:
  State() = default;
  State(const State&) = delete;
  State& operator=(const State&) = delete;
  virtual ~State() = default;

  /// Once for every state of the behavior, when the behavior starts.
  virtual void on_start(Context& /*ctx*/) {}
  /// On the first tick after the state became active (and again after a repeat).
  virtual void on_enter(Context& /*ctx*/) {}
  /// On every tick while active; an outcome ends the state (subject to lock and autonomy).
  [[nodiscard]] virtual Outcome execute(Context& ctx) = 0;
  /// When its outcome is taken, and on repeat. Not on preempt: on_stop follows then.
  virtual void on_exit(Context& /*ctx*/) {}
  /// Once for every state when the behavior ends: finished, failed or preempted.
  virtual void on_stop(Context& /*ctx*/) {}
  virtual void on_pause(Context& /*ctx*/) {}
  virtual void on_resume(Context& /*ctx*/) {}
};

}  // namespace tandem
