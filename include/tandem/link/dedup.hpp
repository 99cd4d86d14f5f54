#pragma once
// Duplicate commands. A client that has not seen the feedback of a command sends it again (after
// a reconnect, or when the feedback is late), so the robot may receive it twice; the
// Deduplicator makes sure it is applied once and that every copy gets the same feedback.
//
// The robot asks admit(id) for each command it receives: `fresh` means apply it; `pending` means
// it is being applied and its feedback will follow, so drop this copy; `answered` means it was
// applied, so send the remembered feedback again. complete() remembers a command's feedback.
// The last `capacity` commands are remembered, oldest forgotten first. Thread-safe.

#include <cstddef>
#include <deque>
#include <mutex>
#include <optional>
#include <unordered_map>

#include "tandem/link/message.hpp"

namespace tandem::link {

class Deduplicator {
public:
  explicit Deduplicator(std::size_t capacity = 4096);

  enum class Verdict : std::uint8_t { fresh, pending, answered };
  struct Admission {
    Verdict verdict = Verdict::fresh;
    std::optional<CommandFeedback> feedback;  ///< set when answered
  };

  /// Records `id` as pending when it is new.
  [[nodiscard]] Admission admit(CommandId id);
  /// Remembers the feedback of a command (one that was never admitted too).
  void complete(const CommandFeedback& feedback);

  [[nodiscard]] std::optional<CommandFeedback> feedback_of(CommandId id) const;
  [[nodiscard]] bool knows(CommandId id) const;
  [[nodiscard]] std::size_t size() const;
  [[nodiscard]] std::size_t capacity() const noexcept { return capacity_; }

private:
  void remember(CommandId id, std::optional<CommandFeedback> feedback);

  const std::size_t capacity_;
  mutable std::mutex mutex_;
  std::unordered_map<CommandId, std::optional<CommandFeedback>> known_;
  std::deque<CommandId> order_;  // oldest first
};

[[nodiscard]] std::string_view to_string(Deduplicator::Verdict verdict) noexcept;

}  // namespace tandem::link
