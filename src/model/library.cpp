#include "tandem/model/library.hpp"

namespace tandem::model {

namespace {

Value keys_to_json(const std::vector<KeySpec>& keys) {
  Value out = Value::array();
  for (const auto& k : keys) out.push_back({{"name", k.name}, {"doc", k.doc}});
  return out;
}

}  // namespace

Value parameter_to_json(const ParameterSpec& parameter) {
  Value out = {{"name", parameter.name},
               {"type", to_string(parameter.type)},
               {"required", !parameter.default_value.has_value()},
               {"doc", parameter.doc}};
  if (parameter.default_value) out["default"] = *parameter.default_value;
  if (parameter.min) out["min"] = *parameter.min;
  if (parameter.max) out["max"] = *parameter.max;
  if (parameter.type == ParamType::enumeration) out["options"] = parameter.options;
  return out;
}

Value spec_to_json(const StateSpec& spec) {
  Value parameters = Value::array();
  for (const auto& p : spec.parameters) parameters.push_back(parameter_to_json(p));
  return {{"description", spec.description},
          {"parameters", std::move(parameters)},
          {"outcomes", spec.outcomes},
          {"input_keys", keys_to_json(spec.input_keys)},
          {"output_keys", keys_to_json(spec.output_keys)}};
}

Value implementation_to_json(const Implementation& implementation) {
  Value out = spec_to_json(implementation.spec);
  out["name"] = implementation.name;
  out["origin"] = implementation.origin;
  out["parameter_dependent"] = static_cast<bool>(implementation.specialize);
  return out;
}

Value library_to_json(const StateRegistry& registry) {
  Value states = Value::array();
  for (const auto& name : registry.names()) states.push_back(implementation_to_json(*registry.at(name)));
  return {{"format", library_format}, {"states", std::move(states)}};
}

Value instance_to_json(const Implementation& implementation, const Parameters& given) {
  const Parameters resolved =
      Parameters::resolve("state implementation '" + implementation.name + "'", implementation.spec, given);
  Value out = spec_to_json(implementation.instance_spec(resolved));
  out["name"] = implementation.name;
  Value values = Value::object();
  for (const auto& [name, value] : resolved.items()) values[name] = value;
  out["values"] = std::move(values);
  return out;
}

}  // namespace tandem::model
