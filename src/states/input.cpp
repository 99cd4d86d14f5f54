#include "tandem/states/input.hpp"

#include <charconv>
#include <cmath>

#include "tandem/core/error.hpp"

namespace tandem::states {

namespace {

constexpr const char* input_types = "number, text, point2d, point3d, pose, selection";

std::string shown(const Value& v) {
  std::string text = v.dump();
  if (text.size() > 80) text = text.substr(0, 77) + "...";
  return text;
}

/// A finite number from a JSON number; nullopt otherwise.
std::optional<double> number_of(const Value& v) {
  if (!v.is_number()) return std::nullopt;
  const double d = v.get<double>();
  return std::isfinite(d) ? std::optional<double>(d) : std::nullopt;
}

/// x, y (and z) from {"x": .., "y": ..} or [x, y]; an error message when it does not fit.
std::optional<std::vector<double>> components(const Value& v, const std::vector<const char*>& names,
                                              std::string& error) {
  std::vector<double> out;
  if (v.is_array()) {
    if (v.size() != names.size()) {
      error = "a list of " + std::to_string(names.size()) + " numbers was expected, got " + std::to_string(v.size()) +
              " item(s)";
      return std::nullopt;
    }
    for (std::size_t i = 0; i < names.size(); ++i) {
      const auto d = number_of(v[i]);
      if (!d) {
        error = std::string("'") + names[i] + "' must be a number, got " + shown(v[i]);
        return std::nullopt;
      }
      out.push_back(*d);
    }
    return out;
  }
  if (v.is_object()) {
    for (const char* name : names) {
      const auto it = v.find(name);
      if (it == v.end()) {
        error = std::string("'") + name + "' is missing";
        return std::nullopt;
      }
      const auto d = number_of(*it);
      if (!d) {
        error = std::string("'") + name + "' must be a number, got " + shown(*it);
        return std::nullopt;
      }
      out.push_back(*d);
    }
    return out;
  }
  error = std::string("an object or a list was expected, got ") + type_name(v) + " " + shown(v);
  return std::nullopt;
}

Value point(const std::vector<double>& c, const std::vector<const char*>& names) {
  Value out = Value::object();
  for (std::size_t i = 0; i < names.size(); ++i) out[names[i]] = c[i];
  return out;
}

std::optional<double> optional_number(const Parameters& parameters, const char* name) {
  const Value& v = parameters.at(name);
  if (v.is_null()) return std::nullopt;
  if (auto d = number_of(v)) return d;
  throw LogicError(std::string("Input, parameter '") + name + "': expects a number or null, got " + shown(v));
}

}  // namespace

std::string_view to_string(InputType type) noexcept {
  switch (type) {
    case InputType::number: return "number";
    case InputType::text: return "text";
    case InputType::point2d: return "point2d";
    case InputType::point3d: return "point3d";
    case InputType::pose: return "pose";
    case InputType::selection: return "selection";
  }
  return "text";
}

std::optional<InputType> parse_input_type(std::string_view name) noexcept {
  for (const auto t : {InputType::number, InputType::text, InputType::point2d, InputType::point3d, InputType::pose,
                       InputType::selection}) {
    if (to_string(t) == name) return t;
  }
  return std::nullopt;
}

Input::Input(const Parameters& parameters)
    : type_(parse_input_type(parameters.get<std::string>("type")).value_or(InputType::text)),
      prompt_(parameters.get<std::string>("prompt")),
      min_(optional_number(parameters, "min")),
      max_(optional_number(parameters, "max")) {
  if (!parse_input_type(parameters.get<std::string>("type"))) {
    throw LogicError("Input, parameter 'type': '" + parameters.get<std::string>("type") + "' is none of " +
                     input_types);
  }
  const Value& options = parameters.at("options");
  if (!options.is_array())
    throw LogicError("Input, parameter 'options': expects a list of texts, got " + shown(options));
  for (const auto& o : options) {
    if (!o.is_string()) throw LogicError("Input, parameter 'options': expects a list of texts, got " + shown(o));
    options_.push_back(o.get<std::string>());
  }
  if (type_ == InputType::selection && options_.empty()) {
    throw LogicError("Input, parameter 'options': a selection needs at least one option to choose from");
  }
  if (min_ && max_ && *min_ > *max_) {
    throw LogicError("Input: parameter 'min' (" + Value(*min_).dump() + ") is above 'max' (" + Value(*max_).dump() +
                     ")");
  }
}

StateSpec Input::spec() {
  return {
      .description =
          "Asks the operator for data of a type (a number, a text, a 2D or 3D point, a pose, or one "
          "of a list of options) and writes the answer to 'data', then finishes with 'received'. "
          "An answer that does not fit the type is refused and the operator is asked again, told "
          "why. A null answer cancels: it finishes with 'aborted'.",
      .outcomes = {"received", "aborted"},
      .output_keys = {{"data",
                       "the answer: a number, a text, {x, y}, {x, y, z}, {position: {x, y, z}, orientation: "
                       "{x, y, z, w}}, or the chosen option"}},
      .parameters = {
          {.name = "type",
           .type = ParamType::enumeration,
           .default_value = "text",
           .doc = "what to ask for",
           .options = {"number", "text", "point2d", "point3d", "pose", "selection"}},
          {.name = "prompt", .type = ParamType::text, .default_value = "", .doc = "the question shown to the operator"},
          {.name = "options",
           .type = ParamType::any,
           .default_value = Value::array(),
           .doc = "selection: the options to choose from, a list of texts"},
          {.name = "min",
           .type = ParamType::any,
           .default_value = nullptr,
           .doc = "number: the smallest accepted answer (null: no limit)"},
          {.name = "max",
           .type = ParamType::any,
           .default_value = nullptr,
           .doc = "number: the largest accepted answer (null: no limit)"}}};
}

Value Input::request(int attempt, const std::string& error) const {
  Value r = {{"type", to_string(type_)}, {"prompt", prompt_}, {"attempt", attempt}};
  switch (type_) {
    case InputType::number: r["format"] = "a number"; break;
    case InputType::text: r["format"] = "a text"; break;
    case InputType::point2d: r["format"] = "{\"x\": number, \"y\": number} or [x, y]"; break;
    case InputType::point3d: r["format"] = "{\"x\": number, \"y\": number, \"z\": number} or [x, y, z]"; break;
    case InputType::pose:
      r["format"] =
          "{\"position\": {\"x\", \"y\", \"z\"} or [x, y, z], \"orientation\": {\"x\", \"y\", \"z\", "
          "\"w\"} or [x, y, z, w] (optional: identity)}";
      break;
    case InputType::selection: {
      r["format"] = "one of the options (its text or its index from 0)";
      r["options"] = options_;
      break;
    }
  }
  if (type_ == InputType::number) {
    if (min_) r["min"] = *min_;
    if (max_) r["max"] = *max_;
  }
  if (!error.empty()) r["error"] = error;
  return r;
}

Input::Checked Input::check(const Value& answer) const {
  std::string error;
  switch (type_) {
    case InputType::number: {
      std::optional<double> d = number_of(answer);
      Value value = answer;
      if (!d && answer.is_string()) {
        const std::string& s = answer.get_ref<const std::string&>();
        const auto first = s.find_first_not_of(" \t");
        const auto last = s.find_last_not_of(" \t");
        if (first != std::string::npos) {
          double parsed = 0;
          const char* begin = s.data() + first;
          const char* end = s.data() + last + 1;
          if (*begin == '+' && begin + 1 < end && begin[1] != '-') ++begin;  // from_chars takes no '+'
          const auto [ptr, ec] = std::from_chars(begin, end, parsed);
          if (ec == std::errc() && ptr == end && std::isfinite(parsed)) {
            d = parsed;
            value = parsed;
          }
        }
      }
      if (!d)
        return {std::nullopt, std::string("a number was expected, got ") + type_name(answer) + " " + shown(answer)};
      if (min_ && *d < *min_) return {std::nullopt, shown(value) + " is below the minimum " + Value(*min_).dump()};
      if (max_ && *d > *max_) return {std::nullopt, shown(value) + " is above the maximum " + Value(*max_).dump()};
      return {value, {}};
    }
    case InputType::text:
      if (!answer.is_string()) {
        return {std::nullopt, std::string("a text was expected, got ") + type_name(answer) + " " + shown(answer)};
      }
      return {answer, {}};
    case InputType::point2d:
    case InputType::point3d: {
      const std::vector<const char*> names =
          type_ == InputType::point2d ? std::vector<const char*>{"x", "y"} : std::vector<const char*>{"x", "y", "z"};
      if (auto c = components(answer, names, error)) return {point(*c, names), {}};
      return {std::nullopt, error};
    }
    case InputType::pose: {
      if (!answer.is_object() || !answer.contains("position")) {
        return {std::nullopt,
                "an object with a 'position' (and an optional 'orientation') was expected, got " + shown(answer)};
      }
      const std::vector<const char*> xyz{"x", "y", "z"};
      const auto position = components(answer["position"], xyz, error);
      if (!position) return {std::nullopt, "position: " + error};
      std::vector<double> q{0, 0, 0, 1};
      if (const auto it = answer.find("orientation"); it != answer.end()) {
        const std::vector<const char*> xyzw{"x", "y", "z", "w"};
        auto o = components(*it, xyzw, error);
        if (!o) return {std::nullopt, "orientation: " + error};
        const double norm = std::sqrt((*o)[0] * (*o)[0] + (*o)[1] * (*o)[1] + (*o)[2] * (*o)[2] + (*o)[3] * (*o)[3]);
        if (!(norm > 1e-9) || !std::isfinite(norm)) {
          return {std::nullopt, "orientation: a quaternion of length 0 is no rotation"};
        }
        for (auto& c : *o) c /= norm;
        q = *o;
      }
      return {Value{{"position", point(*position, xyz)}, {"orientation", point(q, {"x", "y", "z", "w"})}}, {}};
    }
    case InputType::selection: {
      if (answer.is_string()) {
        for (const auto& o : options_) {
          if (o == answer.get_ref<const std::string&>()) return {o, {}};
        }
      } else if (answer.is_number_integer()) {
        const auto i = answer.get<std::int64_t>();
        if (i >= 0 && static_cast<std::size_t>(i) < options_.size()) return {options_[static_cast<std::size_t>(i)], {}};
      }
      std::string known;
      for (const auto& o : options_) known += (known.empty() ? "" : ", ") + o;
      return {std::nullopt, shown(answer) + " is not one of the options (" + known + ")"};
    }
  }
  return {std::nullopt, "unknown input type"};
}

void Input::on_enter(Context& ctx) {
  attempt_ = 1;
  ctx.request_input(request(attempt_, {}));
}

Outcome Input::execute(Context& ctx) {
  std::optional<Value> answer = ctx.take_answer();
  if (!answer) return Outcome::none();
  if (answer->is_null()) {
    ctx.log(Severity::info, "the operator cancelled the input");
    return ctx.outcome("aborted");
  }
  Checked checked = check(*answer);
  if (checked.value) {
    ctx.set("data", std::move(*checked.value));
    return ctx.outcome("received");
  }
  ctx.log(Severity::warning, "answer " + shown(*answer) + " refused: " + checked.error + "; asking again");
  ctx.request_input(request(++attempt_, checked.error));
  return Outcome::none();
}

}  // namespace tandem::states
