// Two states of a rescue robot, as a Tandem plugin: a countdown before the robot moves off, and a
// battery check that branches on a userdata value.
#include <tandem/core.hpp>
#include <tandem/model/plugin.hpp>

#include <string>

namespace rescue {

/// Counts down one step per tick, announcing each, then finishes with `go`.
class Countdown final : public tandem::State {
 public:
  explicit Countdown(const tandem::Parameters& p) : from_(p.get<int>("from")) {}

  static tandem::StateSpec spec() {
    return {.description = "Counts down aloud, one number per tick, before the robot moves off; then 'go'.",
            .outcomes = {"go"},
            .output_keys = {{"remaining", "the number last announced"}},
            .parameters = {{.name = "from",
                            .type = tandem::ParamType::integer,
                            .default_value = 3,
                            .doc = "the number to count down from",
                            .min = 0.0,
                            .max = 60.0}}};
  }

  void on_enter(tandem::Context&) override { next_ = from_; }

  tandem::Outcome execute(tandem::Context& ctx) override {
    ctx.set("remaining", next_);
    if (next_ == 0) return ctx.outcome("go");
    ctx.log(tandem::Severity::info, std::to_string(next_) + "...");
    --next_;
    return tandem::Outcome::none();
  }

 private:
  int from_;
  int next_ = 0;
};

/// Branches on the battery level: `ok` above the threshold, `low` otherwise.
class CheckBattery final : public tandem::State {
 public:
  explicit CheckBattery(const tandem::Parameters& p) : threshold_(p.get<double>("threshold")) {}

  static tandem::StateSpec spec() {
    return {.description = "Checks the battery level against a threshold: 'ok' above it, 'low' at or below.",
            .outcomes = {"ok", "low"},
            .input_keys = {{"battery", "the battery level, in percent"}},
            .parameters = {{.name = "threshold",
                            .type = tandem::ParamType::number,
                            .default_value = 20.0,
                            .doc = "the level at or below which the battery counts as low, in percent",
                            .min = 0.0,
                            .max = 100.0}}};
  }

  tandem::Outcome execute(tandem::Context& ctx) override {
    return ctx.outcome(ctx.input<double>("battery") > threshold_ ? "ok" : "low");
  }

 private:
  double threshold_;
};

void register_states(tandem::StateRegistry& registry) {
  registry.add<Countdown>("RescueCountdown");
  registry.add<CheckBattery>("RescueCheckBattery");
}

}  // namespace rescue

TANDEM_PLUGIN(rescue::register_states);
