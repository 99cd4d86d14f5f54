#pragma once
// SetUserdata: writes a fixed value to a userdata key.

#include "tandem/core/state.hpp"

namespace tandem::states {

/// Writes parameter `value` to output key `data` (remap it to the key to set), then finishes with
/// `done`.
class SetUserdata final : public State {
public:
  explicit SetUserdata(const Parameters& parameters);
  [[nodiscard]] static StateSpec spec();

  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  Value value_;
};

}  // namespace tandem::states
