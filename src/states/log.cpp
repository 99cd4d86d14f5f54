#include "tandem/states/log.hpp"

#include "tandem/core/error.hpp"

namespace tandem::states {

namespace {

ParameterSpec severity_parameter() {
  return {.name = "severity",
          .type = ParamType::enumeration,
          .default_value = "info",
          .doc = "how the operator's station shows the message: debug, info, warning or error",
          .options = {"debug", "info", "warning", "error"}};
}

}  // namespace

Severity parse_severity(const std::string& name) {
  if (name == "debug") return Severity::debug;
  if (name == "info") return Severity::info;
  if (name == "warning") return Severity::warning;
  if (name == "error") return Severity::error;
  throw LogicError("severity '" + name + "' is none of debug, info, warning, error");
}

Log::Log(const Parameters& parameters)
    : text_(parameters.get<std::string>("text")), severity_(parse_severity(parameters.get<std::string>("severity"))) {}

StateSpec Log::spec() {
  return {.description = "Logs a message to the operator when it is entered, then finishes with 'done'.",
          .outcomes = {"done"},
          .parameters = {{.name = "text", .type = ParamType::text, .doc = "the message"}, severity_parameter()}};
}

void Log::on_enter(Context& ctx) {
  ctx.log(severity_, text_);
}

Outcome Log::execute(Context& ctx) {
  return ctx.outcome("done");
}

LogKey::LogKey(const Parameters& parameters)
    : text_(parameters.get<std::string>("text")), severity_(parse_severity(parameters.get<std::string>("severity"))) {}

StateSpec LogKey::spec() {
  return {.description = "Logs the value of a userdata key when it is entered, then finishes with 'done'.",
          .outcomes = {"done"},
          .input_keys = {{"data", "the value to log"}},
          .parameters = {{.name = "text",
                          .type = ParamType::text,
                          .default_value = "{}",
                          .doc = "the message; its first {} is replaced by the value (text as it is, anything "
                                 "else as JSON); without {} the value follows the message"},
                         severity_parameter()}};
}

std::string LogKey::format(const std::string& text, const Value& value) {
  const std::string shown = value.is_string() ? value.get<std::string>() : value.dump();
  const auto at = text.find("{}");
  if (at == std::string::npos) return text.empty() ? shown : text + " " + shown;
  return text.substr(0, at) + shown + text.substr(at + 2);
}

void LogKey::on_enter(Context& ctx) {
  ctx.log(severity_, format(text_, ctx.get("data")));
}

Outcome LogKey::execute(Context& ctx) {
  return ctx.outcome("done");
}

}  // namespace tandem::states
