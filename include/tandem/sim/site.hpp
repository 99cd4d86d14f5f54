#pragma once
// A simulated site after an earthquake (paper, Section VII.A, Fig. 4), read from a YAML file
// (docs/sim.md): a graph of walkways between named points, the robot (start, speed, sensor arm,
// flippers, camera), checkpoints with a dial gauge or a valve lever at a height and its true
// reading, and a timeline of what goes wrong (a walkway collapses, the arm gets damaged), each at
// a time or when the robot reaches a point. Nothing here runs: sim::World does.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/error.hpp"

namespace tandem::sim {

/// A mistake in a site or timeline file; what() reads "file:line:column: what is wrong; what to do".
class SiteError : public Error {
public:
  using Error::Error;
};

struct Place {
  std::string file;
  int line = 0;
  int column = 0;
  /// "file:line:column" (the parts that are known).
  [[nodiscard]] std::string str() const;
};

struct SiteNode {
  std::string id;
  double x = 0;  ///< metres, site frame, y up
  double y = 0;
};

struct Walkway {
  std::string id;
  std::string from;
  std::string to;
  double length = 0;  ///< metres; the straight distance between its ends unless the file says otherwise
};

enum class Device { gauge, lever };
[[nodiscard]] std::string_view to_string(Device device) noexcept;

struct Checkpoint {
  std::string id;
  std::string node;  ///< where the robot stands to read it
  Device device = Device::gauge;
  double height = 0;   ///< metres above ground
  double reading = 0;  ///< what the device truly shows
  double min = 0;      ///< the scale of the device: a garbage reading falls inside it too
  double max = 100;
  std::string unit;     ///< "bar", "deg"
  std::string machine;  ///< the machine it monitors (the one to shut down)
};

struct RobotSpec {
  std::string start;          ///< the node it starts at
  double speed = 1.0;         ///< metres per second along walkways
  double arm_max = 1.5;       ///< highest camera position the arm reaches, flippers retracted (m)
  double arm_speed = 0.25;    ///< metres per second
  double arm_height = 0.4;    ///< where the camera starts (m)
  double flipper_lift = 0.3;  ///< how much deployed flippers raise the body, and the camera (m)
  double flipper_seconds = 3;
  double camera_seconds = 2;       ///< one measurement
  double camera_tolerance = 0.05;  ///< how far below a device the camera may be and still read it (m)
};

/// One thing that happens to the site: at a time, or when the robot first reaches a node.
struct TimelineEvent {
  std::optional<double> at;          ///< seconds since the behavior started
  std::string reached;               ///< or: the node whose first arrival triggers it
  std::string collapse;              ///< a walkway that becomes blocked, or
  std::optional<double> damage_arm;  ///< the height the arm can no longer lift above (m)
  std::string note;                  ///< what the operator is told ("debris falls onto walkway w7")
  Place place;                       ///< where it was read
};

struct Site {
  std::string name;
  std::string file;
  std::vector<SiteNode> nodes;
  std::vector<Walkway> walkways;
  RobotSpec robot;
  std::vector<Checkpoint> checkpoints;
  std::vector<TimelineEvent> timeline;

  [[nodiscard]] const SiteNode* node(std::string_view id) const noexcept;
  [[nodiscard]] const Walkway* walkway(std::string_view id) const noexcept;
  [[nodiscard]] const Checkpoint* checkpoint(std::string_view id) const noexcept;
};

/// Reads a site; throws SiteError naming file, line and column for anything that is not the format
/// (unknown keys, a walkway to a node that is not there, a checkpoint off the graph, ...).
[[nodiscard]] Site parse_site(std::string_view text, const std::string& file = "site");
[[nodiscard]] Site load_site(const std::filesystem::path& file);
/// Reads a timeline file (`format: 1`, `timeline: [...]`) and checks it against `site`.
[[nodiscard]] std::vector<TimelineEvent> parse_timeline(std::string_view text, const Site& site,
                                                        const std::string& file = "timeline");
[[nodiscard]] std::vector<TimelineEvent> load_timeline(const std::filesystem::path& file, const Site& site);

/// The environment variables that tell the sim states which site to run (docs/sim.md).
inline constexpr const char* site_variable = "TANDEM_SIM_SITE";
inline constexpr const char* timeline_variable = "TANDEM_SIM_TIMELINE";
/// The site named by TANDEM_SIM_SITE, with the timeline of TANDEM_SIM_TIMELINE in place of its own
/// when that is set. Throws SiteError when a variable is unset or a file is wrong.
[[nodiscard]] Site site_from_environment();

}  // namespace tandem::sim
