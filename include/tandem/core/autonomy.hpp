#pragma once
// Autonomy levels (paper, Section V.A). An outcome guarded by level g is taken by the robot alone
// only if g < the current level; otherwise it waits for the operator's confirmation.

#include <cstdint>
#include <optional>
#include <string_view>

namespace tandem {

enum class Autonomy : std::uint8_t { off = 0, low = 1, high = 2, full = 3 };

/// The strict-less-than gate of the paper: true when an outcome requiring `required` may be
/// taken without the operator at `current`. An outcome that declares no level always passes.
[[nodiscard]] constexpr bool autonomy_allows(std::optional<Autonomy> required, Autonomy current) noexcept {
  return !required || static_cast<std::uint8_t>(*required) < static_cast<std::uint8_t>(current);
}

[[nodiscard]] constexpr std::string_view to_string(Autonomy level) noexcept {
  switch (level) {
    case Autonomy::off: return "off";
    case Autonomy::low: return "low";
    case Autonomy::high: return "high";
    case Autonomy::full: return "full";
  }
  return "off";
}

/// Parses "off", "low", "high", "full" (or 0..3); nullopt for anything else.
[[nodiscard]] constexpr std::optional<Autonomy> parse_autonomy(std::string_view text) noexcept {
  if (text == "off" || text == "0") return Autonomy::off;
  if (text == "low" || text == "1") return Autonomy::low;
  if (text == "high" || text == "2") return Autonomy::high;
  if (text == "full" || text == "3") return Autonomy::full;
  return std::nullopt;
}

}  // namespace tandem
