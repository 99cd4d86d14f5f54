#pragma once
// A scripted operator for headless runs of a mission (docs/sim.md, "Operator scripts"): a file of
// steps, each waiting for something the robot does (a state entered, an outcome requested or
// taken, a log line, a time on the site's clock, the end of the mission) and then doing what the
// operator does (autonomy, confirm, force, lock, switch to a new version, unlock, ...). Steps run
// in order, each one armed only once the one before it is done, and the robot waits for the
// operator wherever its autonomy makes it wait: a run is the same every time.

#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/autonomy.hpp"
#include "tandem/sim/site.hpp"

namespace tandem::sim {

struct Trigger {
  enum class Kind { entered, request, transition, log, time, finished };
  Kind kind = Kind::entered;
  std::string state;    ///< entered, request, transition: the state's path
  std::string outcome;  ///< request, transition: the outcome's name ("": any); finished: the outcome
  std::string text;     ///< log: a part of the line
  double time = 0;      ///< time: seconds on the site's clock (telemetry "time")
};

struct Action {
  enum class Kind { autonomy, confirm, force, lock, unlock, switch_, pause, resume, preempt, wait };
  Kind kind = Kind::autonomy;
  Autonomy level = Autonomy::off;  ///< autonomy
  std::string path;                ///< confirm, force, lock, unlock ("": the obvious target)
  std::string outcome;             ///< confirm (optional), force
  std::filesystem::path file;      ///< switch: the new version, relative to the script
  double seconds = 0;              ///< wait
  Place place;
};
[[nodiscard]] std::string_view to_string(Action::Kind kind) noexcept;

struct Step {
  std::string label;      ///< "a", "b", ... the row of the timeline table
  std::string event;      ///< what happened, in words (the table's "event" column)
  std::string robot;      ///< what the robot does about it
  std::string operator_;  ///< what the operator does
  Trigger when;
  std::vector<Action> actions;
  Place place;
};

struct OperatorScript {
  std::string name;
  std::string file;
  std::filesystem::path mission;   ///< the behavior document the operator starts
  std::filesystem::path site;      ///< "" : the caller's default
  std::filesystem::path timeline;  ///< "" : the caller's default (an explicit `timeline: null`: none)
  bool no_timeline = false;
  Autonomy autonomy = Autonomy::full;  ///< the level the mission starts at
  std::optional<double> time_scale;    ///< simulated seconds per real second on the robot
  std::vector<Step> steps;
  struct Expect {
    std::optional<std::string> outcome;              ///< the mission's outcome
    std::map<std::string, std::string> checkpoints;  ///< id -> status at the end
    std::optional<int> switches;
  } expect;
};

/// Reads an operator script; paths in it are relative to the script's directory. Throws SiteError
/// with file, line and column for anything that is not the format.
[[nodiscard]] OperatorScript parse_operator_script(std::string_view text, const std::filesystem::path& file);
[[nodiscard]] OperatorScript load_operator_script(const std::filesystem::path& file);

}  // namespace tandem::sim
