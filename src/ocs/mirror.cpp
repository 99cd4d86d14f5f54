#include "tandem/ocs/mirror.hpp"

#include <algorithm>

#include "tandem/link/codec.hpp"

namespace tandem::ocs {

namespace {

[[nodiscard]] bool is_state_machine(NodeKind kind) noexcept {
  return kind == NodeKind::state_machine || kind == NodeKind::priority;
}

}  // namespace

const StructureNode* Mirror::node(StateId id) const noexcept {
  return structure_ ? structure_->find(id) : nullptr;
}

void Mirror::reset_runtime() {
  active_.clear();
  locked_.clear();
  requests_.clear();
  held_.clear();
  inputs_.clear();
  paused_ = false;
}

void Mirror::forget(StateId id) {
  active_.erase(id);
  locked_.erase(id);
  requests_.erase(id);
  held_.erase(id);
  inputs_.erase(id);
}

void Mirror::deactivate_below(std::size_t index) {
  for (const std::size_t child : structure_->nodes()[index].children) deactivate_tree(child);
}

void Mirror::deactivate_tree(std::size_t index) {
  // The whole subtree, even below a node the mirror thought inactive: if it missed an event, this
  // keeps it right anyway.
  forget(structure_->nodes()[index].id);
  deactivate_below(index);
}

void Mirror::activate(std::size_t index) {
  // The node and its ancestors: a node can only be active inside an active container.
  for (std::optional<std::size_t> i = index; i; i = structure_->nodes()[*i].parent) {
    active_.insert(structure_->nodes()[*i].id);
  }
}

void Mirror::on_transition(const link::Transition& t) {
  const auto index = structure_ ? structure_->index_of(t.state) : std::nullopt;
  if (!index) {
    forget(t.state);
    return;
  }
  const StructureNode& n = structure_->nodes()[*index];
  deactivate_tree(*index);
  if (!n.parent) return;  // the root: the behavior ends (a status follows)
  const StructureNode& parent = structure_->nodes()[*n.parent];
  if (!is_state_machine(parent.kind) || t.outcome >= n.targets.size()) return;
  // A state machine goes on to the target sibling at once (it is entered on its next tick); an
  // outcome of the container leaves the container active without an active child.
  if (const auto sibling = n.targets[t.outcome].sibling) activate(*sibling);
}

void Mirror::on_entered(const link::Entered& e) {
  const auto index = structure_ ? structure_->index_of(e.state) : std::nullopt;
  if (!index) {
    active_.insert(e.state);
    return;
  }
  const StructureNode& n = structure_->nodes()[*index];
  activate(*index);
  if (n.parent) {
    const StructureNode& parent = structure_->nodes()[*n.parent];
    if (is_state_machine(parent.kind)) {
      for (const std::size_t sibling : parent.children) {
        if (sibling != *index) deactivate_tree(sibling);
      }
    }
  }
  if (!n.is_container()) return;
  // Entering a container activates its initial state, or all of its states for concurrency.
  deactivate_below(*index);
  if (is_state_machine(n.kind)) {
    if (n.initial) activate(*n.initial);
  } else {
    for (const std::size_t child : n.children) activate(child);
  }
}

Mirror::Effect Mirror::apply(const link::Message& message) {
  Effect effect;
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, link::Transition>) {
          on_transition(m);
        } else if constexpr (std::is_same_v<M, link::Entered>) {
          on_entered(m);
        } else if constexpr (std::is_same_v<M, link::OutcomeRequest>) {
          requests_[m.state] = {m.outcome, m.required};
        } else if constexpr (std::is_same_v<M, link::RequestWithdrawn>) {
          requests_.erase(m.state);
        } else if constexpr (std::is_same_v<M, link::OutcomeHeld>) {
          held_[m.state] = m.outcome;
          requests_.erase(m.state);
        } else if constexpr (std::is_same_v<M, link::Locked>) {
          locked_.insert(m.state);
        } else if constexpr (std::is_same_v<M, link::Unlocked>) {
          locked_.erase(m.state);
          held_.erase(m.state);
        } else if constexpr (std::is_same_v<M, link::Paused>) {
          paused_ = true;
        } else if constexpr (std::is_same_v<M, link::Resumed>) {
          paused_ = false;
        } else if constexpr (std::is_same_v<M, link::AutonomyChanged>) {
          autonomy_ = m.level;
        } else if constexpr (std::is_same_v<M, link::InputRequest>) {
          inputs_[m.state] = m.request;
        } else if constexpr (std::is_same_v<M, link::Heartbeat>) {
          if (m.behavior != 0) autonomy_ = m.autonomy;
          if (m.behavior != running_ || m.checksum != checksum()) {
            ++mismatches_;
          } else {
            mismatches_ = 0;
          }
          if (mismatches_ >= resync_after_ && !syncing_) {
            syncing_ = true;
            ++resyncs_;
            effect.resync = true;
          }
        } else if constexpr (std::is_same_v<M, link::Snapshot>) {
          effect.behavior_changed = m.behavior != running_;
          running_ = m.behavior;
          name_ = m.name;
          hash_ = m.hash;
          autonomy_ = m.autonomy;
          reset_runtime();
          paused_ = m.paused;
          active_.insert(m.active.begin(), m.active.end());
          locked_.insert(m.locked.begin(), m.locked.end());
          attached_ = true;
          syncing_ = false;
          mismatches_ = 0;
        } else if constexpr (std::is_same_v<M, link::Status>) {
          last_status_ = m;
          switch (m.kind) {
            case link::StatusKind::started:
              effect.behavior_changed = true;
              running_ = m.behavior;
              name_ = m.name;
              hash_.clear();
              reset_runtime();
              active_.insert(state_id_of("/"));         // the root is active from the start
              if (m.autonomy) autonomy_ = *m.autonomy;  // whoever started it: not a heartbeat later
              break;
            case link::StatusKind::switched:
              // B' runs from the locked state on; a snapshot says exactly what is active in it.
              effect.behavior_changed = true;
              effect.resync = true;
              running_ = m.behavior;
              hash_.clear();
              break;
            case link::StatusKind::finished:
            case link::StatusKind::failed:
              effect.behavior_changed = running_ != 0;
              running_ = 0;
              reset_runtime();
              break;
            default: break;
          }
        }
      },
      message);
  if (structure_ && running_ != 0 && structure_->behavior_id() == running_ && hash_.empty()) {
    hash_ = structure_->hash();
  }
  effect.structure_wanted = running_ != 0 && !knows_structure();
  return effect;
}

