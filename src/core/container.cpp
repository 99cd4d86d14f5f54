// Containers: state machine, priority and concurrency (DESIGN.md section 3, "Containers").

#include "tandem/core/behavior.hpp"
#include "tandem/core/node.hpp"

namespace tandem {

// ---- Container ----

Container::Container(NodeKind kind, ContainerInterface interface, std::vector<std::unique_ptr<Node>> children)
    : Node(kind), interface_(std::move(interface)), children_(std::move(children)) {
  for (const auto& [key, value] : interface_.userdata) userdata_.set(key, value);
}

std::optional<std::size_t> Container::child_index(std::string_view name) const noexcept {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i]->name() == name) return i;
  }
  return std::nullopt;
}

std::unique_ptr<Node> Container::replace_child(std::size_t i, std::unique_ptr<Node> node) {
  std::swap(children_[i], node);
  return node;
}

void Container::start(Behavior& behavior) {
  for (auto& c : children_) c->start(behavior);
}

void Container::stop(Behavior& behavior) {
  for (auto& c : children_) c->stop(behavior);
}

void Container::enter(TickContext& /*tc*/) {
  // Copy semantics at the container boundary: the container works on its own userdata and hands
  // its output keys back when it is left (its children bind to its slots directly).
  if (Container* p = parent()) {
    for (const auto& key : interface_.input_keys) {
      if (const Value* v = p->userdata().get(remapped(key))) userdata_.set(key, *v);
    }
  }
}

void Container::exit(TickContext& /*tc*/) {
  if (Container* p = parent()) {
    for (const auto& key : interface_.output_keys) {
      if (const Value* v = userdata_.get(key)) p->userdata().set(remapped(key), *v);
    }
  }
}

void Container::pause_hook(Behavior& behavior, bool pause, bool /*edge*/) {
  std::vector<Node*> active;
  active_children(active);
  for (Node* c : active) {
    if (pause) {
      c->suspend(behavior);
    } else {
      c->unsuspend(behavior, behavior.now());
    }
  }
}

// ---- StateMachine ----

StateMachine::StateMachine(ContainerInterface interface, std::vector<std::unique_ptr<Node>> children,
                           std::vector<std::vector<Target>> transitions, std::size_t initial, NodeKind kind)
    : Container(kind, std::move(interface), std::move(children)),
      transitions_(std::move(transitions)),
      initial_(initial) {}

void StateMachine::enter(TickContext& tc) {
  Container::enter(tc);
  emit(tc, EventKind::entered);
  reached_ = Outcome::none();
  active_ = static_cast<std::int32_t>(initial_);
  children_[initial_]->activate(tc.now);
}

Outcome StateMachine::run(TickContext& tc) {
  if (active_ < 0) return reached_;  // still waiting on the container's outcome (autonomy gate)
  Node& child = *children_[static_cast<std::size_t>(active_)];
  if (!tc.preempt && !child.due(tc.now)) return Outcome::none();
  const Outcome o = child.tick(tc);
  if (!o || o.is_preempted()) return o;
  const Target& t = transitions_[static_cast<std::size_t>(active_)][o.index()];
  if (t.sibling >= 0) {
    active_ = t.sibling;
    children_[static_cast<std::size_t>(active_)]->activate(tc.now);
    return Outcome::none();
  }
  if (t.outcome < 0) {
    throw LogicError(child.path(), "outcome '" + child.outcomes()[o.index()] + "' is not connected to anything");
  }
  active_ = -1;
  reached_ = Outcome(static_cast<std::size_t>(t.outcome));
  return reached_;
}

void StateMachine::exit(TickContext& tc) {
  if (Node* c = active_child()) c->leave(tc);
  active_ = -1;
  Container::exit(tc);
}

void StateMachine::reset_runtime() noexcept {
  active_ = -1;
  reached_ = Outcome::none();
}

Time StateMachine::schedule() const noexcept {
  if (const Node* c = active_child()) return c->next_due();
  return Time::max();
}

