#pragma once
// Wait: lets time pass on the behavior's clock (FlexBE's WaitState).

#include "tandem/core/state.hpp"

namespace tandem::states {

/// Finishes with `done` once `seconds` have passed on the behavior's clock since it was entered.
/// Time spent paused does not count: after a pause it waits only for what was left.
class Wait final : public State {
public:
  explicit Wait(const Parameters& parameters);
  [[nodiscard]] static StateSpec spec();

  void on_enter(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;
  void on_pause(Context& ctx) override;
  void on_resume(Context& ctx) override;

private:
  Duration duration_;
  Time deadline_{};
  Time paused_at_{};
  bool paused_ = false;
};

}  // namespace tandem::states