void Mirror::set_structure(std::shared_ptr<const Structure> structure) {
  if (!structure) return;
  if (running_ != 0 && structure->behavior_id() != running_) return;
  structure_ = std::move(structure);
  if (running_ != 0 && hash_.empty()) hash_ = structure_->hash();
  if (name_.empty()) name_ = structure_->document()->name;
}

void Mirror::link_lost() {
  attached_ = false;
  syncing_ = false;
  mismatches_ = 0;
}

std::vector<StateId> Mirror::active() const {
  std::vector<StateId> out(active_.begin(), active_.end());
  const auto rank = [&](StateId id) -> std::size_t {
    const auto index = structure_ ? structure_->index_of(id) : std::nullopt;
    return index ? *index : std::size_t(-1);
  };
  const auto depth = [&](StateId id) -> std::size_t {
    const StructureNode* n = node(id);
    return n ? n->depth : std::size_t(-1);
  };
  // Outermost first, then in document order: the robot's order for a single active path.
  std::stable_sort(out.begin(), out.end(),
                   [&](StateId a, StateId b) { return std::pair(depth(a), rank(a)) < std::pair(depth(b), rank(b)); });
  return out;
}

std::uint32_t Mirror::checksum() const {
  const std::vector<StateId> ids(active_.begin(), active_.end());
  return link::checksum_of(ids);
}

std::string Mirror::path_of(StateId id) const {
  return structure_ ? structure_->path_of(id) : "#" + std::to_string(id);
}

link::Snapshot Mirror::snapshot(CommandId command) const {
  link::Snapshot s;
  s.command = command;
  s.behavior = running_;
  if (running_ != 0) {
    s.name = name_;
    s.hash = hash_;
    s.autonomy = autonomy_;
    s.paused = paused_;
    s.active = active();
    s.locked = locked();
  }
  return s;
}

