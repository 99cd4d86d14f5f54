#pragma once
// The clock is injected: real runs use SteadyClock, tests and the simulation use SimulatedClock,
// whose sleep advances time at once, so a ten-minute mission runs in milliseconds.

#include <chrono>
#include <cstdint>

namespace tandem {

/// Time since the clock's own epoch. Nanoseconds, signed 64 bit: ~292 years of range.
using Duration = std::chrono::nanoseconds;
using Time = std::chrono::nanoseconds;

/// A period from a rate in Hz (rate <= 0 means "as fast as ticked").
[[nodiscard]] constexpr Duration period_of(double rate_hz) noexcept {
  return rate_hz > 0 ? Duration(static_cast<std::int64_t>(1e9 / rate_hz)) : Duration::zero();
}

class Clock {
public:
  virtual ~Clock() = default;
  [[nodiscard]] virtual Time now() const = 0;
  /// Returns at or after `t` (immediately when `t` has passed).
  virtual void sleep_until(Time t) = 0;
  /// False for simulated time: an executive then never waits on a real timer.
  [[nodiscard]] virtual bool real_time() const noexcept { return true; }
};

class SteadyClock final : public Clock {
public:
  SteadyClock() : origin_(std::chrono::steady_clock::now()) {}
  [[nodiscard]] Time now() const override;
  void sleep_until(Time t) override;

private:
  std::chrono::steady_clock::time_point origin_;
};

/// Deterministic time: `now()` only moves when someone sleeps or advances it.
class SimulatedClock final : public Clock {
public:
  explicit SimulatedClock(Time start = Time::zero()) : now_(start) {}
  [[nodiscard]] Time now() const override { return now_; }
  void sleep_until(Time t) override {
    if (t > now_) now_ = t;
  }
  void advance(Duration d) { now_ += d; }
  [[nodiscard]] bool real_time() const noexcept override { return false; }

private:
  Time now_;
};

}  // namespace tandem