void StateMachine::active_children(std::vector<Node*>& out) const {
  if (Node* c = active_child(); c && c->active()) out.push_back(c);
}

// ---- Priority ----

Priority::Priority(ContainerInterface interface, std::vector<std::unique_ptr<Node>> children,
                   std::vector<std::vector<Target>> transitions, std::size_t initial)
    : StateMachine(std::move(interface), std::move(children), std::move(transitions), initial, NodeKind::priority) {}

void Priority::enter(TickContext& tc) {
  StateMachine::enter(tc);
  suspend_others(tc, true);
}

void Priority::exit(TickContext& tc) {
  StateMachine::exit(tc);
  suspend_others(tc, false);
}

void Priority::suspend_others(TickContext& tc, bool suspend) {
  if (suspending_ == suspend) return;
  suspending_ = suspend;
  const Node* branch = this;
  for (Container* c = parent(); c != nullptr; branch = c, c = c->parent()) {
    if (c->kind() != NodeKind::concurrency) continue;
    for (std::size_t i = 0; i < c->size(); ++i) {
      Node& other = c->child(i);
      if (&other == branch) continue;
      if (suspend) {
        other.suspend(tc.behavior);
      } else {
        other.unsuspend(tc.behavior, tc.now);
      }
    }
  }
}

// ---- Concurrency ----

Concurrency::Concurrency(ContainerInterface interface, std::vector<std::unique_ptr<Node>> children,
                         std::vector<Condition> conditions)
    : Container(NodeKind::concurrency, std::move(interface), std::move(children)),
      conditions_(std::move(conditions)),
      results_(children_.size()) {}

void Concurrency::enter(TickContext& tc) {
  Container::enter(tc);
  emit(tc, EventKind::entered);
  reached_ = Outcome::none();
  std::fill(results_.begin(), results_.end(), Outcome::none());
  for (auto& c : children_) c->activate(tc.now);
}

Outcome Concurrency::run(TickContext& tc) {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    Node& child = *children_[i];
    if (results_[i] || !child.active()) continue;  // a finished child is not ticked again
    if (!tc.preempt && !child.due(tc.now)) continue;
    const Outcome o = child.tick(tc);
    if (o && !o.is_preempted()) results_[i] = o;
  }
  if (tc.preempt) return Outcome::preempted();
  if (const Outcome o = satisfied()) return o;
  const bool all_finished = std::all_of(results_.begin(), results_.end(), [](Outcome r) { return r.has_value(); });
  if (all_finished) {
    std::string finished;
    for (std::size_t i = 0; i < children_.size(); ++i) {
      finished +=
          (finished.empty() ? "" : ", ") + children_[i]->name() + ": " + children_[i]->outcomes()[results_[i].index()];
    }
    throw RuntimeError(path(), "every child finished (" + finished +
                                   ") but no outcome condition matches: add a condition for this case");
  }
  return Outcome::none();
}

Outcome Concurrency::satisfied() const noexcept {
  for (const Condition& c : conditions_) {
    const bool holds = std::all_of(c.when.begin(), c.when.end(), [&](const auto& w) {
      return results_[w.first] && results_[w.first].index() == w.second;
    });
    if (holds) return Outcome(c.outcome);
  }
  return Outcome::none();
}

void Concurrency::exit(TickContext& tc) {
  for (auto& c : children_) c->leave(tc);  // leaving the container exits the children still running
  Container::exit(tc);
}

void Concurrency::reset_runtime() noexcept {
  std::fill(results_.begin(), results_.end(), Outcome::none());
}

Time Concurrency::schedule() const noexcept {
  Time t = Time::max();
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (!results_[i] && children_[i]->active()) t = std::min(t, children_[i]->next_due());
  }
  return t;
}

void Concurrency::active_children(std::vector<Node*>& out) const {
  for (std::size_t i = 0; i < children_.size(); ++i) {
    if (children_[i]->active()) out.push_back(children_[i].get());
  }
}

}  // namespace tandem
