#include "tandem/core/parameters.hpp"

namespace tandem {

Parameters::Parameters(std::initializer_list<std::pair<const std::string, Value>> values) {
  for (const auto& [k, v] : values) set(k, v);
}

void Parameters::set(std::string name, Value value) {
  for (auto& [k, v] : values_) {
    if (k == name) {
      v = std::move(value);
      return;
    }
  }
  values_.emplace_back(std::move(name), std::move(value));
}

const Value* Parameters::find(std::string_view name) const noexcept {
  for (const auto& [k, v] : values_) {
    if (k == name) return &v;
  }
  return nullptr;
}

const Value& Parameters::at(std::string_view name) const {
  if (const Value* v = find(name)) return *v;
  throw LogicError("there is no parameter '" + std::string(name) + "'");
}

Parameters Parameters::resolve(const std::string& where, const StateSpec& spec, const Parameters& given) {
  for (const auto& [name, value] : given.values_) {
    if (!spec.parameter(name)) {
      std::string known;
      for (const auto& p : spec.parameters) known += (known.empty() ? "" : ", ") + p.name;
      throw LogicError(where, "unknown parameter '" + name + "'" +
                                  (known.empty() ? ": this state takes no parameters" : " (known: " + known + ")"));
    }
  }
  Parameters out;
  for (const auto& p : spec.parameters) {
    if (const Value* v = given.find(p.name)) {
      if (auto why = parameter_mismatch(p, *v)) throw LogicError(where, "parameter '" + p.name + "' " + *why);
      out.values_.emplace_back(p.name, *v);
    } else if (p.default_value) {
      out.values_.emplace_back(p.name, *p.default_value);
    } else {
      throw LogicError(where, "parameter '" + p.name + "' has no value and no default: give it a value");
    }
  }
  return out;
}

}  // namespace tandem
