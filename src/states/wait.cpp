#include "tandem/states/wait.hpp"

#include <chrono>

namespace tandem::states {

Wait::Wait(const Parameters& parameters)
    : duration_(
          std::chrono::duration_cast<Duration>(std::chrono::duration<double>(parameters.get<double>("seconds")))) {}

StateSpec Wait::spec() {
  return {.description =
              "Waits for a number of seconds on the behavior's clock, then finishes with 'done'. Time "
              "spent paused does not count. It finishes on the first tick after the time is up, so "
              "its tick rate sets the precision.",
          .outcomes = {"done"},
          .parameters = {{.name = "seconds",
                          .type = ParamType::number,
                          .default_value = 1.0,
                          .doc = "how long to wait, in seconds",
                          .min = 0.0,
                          .max = 1e9}}};
}

void Wait::on_enter(Context& ctx) {
  deadline_ = ctx.now() + duration_;
  paused_ = false;
}

Outcome Wait::execute(Context& ctx) {
  return ctx.now() >= deadline_ ? ctx.outcome("done") : Outcome::none();
}

void Wait::on_pause(Context& ctx) {
  paused_at_ = ctx.now();
  paused_ = true;
}

void Wait::on_resume(Context& ctx) {
  if (paused_) deadline_ += ctx.now() - paused_at_;
  paused_ = false;
}

}  // namespace tandem::states
