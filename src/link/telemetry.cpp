#include "tandem/link/telemetry.hpp"

namespace tandem::link {

std::optional<Telemetry> TelemetryCoalescer::offer(Telemetry telemetry, Clock::time_point now) {
  auto it = topics_.find(telemetry.topic);
  if (it == topics_.end()) it = topics_.emplace(telemetry.topic, Topic{}).first;
  Topic& topic = it->second;
  if (!topic.waiting && (!topic.last_sent || now - *topic.last_sent >= period_)) {
    topic.last_sent = now;
    return telemetry;
  }
  if (topic.waiting) ++coalesced_;
  topic.waiting = std::move(telemetry);
  return std::nullopt;
}

std::vector<Telemetry> TelemetryCoalescer::due(Clock::time_point now) {
  std::vector<Telemetry> out;
  for (auto& [name, topic] : topics_) {
    if (topic.waiting && (!topic.last_sent || now - *topic.last_sent >= period_)) {
      topic.last_sent = now;
      out.push_back(std::move(*topic.waiting));
      topic.waiting.reset();
    }
  }
  return out;
}

std::optional<TelemetryCoalescer::Clock::time_point> TelemetryCoalescer::next_due() const {
  std::optional<Clock::time_point> next;
  for (const auto& [name, topic] : topics_) {
    if (!topic.waiting) continue;
    const Clock::time_point at = topic.last_sent ? *topic.last_sent + period_ : Clock::time_point{};
    if (!next || at < *next) next = at;
  }
  return next;
}

}  // namespace tandem::link
