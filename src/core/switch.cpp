#include "tandem/core/switch.hpp"

#include <algorithm>

namespace tandem {

/// The switch procedure needs the run-time internals of nodes; it is the only code outside the
/// nodes themselves that touches them.
class SwitchProcedure {
public:
  static std::optional<SwitchRefusal> check(const Behavior& running, const Behavior& next);
  static std::optional<SwitchRefusal> apply(Behavior& running, Behavior& next);

private:
  static bool same_structure(const Node& a, const Node& b, std::string& where);
  static void transplant(Node& from, Node& to, Behavior& next);
  static void carry_userdata(const Node& from, const Behavior& next);
  static void leaves(Node& n, std::vector<Leaf*>& out);
};

namespace {

bool same_parameters(const Leaf& a, const Leaf& b) {
  return a.parameters().items() == b.parameters().items();
}

}  // namespace

void SwitchProcedure::leaves(Node& n, std::vector<Leaf*>& out) {
  if (!n.is_container()) {
    out.push_back(static_cast<Leaf*>(&n));
    return;
  }
  auto& c = static_cast<Container&>(n);
  for (std::size_t i = 0; i < c.size(); ++i) leaves(c.child(i), out);
}

bool SwitchProcedure::same_structure(const Node& a, const Node& b, std::string& where) {
  where = a.path();
  if (a.kind() != b.kind() || a.name() != b.name() || a.outcomes() != b.outcomes() || a.remapping() != b.remapping()) {
    return false;
  }
  for (std::size_t o = 0; o < a.outcomes().size(); ++o) {
    if (a.required_autonomy(o) != b.required_autonomy(o)) return false;
  }
  if (!a.is_container()) {
    const auto& la = static_cast<const Leaf&>(a);
    const auto& lb = static_cast<const Leaf&>(b);
    return la.implementation().name == lb.implementation().name && same_parameters(la, lb);
  }
  const auto& ca = static_cast<const Container&>(a);
  const auto& cb = static_cast<const Container&>(b);
  if (ca.size() != cb.size()) return false;
  for (std::size_t i = 0; i < ca.size(); ++i) {
    if (!same_structure(ca.child(i), cb.child(i), where)) return false;
  }
  if (a.kind() == NodeKind::concurrency) {
    const auto& xa = static_cast<const Concurrency&>(a).conditions();
    const auto& xb = static_cast<const Concurrency&>(b).conditions();
    if (xa.size() != xb.size()) return false;
    for (std::size_t i = 0; i < xa.size(); ++i) {
      if (xa[i].outcome != xb[i].outcome || xa[i].when != xb[i].when) return false;
    }
  } else {
    const auto& sa = static_cast<const StateMachine&>(a);
    const auto& sb = static_cast<const StateMachine&>(b);
    if (sa.initial() != sb.initial()) return false;
    for (std::size_t i = 0; i < sa.size(); ++i) {
      for (std::size_t o = 0; o < sa.child(i).outcomes().size(); ++o) {
        const Target& ta = sa.target(i, o);
        const Target& tb = sb.target(i, o);
        if (ta.sibling != tb.sibling || ta.outcome != tb.outcome) return false;
      }
    }
  }
  return true;
}

std::optional<SwitchRefusal> SwitchProcedure::check(const Behavior& running, const Behavior& next) {
  if (!running.running()) {
    return SwitchRefusal{"running", "", "no behavior is running: start one instead of switching"};
  }
  if (next.status() != BehaviorStatus::idle) {
    return SwitchRefusal{"running", "", "the new version was already started: build a fresh one"};
  }
  const auto active = running.active_nodes();
  const bool any_locked = std::any_of(active.begin(), active.end(), [](const Node* n) { return n->locked(); });
  if (!any_locked) {
    return SwitchRefusal{"lock", "",
                         "no state is locked: lock the active state (or a container around it) before switching, so "
                         "that it cannot move on while the new version is prepared"};
  }
  for (const Node* n : active) {
    const Node* m = next.find(n->path());
    if (!m) {
      return SwitchRefusal{"active_path", n->path(),
                           "the active state '" + n->path() +
                               "' does not exist in the new version: keep it (same name, same container)"};
    }
    if (m->kind() != n->kind()) {
      return SwitchRefusal{"active_path", n->path(),
                           "the active '" + n->path() + "' is a " + std::string(to_string(n->kind())) + " but a " +
                               std::string(to_string(m->kind())) + " in the new version"};
    }
    if (!n->is_container()) {
      const auto& a = static_cast<const Leaf&>(*n);
      const auto& b = static_cast<const Leaf&>(*m);
      if (a.implementation().name != b.implementation().name) {
        return SwitchRefusal{"active_path", n->path(),
                             "the active state '" + n->path() + "' runs '" + a.implementation().name + "' but is '" +
                                 b.implementation().name + "' in the new version"};
      }
      if (!same_parameters(a, b)) {
        return SwitchRefusal{"active_path", n->path(),
                             "the parameters of the active state '" + n->path() +
                                 "' changed: a running state keeps its parameters, so change them only after it ends"};
      }
    }
    if (n->locked() && n->is_container()) {
      std::string where;
      if (!same_structure(*n, *m, where)) {
        return SwitchRefusal{"locked_unchanged", where,
                             "the locked container '" + n->path() + "' changed inside (at '" + where +
                                 "'): a locked container keeps running as it is; lock the state inside it instead"};
      }
    }
  }
  // Keys new in B' must have defaults: a state of B' may read them before anything wrote them.
  std::vector<const Node*> containers{&next.root()};
  for (std::size_t i = 0; i < containers.size(); ++i) {
    const auto& c = static_cast<const Container&>(*containers[i]);
    for (std::size_t k = 0; k < c.size(); ++k) {
      if (c.child(k).is_container()) containers.push_back(&c.child(k));
    }
    const Node* old = running.find(c.path());
    const Userdata* before = old && old->is_container() ? &static_cast<const Container*>(old)->userdata() : nullptr;
    for (std::uint32_t s = 0; s < c.userdata().size(); ++s) {
      const std::string& key = c.userdata().key(s);
      if (c.userdata().slot(s).defined || (before && before->find(key))) continue;
      return SwitchRefusal{"defaults", c.path(),
                           "userdata key '" + key + "' of '" + c.path() +
                               "' is new in this version and has no default: give it a default value"};
    }
  }
  return std::nullopt;
}

void SwitchProcedure::transplant(Node& from, Node& to, Behavior& next) {
  to.active_ = from.active_;
  to.entering_ = from.entering_;
  to.locked_ = from.locked_;
  to.repeat_ = from.repeat_;
  to.held_forced_ = from.held_forced_;
  to.suspensions_ = from.suspensions_;
  to.woken_ = from.woken_;
  to.forced_ = from.forced_;
  to.held_ = from.held_;
  to.requested_ = from.requested_;
  to.breakpoint_ = to.breakpoint_ || from.breakpoint_;
  switch (from.kind()) {
    case NodeKind::state: {
      auto& a = static_cast<Leaf&>(from);
      auto& b = static_cast<Leaf&>(to);
      b.state_ = std::move(a.state_);  // the running object, with its work in flight
      b.next_due_ = a.next_due_;
      b.input_request_ = std::move(a.input_request_);
      b.answer_ = std::move(a.answer_);
      break;
    }
    case NodeKind::state_machine:
    case NodeKind::priority: {
      auto& a = static_cast<StateMachine&>(from);
      auto& b = static_cast<StateMachine&>(to);
      b.reached_ = a.reached_;
      b.active_ = -1;
      if (const Node* c = a.active_child()) b.active_ = static_cast<std::int32_t>(*b.child_index(c->name()));
      if (from.kind() == NodeKind::priority) {
        static_cast<Priority&>(to).suspending_ = static_cast<Priority&>(from).suspending_;
      }
      break;
    }
    case NodeKind::concurrency: {
      auto& a = static_cast<Concurrency&>(from);
      auto& b = static_cast<Concurrency&>(to);
      b.reached_ = a.reached_;
      for (std::size_t i = 0; i < b.size(); ++i) {
        if (const auto j = a.child_index(b.child(i).name())) {
          b.results_[i] = a.results_[*j];
        } else if (!to.entering_) {
          b.child(i).activate(next.now());  // a branch new in B' starts with the container running
        }
      }
      break;
    }
  }
}

void SwitchProcedure::carry_userdata(const Node& from, const Behavior& next) {
  if (!from.is_container()) return;
  const auto& c = static_cast<const Container&>(from);
  if (Node* to = next.find(c.path()); to && to->is_container()) {
    Userdata& target = static_cast<Container*>(to)->userdata();
    for (std::uint32_t s = 0; s < c.userdata().size(); ++s) {
      const auto& slot = c.userdata().slot(s);
      if (slot.defined) target.set(c.userdata().key(s), slot.value);
    }
  }
  for (std::size_t i = 0; i < c.size(); ++i) carry_userdata(c.child(i), next);
}

std::optional<SwitchRefusal> SwitchProcedure::apply(Behavior& running, Behavior& next) {
  if (auto refusal = check(running, next)) return refusal;

  // on_start for every state of B' that does not receive a running object from B.
  std::vector<Leaf*> fresh;
  leaves(next.root(), fresh);
  fresh.erase(std::remove_if(fresh.begin(), fresh.end(),
                             [&](const Leaf* l) {
                               const Node* n = running.find(l->path());
                               return n && n->active();
                             }),
              fresh.end());
  next.now_ = running.now_;
  for (std::size_t i = 0; i < fresh.size(); ++i) {
    try {
      fresh[i]->start(next);
    } catch (const std::exception& e) {
      for (std::size_t j = 0; j < i; ++j) fresh[j]->stop(next);
      return SwitchRefusal{"start", fresh[i]->path(),
                           "on_start of '" + fresh[i]->path() + "' in the new version failed: " + e.what()};
    }
  }

  for (Node* n : running.active_nodes()) transplant(*n, *next.find(n->path()), next);
  carry_userdata(running.root(), next);

  next.status_ = BehaviorStatus::running;
  next.autonomy_ = running.autonomy_;
  next.paused_ = running.paused_;
  next.preempting_ = running.preempting_;
  next.commands_ = std::move(running.commands_);
  next.observers_ = running.observers_;

  running.commands_.clear();
  running.status_ = BehaviorStatus::switched;
  running.stopped_ = true;
  running.root_->stop(running);  // on_stop for the states of B that did not move (moved ones are gone)
  return std::nullopt;
}

std::optional<SwitchRefusal> check_switch(const Behavior& running, const Behavior& next) {
  return SwitchProcedure::check(running, next);
}

std::optional<SwitchRefusal> switch_behavior(Behavior& running, Behavior& next) {
  return SwitchProcedure::apply(running, next);
}

}  // namespace tandem
