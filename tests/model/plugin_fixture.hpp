#pragma once
// States shared by the test plugins (plugin_*.cpp built as MODULE libraries by plugin.cmake).

#include <string>

#include "tandem/core.hpp"
#include "tandem/model/plugin.hpp"

namespace fixture {

/// Logs "beep" when entered and finishes with `done`.
class Beep final : public tandem::State {
 public:
  static tandem::StateSpec spec() { return {.description = "Beeps once.", .outcomes = {"done"}}; }
  void on_enter(tandem::Context& ctx) override { ctx.log(tandem::Severity::info, "beep"); }
  tandem::Outcome execute(tandem::Context& ctx) override { return ctx.outcome("done"); }
};

/// Counts `count` ticks into output key `counted`, then finishes with `done`.
class Counter final : public tandem::State {
 public:
  explicit Counter(const tandem::Parameters& p) : count_(p.get<int>("count")) {}
  static tandem::StateSpec spec() {
    return {.description = "Counts ticks.",
            .outcomes = {"done"},
            .output_keys = {{"counted", "ticks counted"}},
            .parameters = {{.name = "count",
                            .type = tandem::ParamType::integer,
                            .default_value = 3,
                            .doc = "ticks to count",
                            .min = 0.0}}};
  }
  void on_enter(tandem::Context&) override { counted_ = 0; }
  tandem::Outcome execute(tandem::Context& ctx) override {
    ctx.set("counted", counted_);
    if (counted_ >= count_) return ctx.outcome("done");
    ++counted_;
    return tandem::Outcome::none();
  }

 private:
  int count_;
  int counted_ = 0;
};

}  // namespace fixture
