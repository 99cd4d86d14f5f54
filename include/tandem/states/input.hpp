#pragma once
// Input: asks the operator for typed data (FlexBE's InputState).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/state.hpp"

namespace tandem::states {

enum class InputType { number, text, point2d, point3d, pose, selection };
[[nodiscard]] std::string_view to_string(InputType type) noexcept;
[[nodiscard]] std::optional<InputType> parse_input_type(std::string_view name) noexcept;

/// Sends an input request to the operator when entered and waits for the answer. An answer that
/// fits the type is written, normalised, to output key `data` and the state finishes with
/// `received`; one that does not fit is refused: the state asks again, saying what was wrong. A null
/// answer cancels: the state finishes with `aborted`.
///
/// The request (the data of the `input_requested` event) is an object:
///   {"type": "point2d", "prompt": "...", "format": "<what an answer looks like>", "attempt": 1,
///    "options": [...] (selection), "min"/"max" (number, when given), "error": "..." (on a retry)}
/// Accepted answers and what `data` becomes:
///   number     a number, or a text holding one             -> the number
///   text       a text                                      -> the text
///   point2d    {"x", "y"} or [x, y]                        -> {"x", "y"}
///   point3d    {"x", "y", "z"} or [x, y, z]                -> {"x", "y", "z"}
///   pose       {"position": point3d, "orientation": {"x", "y", "z", "w"} or [x, y, z, w]}; without
///              an orientation the identity               -> the same, quaternion normalised
///   selection  one of `options` (its text, or its index)   -> the option's text
class Input final : public State {
public:
  explicit Input(const Parameters& parameters);
  [[nodiscard]] static StateSpec spec();

  /// What fits: the value to write, or why the answer does not fit.
  struct Checked {
    std::optional<Value> value;
    std::string error;
  };
  [[nodiscard]] Checked check(const Value& answer) const;
  /// The request sent to the operator; `error` says why the previous answer was refused.
  [[nodiscard]] Value request(int attempt, const std::string& error) const;

  void on_enter(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  InputType type_;
  std::string prompt_;
  std::vector<std::string> options_;
  std::optional<double> min_, max_;
  int attempt_ = 0;
};

}  // namespace tandem::states
