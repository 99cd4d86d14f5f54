#pragma once
// Stand-ins for the generic states, with the names and interfaces of tandem/states (Log, Wait,
// Calculation, ...), so that the model's tests check and build documents without Lua. Each one
// writes 0 to its output keys and finishes with its first outcome, or with the outcome its
// "suggestion" parameter names.

#include <memory>
#include <string>
#include <vector>

#include "tandem/core.hpp"

namespace tandem::model::fixtures {

class StandIn final : public tandem::State {
 public:
  explicit StandIn(const Parameters& p)
      : suggestion_(p.find("suggestion") ? p.at("suggestion").get<std::string>() : "") {}
  Outcome execute(Context& ctx) override {
    (void)ctx;
    return Outcome(0);
  }
  std::string suggestion_;
};

inline ParameterSpec param(std::string name, ParamType type, std::optional<Value> default_value = std::nullopt,
                           std::vector<std::string> options = {}) {
  ParameterSpec p;
  p.name = std::move(name);
  p.type = type;
  p.default_value = std::move(default_value);
  p.options = std::move(options);
  return p;
}

/// The names a list parameter holds (a list of texts, or one text of comma-separated names).
inline std::vector<std::string> names_in(const Value& v) {
  std::vector<std::string> out;
  if (v.is_array()) {
    for (const auto& x : v) out.push_back(x.is_string() ? x.get<std::string>() : x.dump());
  } else if (v.is_string()) {
    std::string s = v.get<std::string>(), cur;
    for (char c : s) {
      if (c == ',') {
        if (!cur.empty()) out.push_back(cur);
        cur.clear();
      } else if (c != ' ') {
        cur += c;
      }
    }
    if (!cur.empty()) out.push_back(cur);
  }
  return out;
}

inline std::shared_ptr<Implementation> stand_in(std::string name, StateSpec spec,
                                                std::function<StateSpec(const Parameters&)> specialize = {}) {
  auto impl = std::make_shared<Implementation>();
  impl->name = std::move(name);
  impl->spec = std::move(spec);
  impl->specialize = std::move(specialize);
  impl->create = [](const Parameters& p) -> std::unique_ptr<tandem::State> { return std::make_unique<StandIn>(p); };
  impl->origin = "model test stand-in";
  return impl;
}

/// A registry with stand-ins of every generic state.
inline StateRegistry generic_stand_ins() {
  StateRegistry r;
  const auto severity = param("severity", ParamType::enumeration, Value("info"), {"debug", "info", "warning", "error"});
  r.add(stand_in(
      "Log", {.description = "logs", .outcomes = {"done"}, .parameters = {param("text", ParamType::text), severity}}));
  r.add(stand_in("LogKey", {.description = "logs a key",
                            .outcomes = {"done"},
                            .input_keys = {{"data", ""}},
                            .parameters = {param("text", ParamType::text, Value("{}")), severity}}));
  {
    auto seconds = param("seconds", ParamType::number, Value(1.0));
    seconds.min = 0.0;
    r.add(stand_in("Wait", {.description = "waits", .outcomes = {"done"}, .parameters = {seconds}}));
  }
  r.add(stand_in("Calculation", {.description = "calculates",
                                 .outcomes = {"done"},
                                 .input_keys = {{"input_value", ""}},
                                 .output_keys = {{"output_value", ""}},
                                 .parameters = {param("expression", ParamType::text)}}));
  const StateSpec flexible_calculation{
      .description = "calculates from several keys",
      .outcomes = {"done"},
      .output_keys = {{"output_value", ""}},
      .parameters = {param("expression", ParamType::text), param("input_keys", ParamType::any)}};
  r.add(stand_in("FlexibleCalculation", flexible_calculation, [flexible_calculation](const Parameters& p) {
    StateSpec s = flexible_calculation;
    for (auto& k : names_in(p.at("input_keys"))) s.input_keys.push_back({k, ""});
    return s;
  }));
  r.add(stand_in("CheckCondition", {.description = "checks",
                                    .outcomes = {"true", "false"},
                                    .input_keys = {{"input_value", ""}},
                                    .parameters = {param("predicate", ParamType::text)}}));
  const StateSpec flexible_check{
      .description = "checks several keys",
      .outcomes = {"true", "false"},
      .parameters = {param("predicate", ParamType::text), param("input_keys", ParamType::any)}};
  r.add(stand_in("FlexibleCheckCondition", flexible_check, [flexible_check](const Parameters& p) {
    StateSpec s = flexible_check;
    for (auto& k : names_in(p.at("input_keys"))) s.input_keys.push_back({k, ""});
    return s;
  }));
  const StateSpec decision{.description = "decides",
                           .outcomes = {"low", "high"},
                           .input_keys = {{"input_value", ""}},
                           .parameters = {param("outcomes", ParamType::any), param("expression", ParamType::text)}};
  r.add(stand_in("Decision", decision, [decision](const Parameters& p) {
    StateSpec s = decision;
    s.outcomes = names_in(p.at("outcomes"));
    if (s.outcomes.empty()) throw LogicError("Decision, parameter 'outcomes': name at least one outcome");
    return s;
  }));
  const StateSpec operator_decision{
      .description = "asks the operator",
      .outcomes = {"continue", "abort"},
      .parameters = {param("outcomes", ParamType::any), param("hint", ParamType::text, Value("")),
                     param("suggestion", ParamType::text, Value(""))}};
  r.add(stand_in("OperatorDecision", operator_decision, [operator_decision](const Parameters& p) {
    StateSpec s = operator_decision;
    s.outcomes = names_in(p.at("outcomes"));
    if (s.outcomes.empty()) throw LogicError("OperatorDecision, parameter 'outcomes': name at least one outcome");
    return s;
  }));
  r.add(stand_in(
      "Input",
      {.description = "asks for data",
       .outcomes = {"received", "aborted"},
       .output_keys = {{"data", ""}},
       .parameters = {param("type", ParamType::enumeration, Value("text"),
                            {"number", "text", "point2d", "point3d", "pose", "selection"}),
                      param("prompt", ParamType::text, Value("")), param("options", ParamType::any, Value::array()),
                      param("min", ParamType::any, Value(nullptr)), param("max", ParamType::any, Value(nullptr))}}));
  r.add(stand_in("SetUserdata", {.description = "sets a key",
                                 .outcomes = {"done"},
                                 .output_keys = {{"data", ""}},
                                 .parameters = {param("value", ParamType::any)}}));
  return r;
}

}  // namespace tandem::model::fixtures
