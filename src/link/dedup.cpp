#include "tandem/link/dedup.hpp"

#include <algorithm>

namespace tandem::link {

Deduplicator::Deduplicator(std::size_t capacity) : capacity_(std::max<std::size_t>(capacity, 1)) {}

Deduplicator::Admission Deduplicator::admit(CommandId id) {
  const std::lock_guard lock(mutex_);
  if (const auto it = known_.find(id); it != known_.end()) {
    if (it->second) return {Verdict::answered, it->second};
    return {Verdict::pending, std::nullopt};
  }
  remember(id, std::nullopt);
  return {Verdict::fresh, std::nullopt};
}

void Deduplicator::complete(const CommandFeedback& feedback) {
  const std::lock_guard lock(mutex_);
  if (const auto it = known_.find(feedback.command); it != known_.end()) {
    it->second = feedback;
    return;
  }
  remember(feedback.command, feedback);
}

void Deduplicator::remember(CommandId id, std::optional<CommandFeedback> feedback) {
  while (order_.size() >= capacity_) {
    known_.erase(order_.front());
    order_.pop_front();
  }
  known_.emplace(id, std::move(feedback));
  order_.push_back(id);
}

std::optional<CommandFeedback> Deduplicator::feedback_of(CommandId id) const {
  const std::lock_guard lock(mutex_);
  const auto it = known_.find(id);
  return it == known_.end() ? std::nullopt : it->second;
}

bool Deduplicator::knows(CommandId id) const {
  const std::lock_guard lock(mutex_);
  return known_.contains(id);
}

std::size_t Deduplicator::size() const {
  const std::lock_guard lock(mutex_);
  return known_.size();
}

std::string_view to_string(Deduplicator::Verdict verdict) noexcept {
  switch (verdict) {
    case Deduplicator::Verdict::fresh: return "fresh";
    case Deduplicator::Verdict::pending: return "pending";
    case Deduplicator::Verdict::answered: return "answered";
  }
  return "fresh";
}

}  // namespace tandem::link
