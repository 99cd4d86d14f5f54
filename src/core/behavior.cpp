#include "tandem/core/behavior.hpp"

#include <algorithm>

namespace tandem {

namespace {

/// What a failure says when a state threw something that carries no message.
constexpr std::string_view not_std_exception = "threw something that is not a std::exception";

std::string child_path(const std::string& parent, const std::string& name) {
  return parent == "/" ? "/" + name : parent + "/" + name;
}

std::string join_paths(const std::vector<Node*>& nodes) {
  std::string out;
  for (const Node* n : nodes) out += (out.empty() ? "" : ", ") + n->path();
  return out;
}

}  // namespace

Behavior::Behavior(std::unique_ptr<Container> root, BehaviorOptions options)
    : name_(std::move(options.name)),
      owner_(std::move(options.owner)),
      root_(std::move(root)),
      inputs_(std::move(options.inputs)),
      autonomy_(options.autonomy) {
  if (!root_) throw LogicError("a behavior needs a root container");
  index(*root_, nullptr, "/");
  bind(*root_, nullptr);
  for (auto& [key, value] : inputs_) {
    const auto& ins = root_->input_keys();
    const bool declared = std::find(ins.begin(), ins.end(), key) != ins.end() || root_->userdata().find(key);
    if (!declared) {
      throw LogicError("behavior '" + name_ + "' has no input key '" + key +
                       "': declare it as an input key or give it a default");
    }
    root_->userdata().set(key, value);
  }
  for (const auto& path : options.breakpoints) {
    Node* n = find(path);
    if (!n) throw LogicError("breakpoint at '" + path + "': behavior '" + name_ + "' has no state at that path");
    n->set_breakpoint(true);
  }
}

Behavior::~Behavior() {
  if (status_ == BehaviorStatus::running) stop();
}

void Behavior::index(Node& node, Container* parent, std::string path) {
  node.assign_path(parent, std::move(path));
  if (!by_path_.emplace(node.path(), &node).second) {
    throw LogicError(node.path(), "two states have this path: give siblings distinct names");
  }
  if (auto [it, inserted] = by_id_.emplace(node.id(), &node); !inserted) {
    throw LogicError(node.path(), "its id collides with the id of " + it->second->path() + ": rename one of them");
  }
  if (node.is_container()) {
    auto& c = static_cast<Container&>(node);
    for (std::size_t i = 0; i < c.size(); ++i) index(c.child(i), &c, child_path(c.path(), c.child(i).name()));
  }
}

void Behavior::bind(Container& container, Container* /*parent*/) {
  Userdata& scope = container.userdata();
  for (const auto& key : container.input_keys()) scope.slot_of(key);
  for (const auto& key : container.output_keys()) scope.slot_of(key);
  for (std::size_t i = 0; i < container.size(); ++i) {
    Node& child = container.child(i);
    if (child.is_container()) {
      auto& inner = static_cast<Container&>(child);
      for (const auto& key : inner.input_keys()) scope.slot_of(inner.remapped(key));
      for (const auto& key : inner.output_keys()) scope.slot_of(inner.remapped(key));
      bind(inner, &container);
      continue;
    }
    auto& leaf = static_cast<Leaf&>(child);
    std::vector<Leaf::Binding> bindings;
    const auto binding_for = [&](const std::string& key) -> Leaf::Binding& {
      for (auto& b : bindings) {
        if (b.key == key) return b;
      }
      bindings.push_back({key, &scope, scope.slot_of(leaf.remapped(key)), false, false});
      return bindings.back();
    };
    for (const auto& key : leaf.input_keys()) binding_for(key).readable = true;
    for (const auto& key : leaf.output_keys()) binding_for(key).writable = true;
    leaf.bind(std::move(bindings));
  }
}

void Behavior::set_initial_autonomy(Autonomy level) {
  if (status_ != BehaviorStatus::idle)
    throw LogicError("behavior '" + name_ + "' runs: change its autonomy by command");
  autonomy_ = level;
}

void Behavior::add_observer(Observer& observer) {
  observers_.push_back(&observer);
}

void Behavior::remove_observer(const Observer& observer) {
  observers_.erase(std::remove(observers_.begin(), observers_.end(), &observer), observers_.end());
}

void Behavior::emit(const Event& event) const {
  for (Observer* o : observers_) o->on_event(event);
}

void Behavior::log(Severity severity, std::string_view path, std::string_view message) const {
  Event e;
  e.kind = EventKind::log;
  e.time = now_;
  e.path = path;
  e.state = path.empty() ? 0 : state_id_of(path);
  e.severity = severity;
  e.message = message;
  emit(e);
}

void Behavior::start(Time now) {
  if (status_ != BehaviorStatus::idle) throw LogicError("behavior '" + name_ + "' was already started");
  now_ = now;
  status_ = BehaviorStatus::running;
  try {
    root_->start(*this);
  } catch (const std::exception& e) {
    const auto* err = dynamic_cast<const Error*>(&e);
    const std::string path = err && !err->path().empty() ? err->path() : (current_ ? current_->path() : "/");
    fail(path, err && !err->path().empty() ? e.what() : path + ": on_start failed: " + e.what());
    return;
  } catch (...) {
    const std::string path = current_ ? current_->path() : "/";
    fail(path, path + ": on_start failed: " + std::string(not_std_exception));
    return;
  }
  Event e;
  e.kind = EventKind::behavior_started;
  e.time = now;
  e.message = name_;
  emit(e);
  root_->activate(now);
}

void Behavior::submit(Command command) {
  commands_.push_back(std::move(command));
  if (status_ != BehaviorStatus::idle && status_ != BehaviorStatus::running) refuse_pending();
}

void Behavior::refuse_pending() {
  if (commands_.empty()) return;
  std::vector<Command> pending;
  pending.swap(commands_);
  const std::string why = "the behavior has ended (" + std::string(to_string(status_)) + ")";
  for (const Command& c : pending) feedback(c, false, why);
}

BehaviorStatus Behavior::tick(Time now) {
  now_ = now;
  if (status_ != BehaviorStatus::running) {
    refuse_pending();
    return status_;
  }
  // Commands apply at the tick boundary, in the order they arrived. One that an observer submits
  // meanwhile waits for the next tick (and cannot invalidate the one being applied).
  if (!commands_.empty()) {
    std::vector<Command> pending;
    pending.swap(commands_);
    for (const Command& c : pending) apply(c);
  }
  TickContext tc{*this, now, preempting_};
  try {
    const Outcome o = root_->tick(tc);
    if (o.is_preempted()) {
      status_ = BehaviorStatus::preempted;
      Event e;
      e.kind = EventKind::behavior_preempted;
      e.time = now;
      emit(e);
      stop();
    } else if (o) {
      finish(o);
    }
  } catch (const std::exception& e) {
    // Nothing a state does takes the engine down: the behavior fails, naming the state.
    const auto* err = dynamic_cast<const Error*>(&e);
    if (err && !err->path().empty()) {
      fail(err->path(), e.what());
    } else {
      const std::string path = current_ ? current_->path() : "/";
      fail(path, path + ": " + e.what());
    }
  } catch (...) {
    const std::string path = current_ ? current_->path() : "/";
    fail(path, path + ": " + std::string(not_std_exception));
  }
  // Commands an observer submitted during the last tick get their answer too.
  if (status_ != BehaviorStatus::running) refuse_pending();
  return status_;
}

Time Behavior::next_due() const noexcept {
  if (status_ != BehaviorStatus::running) return Time::max();
  if (!commands_.empty() || preempting_) return now_;
  return root_->next_due();
}

void Behavior::finish(Outcome outcome) {
  status_ = BehaviorStatus::finished;
  outcome_ = root_->outcomes()[outcome.index()];
  Event e;
  e.kind = EventKind::behavior_finished;
  e.time = now_;
  e.outcome = outcome.wire_index();
  e.outcome_name = outcome_;
  emit(e);
  stop();
}

void Behavior::fail(std::string path, std::string message) {
  status_ = BehaviorStatus::failed;
  failure_path_ = std::move(path);
  failure_ = std::move(message);
  Event e;
  e.kind = EventKind::behavior_failed;
  e.time = now_;
  e.path = failure_path_;
  e.state = state_id_of(failure_path_);
  e.severity = Severity::error;
  e.message = failure_;
  emit(e);
  stop();
}

void Behavior::stop() {
  if (stopped_ || status_ == BehaviorStatus::idle) return;
  stopped_ = true;
  if (status_ == BehaviorStatus::running) status_ = BehaviorStatus::preempted;
  root_->stop(*this);
}

Node* Behavior::find(std::string_view path) const noexcept {
  const auto it = by_path_.find(path);
  return it == by_path_.end() ? nullptr : it->second;
}

Node* Behavior::find(StateId id) const noexcept {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : it->second;
}

std::vector<Node*> Behavior::active_nodes() const {
  std::vector<Node*> out;
  if (!root_->active()) return out;
  out.push_back(root_.get());
  for (std::size_t i = 0; i < out.size(); ++i) out[i]->active_children(out);
  return out;
}

std::vector<Node*> Behavior::active_states() const {
  std::vector<Node*> out;
  std::vector<Node*> children;
  for (Node* n : active_nodes()) {
    children.clear();
    n->active_children(children);
    if (children.empty()) out.push_back(n);
  }
  return out;
}

const Value* Behavior::userdata_of(std::string_view path, std::string_view key) const {
  const Node* n = find(path);
  if (!n) throw LogicError("there is no state at '" + std::string(path) + "' in behavior '" + name_ + "'");
  if (n->is_container()) return static_cast<const Container*>(n)->userdata().get(key);
  return n->parent()->userdata().get(n->remapped(key));
}

std::vector<std::pair<std::string, Value>> Behavior::outputs() const {
  std::vector<std::pair<std::string, Value>> out;
  for (const auto& key : root_->output_keys()) {
    if (const Value* v = root_->userdata().get(key)) out.emplace_back(key, *v);
  }
  return out;
}

// ---- commands ----

void Behavior::feedback(const Command& command, bool accepted, std::string_view message) {
  Event e;
  e.kind = EventKind::feedback;
  e.time = now_;
  e.command = command.id;
  e.accepted = accepted;
  e.message = message;
  e.outcome_name = name_of(command);
  emit(e);
}

Node* Behavior::target_of(const std::string& path, std::string& error, bool require_active) const {
  if (path.empty()) {
    const auto states = active_states();
    if (states.size() == 1) return states.front();
    error = states.empty() ? "no state is active"
                           : "several states are active (" + join_paths(states) + "): name the one you mean";
    return nullptr;
  }
  Node* n = find(path);
  if (!n) {
    error = "there is no state at '" + path + "'";
    return nullptr;
  }
  if (require_active && !n->active()) {
    error = "'" + path + "' is not active";
    return nullptr;
  }
  return n;
}

void Behavior::apply(const Command& command) {
  struct Visitor {
    Behavior& b;
    const Command& command;
    mutable std::string error;

    void refuse(std::string_view why) const { b.feedback(command, false, why); }
    void accept(std::string_view what = {}) const { b.feedback(command, true, what); }
    void wake_all() const {
      for (Node* n : b.active_nodes()) n->wake(b.now_);
    }

    void operator()(const command::SetAutonomy& c) const {
      b.autonomy_ = c.level;
      Event e;
      e.kind = EventKind::autonomy_changed;
      e.time = b.now_;
      e.autonomy = c.level;
      b.emit(e);
      wake_all();  // a pending request may pass the gate now
      accept();
    }
    void operator()(const command::Confirm& c) const {
      Node* n = nullptr;
      if (c.path.empty()) {
        std::vector<Node*> pending;
        for (Node* a : b.active_nodes()) {
          if (a->requested()) pending.push_back(a);
        }
        if (pending.empty()) return refuse("no outcome request is pending");
        if (pending.size() > 1) {
          return refuse("several outcome requests are pending (" + join_paths(pending) + "): name the state");
        }
        n = pending.front();
      } else if (!(n = b.target_of(c.path, error, true))) {
        return refuse(error);
      }
      if (!n->requested()) return refuse("'" + n->path() + "' has no pending outcome request");
      const std::string& requested = n->outcomes()[n->requested().index()];
      if (!c.outcome.empty() && c.outcome != requested) {
        return refuse("the request of '" + n->path() + "' is now '" + requested + "', not '" + c.outcome + "'");
      }
      n->force(n->requested());
      n->wake(b.now_);
      accept(requested);
    }
    void operator()(const command::Force& c) const {
      Node* n = b.target_of(c.path, error, true);
      if (!n) return refuse(error);
      const auto i = n->outcome_index(c.outcome);
      if (!i) {
        std::string known;
        for (const auto& o : n->outcomes()) known += (known.empty() ? "" : ", ") + o;
        return refuse("'" + n->path() + "' has no outcome '" + c.outcome + "' (its outcomes: " + known + ")");
      }
      n->force(Outcome(*i));
      n->wake(b.now_);
      accept(n->path());
    }
    void operator()(const command::Lock& c) const {
      Node* n = b.target_of(c.path, error, true);
      if (!n) return refuse(error);
      if (n->locked()) return refuse("'" + n->path() + "' is already locked");
      n->set_locked(true);
      Event e;
      e.kind = EventKind::locked;
      e.time = b.now_;
      e.state = n->id();
      e.path = n->path();
      b.emit(e);
      accept(n->path());
    }
    void operator()(const command::Unlock& c) const {
      Node* n = nullptr;
      if (c.path.empty()) {
        std::vector<Node*> locked;
        for (Node* a : b.active_nodes()) {
          if (a->locked()) locked.push_back(a);
        }
        if (locked.empty()) return refuse("nothing is locked");
        if (locked.size() > 1) return refuse("several states are locked (" + join_paths(locked) + "): name one");
        n = locked.front();
      } else if (!(n = b.target_of(c.path, error, false))) {
        return refuse(error);
      }
      if (!n->locked()) return refuse("'" + n->path() + "' is not locked");
      n->set_locked(false);
      n->wake(b.now_);
      Event e;
      e.kind = EventKind::unlocked;
      e.time = b.now_;
      e.state = n->id();
      e.path = n->path();
      b.emit(e);
      accept(n->path());
    }
    void operator()(const command::Pause&) const {
      if (b.paused_) return refuse("the behavior is already paused");
      b.paused_ = true;
      b.root_->suspend(b);
      Event e;
      e.kind = EventKind::paused;
      e.time = b.now_;
      b.emit(e);
      accept();
    }
    void operator()(const command::Resume&) const {
      if (!b.paused_) return refuse("the behavior is not paused");
      b.paused_ = false;
      b.root_->unsuspend(b, b.now_);
      Event e;
      e.kind = EventKind::resumed;
      e.time = b.now_;
      b.emit(e);
      accept();
    }
    void operator()(const command::Repeat& c) const {
      Node* n = b.target_of(c.path, error, true);
      if (!n) return refuse(error);
      n->request_repeat();
      n->wake(b.now_);
      accept(n->path());
    }
    void operator()(const command::Preempt&) const {
      b.preempting_ = true;
      accept();
    }
    void operator()(const command::SetBreakpoint& c) const {
      Node* n = b.find(c.path);
      if (!n) return refuse("there is no state at '" + c.path + "'");
      n->set_breakpoint(c.enabled);
      accept(n->path());
    }
    void operator()(const command::AnswerInput& c) const {
      Node* n = b.target_of(c.path, error, true);
      if (!n) return refuse(error);
      auto* leaf = n->is_container() ? nullptr : static_cast<Leaf*>(n);
      if (!leaf || !leaf->input_request()) return refuse("'" + n->path() + "' is not waiting for operator input");
      leaf->set_answer(c.value);
      leaf->set_input_request(std::nullopt);
      leaf->wake(b.now_);
      accept(n->path());
    }
  };
  std::visit(Visitor{*this, command, {}}, command.action);
}

BehaviorStatus run(Behavior& behavior, Clock& clock, Time limit) {
  if (behavior.status() == BehaviorStatus::idle) behavior.start(clock.now());
  while (behavior.running()) {
    behavior.tick(clock.now());
    if (!behavior.running()) break;
    const Time next = behavior.next_due();
    if (next == Time::max() || next > limit) {
      if (limit != Time::max()) clock.sleep_until(limit);
      break;  // nothing is scheduled: only the operator can move the behavior on
    }
    clock.sleep_until(next);
  }
  return behavior.status();
}

}  // namespace tandem
