#include "tandem/model/document.hpp"

#include <algorithm>

namespace tandem::model {

namespace {

/// Lists read from mappings: the same entries in any order (see the header comment).
template <typename T>
bool same_entries(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a == b || std::is_permutation(a.begin(), a.end(), b.begin()));
}

}  // namespace

std::string_view to_string(ParameterType type) noexcept {
  switch (type) {
    case ParameterType::enumeration: return "enum";
    case ParameterType::number: return "number";
    case ParameterType::integer: return "integer";
    case ParameterType::boolean: return "bool";
    case ParameterType::text: return "text";
    case ParameterType::yaml: return "yaml";
  }
  return "text";
}

std::optional<ParameterType> parse_parameter_type(std::string_view text) noexcept {
  if (text == "enum") return ParameterType::enumeration;
  if (text == "number") return ParameterType::number;
  if (text == "integer") return ParameterType::integer;
  if (text == "bool") return ParameterType::boolean;
  if (text == "text") return ParameterType::text;
  if (text == "yaml") return ParameterType::yaml;
  return std::nullopt;
}

ParamType core_type(ParameterType type) noexcept {
  switch (type) {
    case ParameterType::enumeration: return ParamType::enumeration;
    case ParameterType::number: return ParamType::number;
    case ParameterType::integer: return ParamType::integer;
    case ParameterType::boolean: return ParamType::boolean;
    case ParameterType::text: return ParamType::text;
    case ParameterType::yaml: return ParamType::any;
  }
  return ParamType::any;
}

ParameterSpec BehaviorParameter::spec() const {
  ParameterSpec s;
  s.name = name;
  s.type = core_type(type);
  s.default_value = default_value;
  s.doc = hint;
  s.min = min;
  s.max = max;
  s.options = options;
  return s;
}

std::string_view to_string(ContainerKind kind) noexcept {
  switch (kind) {
    case ContainerKind::state_machine: return "state_machine";
    case ContainerKind::concurrency: return "concurrency";
    case ContainerKind::priority: return "priority";
  }
  return "state_machine";
}

std::optional<ContainerKind> parse_container_kind(std::string_view text) noexcept {
  if (text == "state_machine") return ContainerKind::state_machine;
  if (text == "concurrency") return ContainerKind::concurrency;
  if (text == "priority") return ContainerKind::priority;
  return std::nullopt;
}

bool ContainerLayout::operator==(const ContainerLayout& other) const {
  return same_entries(outcomes, other.outcomes) && notes == other.notes;
}

bool ConcurrencyCondition::operator==(const ConcurrencyCondition& other) const {
  return outcome == other.outcome && same_entries(when, other.when);
}

bool Container::operator==(const Container& other) const {
  return kind == other.kind && outcomes == other.outcomes && input_keys == other.input_keys &&
         output_keys == other.output_keys && same_entries(userdata, other.userdata) && initial == other.initial &&
         states == other.states && conditions == other.conditions && layout == other.layout;
}

bool State::operator==(const State& other) const {
  return name == other.name && kind == other.kind && implementation == other.implementation &&
         same_entries(parameters, other.parameters) && container == other.container &&
         same_entries(transitions, other.transitions) && same_entries(autonomy, other.autonomy) &&
         same_entries(remapping, other.remapping) && rate_hz == other.rate_hz && position == other.position;
}

const State* Container::find(std::string_view state_name) const noexcept {
  for (const auto& s : states) {
    if (s.name == state_name) return &s;
  }
  return nullptr;
}

const ParameterValue* State::parameter(std::string_view parameter_name) const noexcept {
  for (const auto& p : parameters) {
    if (p.name == parameter_name) return &p;
  }
  return nullptr;
}

const Transition* State::transition(std::string_view outcome) const noexcept {
  for (const auto& t : transitions) {
    if (t.outcome == outcome) return &t;
  }
  return nullptr;
}

bool Document::operator==(const Document& other) const {
  return format == other.format && name == other.name && description == other.description && author == other.author &&
         date == other.date && tags == other.tags && parameters == other.parameters && interface == other.interface &&
         same_entries(userdata, other.userdata) && root == other.root;
}

const BehaviorParameter* Document::parameter(std::string_view parameter_name) const noexcept {
  for (const auto& p : parameters) {
    if (p.name == parameter_name) return &p;
  }
  return nullptr;
}

namespace {

std::size_t count_states(const Container& c) noexcept {
  std::size_t n = c.states.size();
  for (const auto& s : c.states) {
    if (s.kind == StateKind::container) n += count_states(s.container);
  }
  return n;
}

}  // namespace

std::size_t Document::state_count() const noexcept {
  return count_states(root);
}

std::string child_path(std::string_view parent, std::string_view name) {
  std::string out;
  out.reserve(parent.size() + name.size() + 1);
  if (parent != "/") out += parent;
  out += '/';
  out += name;
  return out;
}

}  // namespace tandem::model
