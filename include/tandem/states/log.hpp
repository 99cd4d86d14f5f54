#pragma once
// Log and LogKey: tell the operator something (FlexBE's LogState and LogKeyState).

#include <string>

#include "tandem/core/state.hpp"

namespace tandem::states {

/// Logs a fixed text when entered, then finishes with `done`.
class Log final : public State {
public:
  explicit Log(const Parameters& parameters);
  [[nodiscard]] static StateSpec spec();

  void on_enter(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string text_;
  Severity severity_;
};

/// Logs the value of its input key `data` when entered, then finishes with `done`.
class LogKey final : public State {
public:
  explicit LogKey(const Parameters& parameters);
  [[nodiscard]] static StateSpec spec();

  /// `text` with its first "{}" replaced by the value (text as is, anything else as JSON); without
  /// a "{}" the value follows the text.
  [[nodiscard]] static std::string format(const std::string& text, const Value& value);

  void on_enter(Context& ctx) override;
  [[nodiscard]] Outcome execute(Context& ctx) override;

private:
  std::string text_;
  Severity severity_;
};

/// The severity named by a `severity` parameter ("debug", "info", "warning", "error").
[[nodiscard]] Severity parse_severity(const std::string& name);

}  // namespace tandem::states
