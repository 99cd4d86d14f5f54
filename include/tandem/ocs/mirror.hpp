#pragma once
// The station's mirror of what the robot runs (paper, Section V: a thin link). The robot sends
// state ids and outcome indices; the mirror knows the structure of the running version
// (ocs::Structure) and so follows the compact events: a transition deactivates the state and
// activates where its outcome leads, an entered container activates its initial state (or all
// of its states, for concurrency), and so on, exactly as the robot's core does.
//
// The robot's heartbeat carries link::checksum_of(its active state ids). The mirror computes the
// same from its own active states; when they disagree on `resync_after` heartbeats in a row, the
// mirror has missed something and apply() asks for a resync (sync -> snapshot) by itself.
//
// Not thread-safe: the station calls it under its own lock.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "tandem/link/message.hpp"
#include "tandem/ocs/structure.hpp"

namespace tandem::ocs {

class Mirror {
public:
  explicit Mirror(int resync_after = 2) : resync_after_(resync_after < 1 ? 1 : resync_after) {}

  /// What the station should do after a message from the robot.
  struct Effect {
    bool resync = false;            ///< send sync: the heartbeat disagreed, or a switch happened
    bool structure_wanted = false;  ///< a behavior runs whose structure the mirror lacks
    bool behavior_changed = false;  ///< another behavior (or version, or none) runs now
  };

  /// Follows one message from the robot. Snapshots must be answers to the station's own attach
  /// or sync (replies to other clients' commands never reach the mirror).
  Effect apply(const link::Message& message);
  /// The structure of a version; adopted when it is the running one (or, with nothing running,
  /// the last one), ignored otherwise.
  void set_structure(std::shared_ptr<const Structure> structure);
  /// The link went down: what the mirror shows may be stale until the next snapshot.
  void link_lost();
  /// The station's own sync was answered (or refused): another resync may be asked for.
  void sync_done() noexcept { syncing_ = false; }

  // ---- queries ----
  /// The running version's behavior id, 0 when nothing runs.
  [[nodiscard]] link::BehaviorId behavior() const noexcept { return running_; }
  [[nodiscard]] bool running() const noexcept { return running_ != 0; }
  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] const std::string& hash() const noexcept { return hash_; }
  [[nodiscard]] Autonomy autonomy() const noexcept { return autonomy_; }
  [[nodiscard]] bool paused() const noexcept { return paused_; }
  /// Whether the mirror has had a snapshot since the link came up (and the link has not gone down).
  [[nodiscard]] bool attached() const noexcept { return attached_; }
  /// Whether the last heartbeat agreed with the mirror.
  [[nodiscard]] bool in_sync() const noexcept { return mismatches_ == 0; }
  [[nodiscard]] int resyncs() const noexcept { return resyncs_; }
  /// The structure of the running version (or of the last one, when nothing runs), or nullptr.
  [[nodiscard]] const std::shared_ptr<const Structure>& structure() const noexcept { return structure_; }
  /// Whether the structure the mirror has is the running version's.
  [[nodiscard]] bool knows_structure() const noexcept {
    return structure_ && running_ != 0 && structure_->behavior_id() == running_;
  }
  /// The active state ids, outermost first.
  [[nodiscard]] std::vector<StateId> active() const;
  [[nodiscard]] std::vector<StateId> locked() const { return {locked_.begin(), locked_.end()}; }
  /// link::checksum_of(active()).
  [[nodiscard]] std::uint32_t checksum() const;
  /// The path of a state of the running version, "#<id>" when unknown.
  [[nodiscard]] std::string path_of(StateId id) const;

  /// What attach and sync answer: the mirror's picture.
  [[nodiscard]] link::Snapshot snapshot(CommandId command) const;
  /// The pending outcome requests, held outcomes and input requests, as the robot sends them after
  /// a snapshot.
  [[nodiscard]] std::vector<link::Message> pending() const;
  /// The message as JSON (link::to_json) with paths and names added: "path" for a state id,
  /// "outcome_name" for an outcome index, "target" (a path) or "container_outcome" (a name) for
  /// where a transition leads, "active_paths" and "locked_paths" for a snapshot, "in_sync" for a
  /// heartbeat (as the mirror saw it, after applying it).
  [[nodiscard]] Value annotate(const link::Message& message) const;
  /// The whole picture, for the station's HTTP API (docs/ocs.md).
  [[nodiscard]] Value to_json() const;

private:
  struct Request {
    std::uint16_t outcome = 0;
    Autonomy required = Autonomy::off;
  };

  void reset_runtime();
  void activate(std::size_t index);
  void deactivate_below(std::size_t index);
  void deactivate_tree(std::size_t index);
  void forget(StateId id);
  void on_transition(const link::Transition& t);
  void on_entered(const link::Entered& e);
  [[nodiscard]] const StructureNode* node(StateId id) const noexcept;
  [[nodiscard]] Value state_json(StateId id) const;

  int resync_after_;
  std::shared_ptr<const Structure> structure_;
  link::BehaviorId running_ = 0;
  std::string name_;
  std::string hash_;
  Autonomy autonomy_ = Autonomy::off;
  bool paused_ = false;
  bool attached_ = false;
  bool syncing_ = false;
  int mismatches_ = 0;
  int resyncs_ = 0;
  std::optional<link::Status> last_status_;
  std::set<StateId> active_;
  std::set<StateId> locked_;
  std::map<StateId, Request> requests_;
  std::map<StateId, std::uint16_t> held_;
  std::map<StateId, Value> inputs_;
};

}  // namespace tandem::ocs
