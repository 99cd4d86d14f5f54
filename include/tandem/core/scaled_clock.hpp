#pragma once
// Real time, faster: `scale` seconds of this clock pass per real second. The simulated site's demo
// plays a long mission in a short while and still waits for its operator in real time (docs/sim.md).
// To an executive it is not real time: it sleeps through the clock (a tick period of 100 ms lasts
// 100 ms / scale), never on a timer of its own.

#include <chrono>
#include <cstdint>
#include <thread>

#include "tandem/core/clock.hpp"

namespace tandem {

class ScaledClock final : public Clock {
public:
  explicit ScaledClock(double scale) : scale_(scale > 0 ? scale : 1.0), origin_(std::chrono::steady_clock::now()) {}

  [[nodiscard]] Time now() const override {
    const auto real = std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - origin_);
    return Time(static_cast<std::int64_t>(static_cast<double>(real.count()) * scale_));
  }
  void sleep_until(Time t) override {
    const Duration wait = t == Time::max() ? std::chrono::hours(1) : t - now();
    if (wait > Duration::zero()) {
      std::this_thread::sleep_for(Duration(static_cast<std::int64_t>(static_cast<double>(wait.count()) / scale_)));
    }
  }
  [[nodiscard]] bool real_time() const noexcept override { return false; }
  [[nodiscard]] double scale() const noexcept { return scale_; }

private:
  double scale_;
  std::chrono::steady_clock::time_point origin_;
};

}  // namespace tandem