std::vector<link::Message> Mirror::pending() const {
  std::vector<link::Message> out;
  for (const auto& [id, r] : requests_) out.emplace_back(link::OutcomeRequest{id, r.outcome, r.required});
  for (const auto& [id, o] : held_) out.emplace_back(link::OutcomeHeld{id, o});
  for (const auto& [id, request] : inputs_) out.emplace_back(link::InputRequest{id, request});
  return out;
}

Value Mirror::annotate(const link::Message& message) const {
  Value j = link::to_json(message);
  const auto outcome_name = [&](StateId id, std::size_t o) {
    return structure_ ? structure_->outcome_name(id, o) : "#" + std::to_string(o);
  };
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (requires { m.state; }) {
          if (m.state != 0) j["path"] = path_of(m.state);
        }
        if constexpr (requires {
                        m.state;
                        m.outcome;
                      }) {
          j["outcome_name"] = outcome_name(m.state, m.outcome);
        }
        if constexpr (std::is_same_v<M, link::Transition>) {
          const StructureNode* n = node(m.state);
          if (n && m.outcome < n->targets.size() && n->parent) {
            const auto& target = n->targets[m.outcome];
            if (target.sibling) {
              j["target"] = structure_->nodes()[*target.sibling].path;
            } else if (target.outcome) {
              j["container_outcome"] = structure_->nodes()[*n->parent].outcomes[*target.outcome];
            }
          }
        } else if constexpr (std::is_same_v<M, link::Snapshot>) {
          Value active = Value::array(), locked = Value::array();
          for (const StateId id : m.active) active.push_back(path_of(id));
          for (const StateId id : m.locked) locked.push_back(path_of(id));
          j["active_paths"] = std::move(active);
          j["locked_paths"] = std::move(locked);
        } else if constexpr (std::is_same_v<M, link::Heartbeat>) {
          j["in_sync"] = in_sync();
        }
      },
      message);
  return j;
}

Value Mirror::state_json(StateId id) const {
  Value s = {{"id", id}, {"path", path_of(id)}};
  if (const StructureNode* n = node(id)) {
    s["kind"] = std::string(to_string(n->kind));
    if (!n->implementation.empty()) s[n->embedded ? "behavior" : "implementation"] = n->implementation;
  }
  return s;
}

Value Mirror::to_json() const {
  Value j = Value::object();
  j["attached"] = attached_;
  j["running"] = running_ != 0;
  j["behavior"] = running_;
  j["name"] = running_ != 0 ? name_ : std::string();
  j["hash"] = running_ != 0 ? hash_ : std::string();
  j["autonomy"] = std::string(to_string(autonomy_));
  j["paused"] = paused_;
  j["in_sync"] = in_sync();
  j["resyncs"] = resyncs_;
  j["structure_known"] = knows_structure();
  Value active = Value::array();
  for (const StateId id : this->active()) {
    Value s = state_json(id);
    s["locked"] = locked_.count(id) > 0;
    if (const auto it = requests_.find(id); it != requests_.end()) {
      s["request"] = {{"outcome", it->second.outcome},
                      {"outcome_name", structure_ ? structure_->outcome_name(id, it->second.outcome)
                                                  : "#" + std::to_string(it->second.outcome)},
                      {"required", std::string(to_string(it->second.required))}};
    }
    if (const auto it = held_.find(id); it != held_.end()) {
      s["held"] = {
          {"outcome", it->second},
          {"outcome_name", structure_ ? structure_->outcome_name(id, it->second) : "#" + std::to_string(it->second)}};
    }
    if (const auto it = inputs_.find(id); it != inputs_.end()) s["input_request"] = it->second;
    active.push_back(std::move(s));
  }
  j["active"] = std::move(active);
  Value locked = Value::array();
  for (const StateId id : locked_) locked.push_back(state_json(id));
  j["locked"] = std::move(locked);
  if (last_status_) j["last_status"] = link::to_json(*last_status_);
  return j;
}

}  // namespace tandem::ocs
