#pragma once
// Telemetry on a thin link: states publish the latest value of a topic as often as they like; the
// robot sends each topic at most once per period, always its latest value, and never drops the
// last one (a value that has to wait is sent when its period is over). Pure logic on a given
// clock, so that the rate is tested without timing; the onboard runs it on a thread of its own.

#include <chrono>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "tandem/link/message.hpp"

namespace tandem::link {

class TelemetryCoalescer {
public:
  using Clock = std::chrono::steady_clock;

  /// `period`: the shortest time between two values of one topic (zero: no limit).
  explicit TelemetryCoalescer(Clock::duration period) : period_(period) {}

  /// The latest value of a topic at `now`: returned when it may go at once, else kept (replacing
  /// any value of the topic still waiting) until due() gives it.
  [[nodiscard]] std::optional<Telemetry> offer(Telemetry telemetry, Clock::time_point now);
  /// The waiting values whose period is over at `now`, in topic order.
  [[nodiscard]] std::vector<Telemetry> due(Clock::time_point now);
  /// When the next waiting value is due; nullopt when none waits.
  [[nodiscard]] std::optional<Clock::time_point> next_due() const;
  /// Values offered but replaced by a newer one before they went.
  [[nodiscard]] std::uint64_t coalesced() const noexcept { return coalesced_; }

private:
  struct Topic {
    std::optional<Clock::time_point> last_sent;
    std::optional<Telemetry> waiting;
  };
  Clock::duration period_;
  std::map<std::string, Topic, std::less<>> topics_;
  std::uint64_t coalesced_ = 0;
};

}  // namespace tandem::link
