// Tutorial 1: a first behavior, built in code and run on the real clock.
//
// Two state implementations (the robot's capabilities), a state machine composing them, one
// outcome guarded by an autonomy level, and an operator who confirms it when the robot asks.
// Build and run:  scripts/demo.sh   (or build/bin/t01_first_behavior)

#include <cstdio>
#include <string>

#include "tandem/core.hpp"

using namespace tandem;
using namespace std::chrono_literals;

/// Drives towards a target `distance` metres away at 1 m per tick and writes its position.
class Approach final : public State {
public:
  explicit Approach(const Parameters& p) : distance_(p.get<double>("distance")) {}
  static StateSpec spec() {
    return {.description = "Drives towards a target and reports the position reached.",
            .outcomes = {"arrived"},
            .output_keys = {{"position", "metres driven"}},
            .parameters = {{.name = "distance",
                            .type = ParamType::number,
                            .default_value = 5.0,
                            .doc = "metres to drive",
                            .min = 0.0}}};
  }
  void on_enter(Context&) override { driven_ = 0; }
  Outcome execute(Context& ctx) override {
    driven_ += 1.0;
    ctx.set("position", driven_);
    if (driven_ < distance_) return Outcome::none();
    ctx.log(Severity::info, "arrived after " + std::to_string(driven_) + " m");
    return ctx.outcome("arrived");
  }

private:
  double distance_;
  double driven_ = 0;
};

/// Reads the position and says whether the site looks safe.
class Inspect final : public State {
public:
  static StateSpec spec() {
    return {.description = "Inspects the site at the current position.",
            .outcomes = {"safe", "unsafe"},
            .input_keys = {{"position", "where the robot is"}}};
  }
  Outcome execute(Context& ctx) override {
    return ctx.outcome(ctx.input<double>("position") > 3.0 ? "safe" : "unsafe");
  }
};

/// Prints the events an operator would see, and plays the operator: confirms what the robot asks.
class Operator final : public Observer {
public:
  explicit Operator(Behavior& b) : behavior_(b) {}
  void on_event(const Event& e) override {
    const double t = std::chrono::duration<double>(e.time).count();
    switch (e.kind) {
      case EventKind::entered: std::printf("%6.2fs  enter    %s\n", t, std::string(e.path).c_str()); break;
      case EventKind::exited:
        if (e.outcome >= 0) {
          std::printf("%6.2fs  outcome  %s -> %s\n", t, std::string(e.path).c_str(),
                      std::string(e.outcome_name).c_str());
        }
        break;
      case EventKind::outcome_requested:
        std::printf("%6.2fs  request  %s wants '%s', which requires autonomy above '%s': the operator confirms\n", t,
                    std::string(e.path).c_str(), std::string(e.outcome_name).c_str(),
                    std::string(to_string(e.autonomy)).c_str());
        behavior_.submit({.id = ++ids_, .action = command::Confirm{std::string(e.path), std::string(e.outcome_name)}});
        break;
      case EventKind::log: std::printf("%6.2fs  log      %s\n", t, std::string(e.message).c_str()); break;
      case EventKind::behavior_finished:
        std::printf("%6.2fs  finished with '%s'\n", t, std::string(e.outcome_name).c_str());
        break;
      case EventKind::behavior_failed: std::printf("%6.2fs  failed: %s\n", t, std::string(e.message).c_str()); break;
      default: break;
    }
  }

private:
  Behavior& behavior_;
  CommandId ids_ = 0;
};

int main() {
  auto root = StateMachineBuilder()
                  .outcomes({"done", "aborted"})
                  .add<Approach>("approach", {{"distance", 4.0}}, {.transitions = {{"arrived", "inspect"}}})
                  .add<Inspect>("inspect", {},
                                {.transitions = {{"safe", "done"}, {"unsafe", "aborted"}},
                                 // Declaring the site safe is critical: at autonomy low it waits for the operator.
                                 .autonomy = {{"safe", Autonomy::low}, {"unsafe", Autonomy::full}}})
                  .build();
  Behavior behavior(std::move(root), {.name = "first_behavior", .autonomy = Autonomy::low});
  Operator op(behavior);
  behavior.add_observer(op);
  SteadyClock clock;
  const BehaviorStatus status = run(behavior, clock, 10s);
  return status == BehaviorStatus::finished && behavior.outcome() == "done" ? 0 : 1;
}
