#pragma once
// The simulated world of a site (docs/sim.md): the robot drives along walkways at its speed,
// plans shortest paths and replans on its own when a walkway on its path collapses; its sensor
// arm lifts the camera, its flippers raise the body (and so the camera); the camera reads a
// device truly only when it is high enough, and reads garbage otherwise. A damaged arm stops at
// its limit and does not notice (the paper's event c). Time is whatever the caller says: the
// states advance the world to their behavior's clock, so a mission takes seconds in a test.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/value.hpp"
#include "tandem/sim/site.hpp"

namespace tandem::sim {

enum class CheckpointStatus { pending, measured, skipped, failed };
[[nodiscard]] std::string_view to_string(CheckpointStatus status) noexcept;

class World {
public:
  explicit World(Site site);

  [[nodiscard]] const Site& site() const noexcept { return site_; }
  /// Seconds since the world began (the behavior started).
  [[nodiscard]] double time() const noexcept { return time_; }
  /// Moves time forward to `t`: the robot drives, the arm and the flippers move, the events that are
  /// due happen in order, each at its own time. An earlier `t` changes nothing.
  void advance(double t);

  // ---- driving ----
  /// Plans the shortest path from where the robot is to `node` and starts driving it; false (and the
  /// robot stands) when no path is left.
  bool drive_to(const std::string& node);
  /// Stops where it is (on a walkway too); drive_to goes on from there.
  void halt();
  [[nodiscard]] bool driving() const noexcept { return !legs_.empty(); }
  /// The node the robot stands at, "" when it is between two.
  [[nodiscard]] std::string at() const;
  /// Whether the robot stands at the goal of the last drive_to.
  [[nodiscard]] bool arrived() const;
  /// Whether a walkway on the path collapsed since the last drive_to and the robot replanned.
  [[nodiscard]] bool replanned() const noexcept { return replanned_; }
  /// Whether the goal of the last drive_to can no longer be reached (the robot stopped).
  [[nodiscard]] bool unreachable() const noexcept { return unreachable_; }
  /// The nodes still ahead on the path, in order.
  [[nodiscard]] std::vector<std::string> path() const;
  [[nodiscard]] bool blocked(const std::string& walkway) const;

  // ---- arm, flippers, camera ----
  /// Lifts (or lowers) the camera to `height` above ground, counting the flippers' lift as it will
  /// be. False when that is beyond what the arm was built to reach. A damaged arm stops at its limit
  /// and reports nothing.
  bool lift_arm(double height);
  [[nodiscard]] bool arm_moving() const noexcept;
  /// Deploys or retracts the flippers.
  void set_flippers(bool deployed);
  [[nodiscard]] bool flippers_moving() const noexcept;
  [[nodiscard]] bool flippers_deployed() const noexcept { return flippers_target_; }
  /// The camera's height above ground now.
  [[nodiscard]] double camera_height() const noexcept;
  /// What the camera reads of `device` at `checkpoint`: the true reading when the robot stands at
  /// the checkpoint and the camera is high enough, garbage inside the device's scale when it is too
  /// low; nullopt when no such device is in view (another place, another kind of device).
  [[nodiscard]] std::optional<double> read(const std::string& checkpoint, Device device) const;

  // ---- the mission's report ----
  void report(const std::string& checkpoint, CheckpointStatus status, std::optional<double> reading = std::nullopt,
              bool shut_down = false);
  [[nodiscard]] CheckpointStatus status(const std::string& checkpoint) const;
  [[nodiscard]] std::optional<double> reported_reading(const std::string& checkpoint) const;
  /// The machines reported as needing to be shut down, in checkpoint order.
  [[nodiscard]] std::vector<std::string> shut_down() const;

  // ---- what the operator sees (docs/sim.md, telemetry topics "sim/site" and "sim/robot") ----
  [[nodiscard]] Value site_json() const;
  [[nodiscard]] Value robot_json() const;
  /// Grow whenever site_json() / robot_json() would say something else.
  [[nodiscard]] std::uint64_t site_revision() const noexcept { return site_revision_; }
  [[nodiscard]] std::uint64_t robot_revision() const noexcept { return robot_revision_; }
  /// What happened since the last call, in words, for the log: collapses, damage, replans.
  [[nodiscard]] std::vector<std::string> take_news();

private:
  struct Leg {
    int walkway = -1;
    int to = -1;
  };
  struct Report {
    CheckpointStatus status = CheckpointStatus::pending;
    std::optional<double> reading;
    bool shut_down = false;
  };

  void move(double until);
  void arrive(int node);
  void happen(std::size_t event);
  void plan();
  [[nodiscard]] std::optional<std::vector<Leg>> shortest_path(int goal) const;
  [[nodiscard]] double arm_reach() const noexcept;
  [[nodiscard]] double lift() const noexcept;
  [[nodiscard]] int index_of(const std::string& node) const;
  [[nodiscard]] std::string describe(const std::vector<Leg>& legs) const;

  Site site_;
  double time_ = 0;
  std::vector<bool> blocked_;  ///< per walkway
  std::vector<bool> done_;     ///< per timeline event
  // Where the robot is: at node `node_`, or (node_ < 0) on walkway `walkway_` having left `from_`,
  // `along_` metres ago.
  int node_ = -1;
  int walkway_ = -1;
  int from_ = -1;
  double along_ = 0;
  int escape_ = -1;  ///< on a walkway that collapsed under it: the end it can go back to
  int goal_ = -1;
  std::vector<Leg> legs_;
  bool replanned_ = false;
  bool unreachable_ = false;

  double arm_ = 0;  ///< camera height with the flippers retracted
  double arm_target_ = 0;
  std::optional<double> arm_limit_;  ///< set once the arm is damaged
  double flippers_ = 0;              ///< 0 retracted .. 1 deployed
  bool flippers_target_ = false;

  std::vector<Report> reports_;  ///< per checkpoint
  std::uint64_t site_revision_ = 1;
  std::uint64_t robot_revision_ = 1;
  std::vector<std::string> news_;
};

}  // namespace tandem::sim
