// The robot's capabilities on the simulated site (docs/sim.md), as a state plugin like any user's:
// navigation, the sensor arm, the flippers, the camera, and the mission's report. Every state
// advances the one world of the process to its behavior's clock before it looks at it, so the world
// runs on simulated time in tests and on real time on the robot.

#include <tandem/core.hpp>
#include <tandem/model/plugin.hpp>

#include <cmath>
#include <optional>
#include <set>
#include <sstream>

#include "tandem/sim/world.hpp"

namespace tandem::sim {

namespace {

std::string metres(double v) {
  std::ostringstream s;
  s.precision(2);
  s << std::fixed << v << " m";
  return s.str();
}

std::string number_text(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

/// The world every sim state of this process shares. It begins (the site file read again) when a
/// behavior starts while no sim state of another behavior is alive; a switch keeps it, since the
/// states of B' start before those of B stop.
class Sim {
public:
  static Sim& instance() {
    static Sim sim;
    return sim;
  }

  void started(const State* state, Context& ctx) {
    if (alive_.empty()) {
      try {
        world_.emplace(site_from_environment());
      } catch (const SiteError& e) {
        throw RuntimeError(ctx.path(), e.what());
      }
      origin_ = ctx.now();
      site_shown_ = robot_shown_ = 0;
    }
    alive_.insert(state);
  }

  void stopped(const State* state) { alive_.erase(state); }

  /// The world at the behavior's time: what happened on the way goes to the log.
  World& world(Context& ctx) {
    if (!world_) throw RuntimeError(ctx.path(), "the simulated site was not started (on_start did not run)");
    world_->advance(std::chrono::duration<double>(ctx.now() - origin_).count());
    for (const auto& news : world_->take_news()) ctx.log(Severity::warning, news);
    show(ctx);
    return *world_;
  }

  /// Publishes what changed: the site (walkways, checkpoints) and the robot (docs/sim.md).
  void show(Context& ctx) {
    if (world_->site_revision() != site_shown_) {
      site_shown_ = world_->site_revision();
      ctx.publish("sim/site", world_->site_json());
    }
    if (world_->robot_revision() != robot_shown_) {
      robot_shown_ = world_->robot_revision();
      ctx.publish("sim/robot", world_->robot_json());
    }
  }

private:
  std::optional<World> world_;
  Time origin_{};
  std::set<const State*> alive_;
  std::uint64_t site_shown_ = 0;
  std::uint64_t robot_shown_ = 0;
};

/// Joins and leaves the shared world with the behavior's lifecycle.
class SimState : public State {
public:
  void on_start(Context& ctx) override { Sim::instance().started(this, ctx); }
  void on_stop(Context&) override { Sim::instance().stopped(this); }

protected:
  static World& world(Context& ctx) { return Sim::instance().world(ctx); }
  static void show(Context& ctx) { Sim::instance().show(ctx); }
};

ParameterSpec checkpoint_parameter() {
  return {.name = "checkpoint", .type = ParamType::text, .doc = "the checkpoint's id in the site file (cp1, ...)"};
}

const Checkpoint& checkpoint_of(Context& ctx, World& w, const std::string& id) {
  const Checkpoint* cp = w.site().checkpoint(id);
  if (!cp) throw RuntimeError(ctx.path(), "checkpoint '" + id + "' is not in the site '" + w.site().name + "'");
  return *cp;
}

// ---- navigation ----

/// Drives to a node along the shortest path; replans on its own when a walkway on it collapses.
class Navigate : public SimState {
public:
  void on_enter(Context& ctx) override {
    decided_.reset();
    World& w = world(ctx);
    const std::string node = goal(ctx, w);
    if (!w.drive_to(node)) {
      ctx.log(Severity::warning, "no path to " + node + " is left");
      decided_ = "unreachable";
      return;
    }
    if (!w.arrived()) ctx.log(Severity::info, "driving to " + node + " via " + join(w.path()));
  }

  Outcome execute(Context& ctx) override {
    World& w = world(ctx);
    if (!decided_) {
      if (w.arrived()) {
        decided_ = "reached";
      } else if (w.unreachable()) {
        decided_ = "unreachable";
      } else if (w.replanned()) {
        decided_ = "blocked";
      }
      if (decided_) w.halt();
    }
    return decided_ ? ctx.outcome(*decided_) : Outcome::none();
  }

  void on_exit(Context& ctx) override { world(ctx).halt(); }
  void on_pause(Context& ctx) override { world(ctx).halt(); }
  void on_resume(Context& ctx) override {
    World& w = world(ctx);
    if (!decided_ && !w.drive_to(goal(ctx, w))) decided_ = "unreachable";
  }

protected:
  virtual std::string goal(Context& ctx, World& w) const = 0;

  static StateSpec spec_with(std::string description, ParameterSpec parameter) {
    return {.description = std::move(description),
            .outcomes = {"reached", "blocked", "unreachable"},
            .parameters = {std::move(parameter)}};
  }

private:
  static std::string join(const std::vector<std::string>& nodes) {
    std::string out;
    for (const auto& n : nodes) out += (out.empty() ? "" : ", ") + n;
    return out;
  }

  std::optional<std::string> decided_;
};

class NavigateToCheckpoint final : public Navigate {
public:
  explicit NavigateToCheckpoint(const Parameters& p) : checkpoint_(p.get<std::string>("checkpoint")) {}
  static StateSpec spec() {
    return spec_with(
        "Drives to a checkpoint along the shortest path of walkways. 'reached' when there; 'blocked' when a walkway "
        "on the path collapsed and the robot replanned (it stops: enter again to drive the new path); "
        "'unreachable' when no path is left.",
        checkpoint_parameter());
  }

protected:
  std::string goal(Context& ctx, World& w) const override { return checkpoint_of(ctx, w, checkpoint_).node; }

private:
  std::string checkpoint_;
};

class NavigateToNode final : public Navigate {
public:
  explicit NavigateToNode(const Parameters& p) : node_(p.get<std::string>("node")) {}
  static StateSpec spec() {
    return spec_with("Drives to a node of the site (the start, a junction) like NavigateToCheckpoint.",
                     {.name = "node", .type = ParamType::text, .doc = "the node's id in the site file"});
  }

protected:
  std::string goal(Context& ctx, World& w) const override {
    if (!w.site().node(node_)) throw RuntimeError(ctx.path(), "node '" + node_ + "' is not in the site");
    return node_;
  }

private:
  std::string node_;
};

// ---- arm and flippers ----

class PositionArm final : public SimState {
public:
  explicit PositionArm(const Parameters& p) : height_(p.get<double>("height")) {}
  static StateSpec spec() {
    return {.description =
                "Lifts or lowers the sensor arm so that the camera is at a height above ground, counting the "
                "flippers' lift. 'done' when the arm stopped moving; 'failed' when the height is beyond what the "
                "arm was built to reach. A damaged arm stops lower and still says 'done': it does not notice.",
            .outcomes = {"done", "failed"},
            .parameters = {{.name = "height",
                            .type = ParamType::number,
                            .doc = "the camera's height above ground, in metres",
                            .min = 0.0,
                            .max = 10.0}}};
  }
  void on_enter(Context& ctx) override {
    World& w = world(ctx);
    ok_ = w.lift_arm(height_);
    if (!ok_) ctx.log(Severity::warning, "the arm cannot reach " + metres(height_));
  }
  Outcome execute(Context& ctx) override {
    World& w = world(ctx);
    if (!ok_) return ctx.outcome("failed");
    return w.arm_moving() ? Outcome::none() : ctx.outcome("done");
  }

private:
  double height_;
  bool ok_ = false;
};

class SetFlippers final : public SimState {
public:
  explicit SetFlippers(const Parameters& p) : deployed_(p.get<bool>("deployed")) {}
  static StateSpec spec() {
    return {.description =
                "Deploys the tracked flippers, which raise the body and so the camera, or retracts "
                "them. 'done' when they stopped moving.",
            .outcomes = {"done"},
            .parameters = {{.name = "deployed",
                            .type = ParamType::boolean,
                            .default_value = true,
                            .doc = "true: deploy them; false: retract them"}}};
  }
  void on_enter(Context& ctx) override { world(ctx).set_flippers(deployed_); }
  Outcome execute(Context& ctx) override {
    return world(ctx).flippers_moving() ? Outcome::none() : ctx.outcome("done");
  }

private:
  bool deployed_;
};

// ---- the camera ----

class Measure : public SimState {
public:
  Measure(const Parameters& p, Device device) : checkpoint_(p.get<std::string>("checkpoint")), device_(device) {}
  void on_enter(Context& ctx) override {
    World& w = world(ctx);
    (void)checkpoint_of(ctx, w, checkpoint_);
    until_ = w.time() + w.site().robot.camera_seconds;
  }
  Outcome execute(Context& ctx) override {
    World& w = world(ctx);
    if (w.time() < until_) return Outcome::none();
    const auto reading = w.read(checkpoint_, device_);
    if (!reading) {
      ctx.log(Severity::warning, "no " + std::string(to_string(device_)) + " of " + checkpoint_ + " in view");
      return ctx.outcome("failed");
    }
    const Checkpoint& cp = checkpoint_of(ctx, w, checkpoint_);
    ctx.set("reading", *reading);
    ctx.log(Severity::info, checkpoint_ + ": the " + std::string(to_string(device_)) + " reads " +
                                number_text(*reading) + (cp.unit.empty() ? "" : " " + cp.unit) + " (camera at " +
                                metres(w.camera_height()) + ")");
    return ctx.outcome("done");
  }

protected:
  static StateSpec spec_for(Device device) {
    const std::string what = device == Device::gauge ? "dial gauge" : "valve lever";
    return {.description = "Reads the " + what +
                           " of a checkpoint with the camera (it takes the camera's time). "
                           "'done' with the reading; the reading is garbage when the camera is lower than the " +
                           what + ". 'failed' when no " + what + " of that checkpoint is in view.",
            .outcomes = {"done", "failed"},
            .output_keys = {{"reading", "what the camera read"}},
            .parameters = {checkpoint_parameter()}};
  }

private:
  std::string checkpoint_;
  Device device_;
  double until_ = 0;
};

class MeasureGauge final : public Measure {
public:
  explicit MeasureGauge(const Parameters& p) : Measure(p, Device::gauge) {}
  static StateSpec spec() { return spec_for(Device::gauge); }
};

class MeasureLever final : public Measure {
public:
  explicit MeasureLever(const Parameters& p) : Measure(p, Device::lever) {}
  static StateSpec spec() { return spec_for(Device::lever); }
};

// ---- the report ----

class ReportCheckpoint final : public SimState {
public:
  explicit ReportCheckpoint(const Parameters& p)
      : checkpoint_(p.get<std::string>("checkpoint")), limit_(p.get<double>("limit")), above_(p.get<bool>("above")) {}
  static StateSpec spec() {
    return {.description =
                "Reports a checkpoint as measured with its reading, and decides whether its machine "
                "must be shut down: when the reading is above the limit (or below it, with above: false).",
            .outcomes = {"reported"},
            .input_keys = {{"reading", "the checkpoint's reading"}},
            .output_keys = {{"shut_down", "true when the machine must be shut down"}},
            .parameters = {checkpoint_parameter(),
                           {.name = "limit", .type = ParamType::number, .doc = "the safe limit of the reading"},
                           {.name = "above",
                            .type = ParamType::boolean,
                            .default_value = true,
                            .doc = "true: a reading above the limit is unsafe; false: one below it"}}};
  }
  Outcome execute(Context& ctx) override {
    World& w = world(ctx);
    const Checkpoint& cp = checkpoint_of(ctx, w, checkpoint_);
    const double reading = ctx.input<double>("reading");
    const bool shut = above_ ? reading > limit_ : reading < limit_;
    w.report(checkpoint_, CheckpointStatus::measured, reading, shut);
    show(ctx);
    ctx.set("shut_down", shut);
    ctx.log(shut ? Severity::warning : Severity::info,
            checkpoint_ + " measured: " + number_text(reading) + (cp.unit.empty() ? "" : " " + cp.unit) + ", " +
                (shut ? cp.machine + " must be shut down" : cp.machine + " is safe"));
    return ctx.outcome("reported");
  }

private:
  std::string checkpoint_;
  double limit_;
  bool above_;
};

class SkipCheckpoint final : public SimState {
public:
  explicit SkipCheckpoint(const Parameters& p)
      : checkpoint_(p.get<std::string>("checkpoint")), reason_(p.get<std::string>("reason")) {}
  static StateSpec spec() {
    return {
        .description = "Reports a checkpoint as skipped: it is not measured in this mission.",
        .outcomes = {"done"},
        .parameters = {checkpoint_parameter(),
                       {.name = "reason", .type = ParamType::text, .default_value = "", .doc = "why, for the log"}}};
  }
  Outcome execute(Context& ctx) override {
    World& w = world(ctx);
    (void)checkpoint_of(ctx, w, checkpoint_);
    w.report(checkpoint_, CheckpointStatus::skipped);
    show(ctx);
    ctx.log(Severity::warning, checkpoint_ + " skipped" + (reason_.empty() ? "" : ": " + reason_));
    return ctx.outcome("done");
  }

private:
  std::string checkpoint_;
  std::string reason_;
};

class ReportMission final : public SimState {
public:
  static StateSpec spec() {
    return {.description =
                "Reports the mission's result: the checkpoints measured and skipped, and the machines "
                "to shut down.",
            .outcomes = {"done"},
            .output_keys = {{"shut_down", "the machines to shut down (a list of names)"}}};
  }
  Outcome execute(Context& ctx) override {
    World& w = world(ctx);
    const auto machines = w.shut_down();
    std::string text;
    for (const auto& cp : w.site().checkpoints) {
      text += (text.empty() ? "" : ", ") + cp.id + " " + std::string(to_string(w.status(cp.id)));
    }
    std::string shut;
    for (const auto& m : machines) shut += (shut.empty() ? "" : ", ") + m;
    ctx.set("shut_down", Value(machines));
    ctx.log(Severity::info, "mission report: " + text + "; shut down: " + (shut.empty() ? "nothing" : shut));
    return ctx.outcome("done");
  }
};

void register_states(StateRegistry& registry) {
  registry.add<NavigateToCheckpoint>("NavigateToCheckpoint");
  registry.add<NavigateToNode>("NavigateToNode");
  registry.add<PositionArm>("PositionArm");
  registry.add<SetFlippers>("SetFlippers");
  registry.add<MeasureGauge>("MeasureGauge");
  registry.add<MeasureLever>("MeasureLever");
  registry.add<ReportCheckpoint>("ReportCheckpoint");
  registry.add<SkipCheckpoint>("SkipCheckpoint");
  registry.add<ReportMission>("ReportMission");
}

}  // namespace

}  // namespace tandem::sim

TANDEM_PLUGIN(tandem::sim::register_states);
