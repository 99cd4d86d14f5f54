// The per-tick order of DESIGN.md section 3, written once for leaves and containers:
// pause/resume -> enter -> preempt -> lock -> forced outcome -> execute -> autonomy gate ->
// repeat -> exit.

#include "tandem/core/node.hpp"

#include "tandem/core/behavior.hpp"

namespace tandem {

std::optional<std::size_t> Node::outcome_index(std::string_view name) const noexcept {
  const auto& names = outcomes();
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (names[i] == name) return i;
  }
  return std::nullopt;
}

std::string_view Node::remapped(std::string_view key) const noexcept {
  for (const auto& [own, outer] : remapping_) {
    if (own == key) return outer;
  }
  return key;
}

std::optional<Autonomy> Node::required_autonomy(std::size_t outcome) const noexcept {
  if (outcome >= autonomy_.size() || autonomy_[outcome] < 0) return std::nullopt;
  return static_cast<Autonomy>(autonomy_[outcome]);
}

void Node::configure(std::string name, std::vector<std::optional<Autonomy>> autonomy, Remapping remapping,
                     Duration period) {
  name_ = std::move(name);
  autonomy_.assign(outcomes().size(), -1);
  for (std::size_t i = 0; i < autonomy.size() && i < autonomy_.size(); ++i) {
    if (autonomy[i]) autonomy_[i] = static_cast<std::int8_t>(*autonomy[i]);
  }
  remapping_ = std::move(remapping);
  period_ = period;
}

void Node::assign_path(Container* parent, std::string path) {
  parent_ = parent;
  path_ = std::move(path);
  id_ = state_id_of(path_);
}

Time Node::next_due() const noexcept {
  if (suspensions_ > 0) return Time::max();  // paused: resume wakes it
  if (held_ && locked_) return woken_;       // waits for unlock
  return std::min(woken_, schedule());
}

void Node::activate(Time now) noexcept {
  active_ = true;
  entering_ = true;
  woken_ = now;
}

void Node::emit(TickContext& tc, EventKind kind, Outcome outcome) const {
  Event e;
  e.kind = kind;
  e.time = tc.now;
  e.state = id_;
  e.path = path_;
  if (outcome && !outcome.is_preempted()) {
    e.outcome = outcome.wire_index();
    e.outcome_name = outcomes()[outcome.index()];
    if (auto level = required_autonomy(outcome.index())) e.autonomy = *level;
  }
  tc.behavior.emit(e);
}

bool Node::gate_blocks(const TickContext& tc, Outcome outcome) const noexcept {
  return breakpoint_ || !autonomy_allows(required_autonomy(outcome.index()), tc.behavior.autonomy());
}

Outcome Node::tick(TickContext& tc) {
  woken_ = Time::max();
  if (suspensions_ > 0 && !tc.preempt) return Outcome::none();
  if (entering_ && suspensions_ == 0) {  // a paused state is not entered, not even to be preempted
    entering_ = false;
    enter(tc);
  }
  if (tc.preempt) {
    if (is_container()) (void)run(tc);  // lets the children end with `preempted` first
    return Outcome::preempted();
  }

  Outcome raw;
  bool forced = false;
  if (held_ && locked_) {
    // The held outcome waits for unlock; a repeat still applies below. An outcome forced now
    // replaces it: the operator's latest choice, held by the lock like any other.
    if (forced_) {
      held_ = std::exchange(forced_, Outcome::none());
      held_forced_ = true;
      emit(tc, EventKind::outcome_held, held_);
    }
  } else if (held_) {
    raw = std::exchange(held_, Outcome::none());  // released by unlock: the gate applies as usual
    forced = held_forced_;
  } else if (forced_) {
    raw = std::exchange(forced_, Outcome::none());
    forced = true;
  } else {
    raw = run(tc);
  }

  if (raw) {
    if (locked_) {
      held_ = raw;
      held_forced_ = forced;
      if (requested_) {
        requested_ = Outcome::none();
        emit(tc, EventKind::request_withdrawn);
      }
      emit(tc, EventKind::outcome_held, raw);
    } else if (!forced && gate_blocks(tc, raw)) {
      if (requested_ != raw) {
        requested_ = raw;
        emit(tc, EventKind::outcome_requested, raw);
      }
    } else {
      // A request that is not the outcome taken ends here: say so, it was not confirmed.
      if (requested_ && requested_ != raw) emit(tc, EventKind::request_withdrawn);
      requested_ = Outcome::none();
      repeat_ = false;  // an outcome taken in the same tick wins over a repeat
      exit_with(tc, raw);
      return raw;
    }
  } else if (requested_) {
    requested_ = Outcome::none();
    emit(tc, EventKind::request_withdrawn);
  }

  if (repeat_) {
    repeat_ = false;
    if (requested_) emit(tc, EventKind::request_withdrawn);
    requested_ = held_ = Outcome::none();
    exit(tc);
    emit(tc, EventKind::exited);
    reset_runtime();
    activate(tc.now);
  }
  return Outcome::none();
}

void Node::exit_with(TickContext& tc, Outcome outcome) {
  exit(tc);
  emit(tc, EventKind::exited, outcome);
  deactivate(tc);
}

void Node::leave(TickContext& tc) {
  if (!active_) return;
  if (!entering_) {
    exit(tc);
    emit(tc, EventKind::exited);
  }
  deactivate(tc);
}

void Node::deactivate(TickContext& tc) {
  if (requested_) emit(tc, EventKind::request_withdrawn);
  if (locked_) emit(tc, EventKind::unlocked);  // a lock does not outlive the state it holds
  active_ = entering_ = locked_ = repeat_ = held_forced_ = false;
  suspensions_ = 0;
  woken_ = Time::max();
  forced_ = held_ = requested_ = Outcome::none();
  reset_runtime();
}

void Node::suspend(Behavior& behavior) {
  if (!active_) return;
  pause_hook(behavior, true, suspensions_++ == 0);
}

void Node::unsuspend(Behavior& behavior, Time now) {
  if (!active_ || suspensions_ == 0) return;
  const bool last = --suspensions_ == 0;
  pause_hook(behavior, false, last);
  if (last) wake(now);
}

}  // namespace tandem
