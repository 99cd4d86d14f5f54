#include "tandem/core/behavior.hpp"
#include "tandem/core/node.hpp"

#include <optional>

namespace tandem {

Leaf::Leaf(std::shared_ptr<const Implementation> implementation, Parameters parameters)
    : Node(NodeKind::state), implementation_(std::move(implementation)), parameters_(std::move(parameters)) {
  // The declaration was validated where it was made (implementation_of, StateRegistry::add): only
  // what `specialize` gives for these parameters is new, and only that is validated again.
  std::optional<StateSpec> specialized;
  if (implementation_->specialize) {
    specialized = implementation_->specialize(parameters_);
    validate_spec(implementation_->name, *specialized);
  }
  const StateSpec& spec = specialized ? *specialized : implementation_->spec;
  outcomes_ = spec.outcomes;
  for (const auto& k : spec.input_keys) inputs_.push_back(k.name);
  for (const auto& k : spec.output_keys) outputs_.push_back(k.name);
  state_ = implementation_->create(parameters_);
  if (!state_) throw LogicError("the factory of state implementation '" + implementation_->name + "' returned nothing");
}

const Leaf::Binding* Leaf::binding(std::string_view key) const noexcept {
  for (const auto& b : bindings_) {
    if (b.key == key) return &b;
  }
  return nullptr;
}

void Leaf::start(Behavior& behavior) {
  Context ctx(*this, behavior);
  behavior.set_current(this);
  state_->on_start(ctx);
}

void Leaf::stop(Behavior& behavior) {
  if (!state_) return;  // moved into a newer version by a switch: it stops there
  Context ctx(*this, behavior);
  behavior.set_current(this);
  try {
    state_->on_stop(ctx);
  } catch (const std::exception& e) {
    behavior.log(Severity::error, path(), std::string("on_stop failed: ") + e.what());
  } catch (...) {
    behavior.log(Severity::error, path(), "on_stop failed: threw something that is not a std::exception");
  }
}

void Leaf::enter(TickContext& tc) {
  next_due_ = tc.now;
  Context ctx(*this, tc.behavior);
  tc.behavior.set_current(this);
  state_->on_enter(ctx);
  emit(tc, EventKind::entered);
}

Outcome Leaf::run(TickContext& tc) {
  Context ctx(*this, tc.behavior);
  tc.behavior.set_current(this);
  const Outcome o = state_->execute(ctx);
  next_due_ += period();
  if (next_due_ <= tc.now) next_due_ = tc.now + period();  // fell behind: do not burst to catch up
  if (o.is_preempted()) {
    throw LogicError(path(), "execute returned 'preempted', which only a preempt command may produce");
  }
  if (o && o.index() >= outcomes_.size()) {
    throw LogicError(path(), "execute returned outcome index " + std::to_string(o.index()) + ", but '" +
                                 implementation_->name + "' declares " + std::to_string(outcomes_.size()) +
                                 " outcome(s)");
  }
  return o;
}

void Leaf::exit(TickContext& tc) {
  Context ctx(*this, tc.behavior);
  tc.behavior.set_current(this);
  state_->on_exit(ctx);
}

void Leaf::pause_hook(Behavior& behavior, bool pause, bool edge) {
  if (!edge || entering()) return;  // a state not yet entered is neither paused nor resumed
  Context ctx(*this, behavior);
  behavior.set_current(this);
  if (pause) {
    state_->on_pause(ctx);
  } else {
    state_->on_resume(ctx);
  }
}

void Leaf::reset_runtime() noexcept {
  next_due_ = Time::max();
  input_request_.reset();
  answer_.reset();
}

}  // namespace tandem
