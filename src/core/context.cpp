#include "tandem/core/behavior.hpp"
#include "tandem/core/node.hpp"
#include "tandem/core/state.hpp"

namespace tandem {

const std::string& Context::path() const noexcept {
  return leaf_->path();
}
Time Context::now() const noexcept {
  return behavior_->now();
}
const Parameters& Context::parameters() const noexcept {
  return leaf_->parameters();
}

const Value* Context::find(std::string_view key) const {
  const Leaf::Binding* b = leaf_->binding(key);
  if (!b || !b->readable) {
    throw RuntimeError(path(), "reads userdata key '" + std::string(key) +
                                   "', which its implementation does not declare as an input key");
  }
  const Userdata::Slot& slot = b->scope->slot(b->slot);
  return slot.defined ? &slot.value : nullptr;
}

const Value& Context::get(std::string_view key) const {
  if (const Value* v = find(key)) return *v;
  const std::string_view outer = leaf_->remapped(key);
  throw RuntimeError(path(), "input key '" + std::string(key) + "'" +
                                 (outer == key ? "" : " (container key '" + std::string(outer) + "')") +
                                 " has no value: no state wrote it before and it has no default");
}

void Context::set(std::string_view key, Value value) {
  const Leaf::Binding* b = leaf_->binding(key);
  if (!b || !b->writable) {
    throw RuntimeError(path(), "writes userdata key '" + std::string(key) + "', which is " +
                                   (b ? "an input-only key: input keys are read-only"
                                      : "not declared as an output key of its implementation"));
  }
  Userdata::Slot& slot = b->scope->slot(b->slot);
  slot.value = std::move(value);
  slot.defined = true;
}

Outcome Context::outcome(std::string_view name) const {
  if (auto i = leaf_->outcome_index(name)) return Outcome(*i);
  throw LogicError(path(), "has no outcome '" + std::string(name) + "'");
}

void Context::log(Severity severity, std::string_view message) const {
  behavior_->log(severity, path(), message);
}

void Context::request_input(const Value& request) const {
  leaf_->set_input_request(request);
  Event e;
  e.kind = EventKind::input_requested;
  e.time = behavior_->now();
  e.state = leaf_->id();
  e.path = leaf_->path();
  e.data = &request;
  behavior_->emit(e);
}

void Context::publish(std::string_view topic, const Value& data) const {
  Event e;
  e.kind = EventKind::telemetry;
  e.time = behavior_->now();
  e.state = leaf_->id();
  e.path = leaf_->path();
  e.message = topic;
  e.data = &data;
  behavior_->emit(e);
}

std::optional<Value> Context::take_answer() const {
  return leaf_->take_answer();
}

}  // namespace tandem
