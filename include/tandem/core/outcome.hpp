#pragma once
// What one tick of a state produced: nothing yet, one of its outcomes (by index into its declared
// outcomes), or the reserved `preempted`. Indices, not names: the tick path never compares strings.

#include <cstdint>

namespace tandem {

class Outcome {
public:
  constexpr Outcome() noexcept = default;
  constexpr explicit Outcome(std::size_t index) noexcept : value_(static_cast<std::int32_t>(index)) {}

  [[nodiscard]] static constexpr Outcome none() noexcept { return {}; }
  [[nodiscard]] static constexpr Outcome preempted() noexcept {
    Outcome o;
    o.value_ = preempted_value;
    return o;
  }

  [[nodiscard]] constexpr bool has_value() const noexcept { return value_ != none_value; }
  [[nodiscard]] constexpr explicit operator bool() const noexcept { return has_value(); }
  [[nodiscard]] constexpr bool is_preempted() const noexcept { return value_ == preempted_value; }
  /// Index into the state's outcomes; only meaningful when has_value() and !is_preempted().
  [[nodiscard]] constexpr std::size_t index() const noexcept { return static_cast<std::size_t>(value_); }
  /// The index for events and the link: -1 for none and for preempted.
  [[nodiscard]] constexpr int wire_index() const noexcept { return value_ >= 0 ? value_ : -1; }

  friend constexpr bool operator==(Outcome, Outcome) noexcept = default;

private:
  static constexpr std::int32_t none_value = -1;
  static constexpr std::int32_t preempted_value = -2;
  std::int32_t value_ = none_value;
};

}  // namespace tandem
