#include "tandem/core/builder.hpp"

#include <algorithm>
#include <unordered_map>
#include <unordered_set>

namespace tandem {

namespace {

bool contains(const std::vector<std::string>& names, std::string_view name) {
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::string list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

/// A container's own declaration, checked like a state implementation's: identifiers, no
/// duplicates, not the reserved outcome.
void check_interface(const std::string& kind, const ContainerInterface& interface) {
  const auto names = [&](const std::string& what, const std::vector<std::string>& declared) {
    std::unordered_set<std::string_view> seen;
    for (const auto& n : declared) {
      if (!is_identifier(n)) {
        throw LogicError("a " + kind + " declares the " + what + " '" + n +
                         "', which is not an identifier: use letters, digits and '_', not starting with a digit");
      }
      if (!seen.insert(n).second) {
        throw LogicError("a " + kind + " declares the " + what + " '" + n + "' twice: give each one a distinct name");
      }
    }
  };
  names("outcome", interface.outcomes);
  if (contains(interface.outcomes, preempted_outcome)) {
    throw LogicError("a " + kind + " declares the outcome 'preempted', which is reserved for preemption: rename it");
  }
  names("input key", interface.input_keys);
  names("output key", interface.output_keys);
}

}  // namespace

template <typename Self>
Self& ContainerBuilder<Self>::add(std::string name, std::shared_ptr<const Implementation> implementation,
                                  const Parameters& parameters, Options options) {
  if (!implementation) throw LogicError("state '" + name + "' has no implementation");
  const std::string where = "state '" + name + "' (" + implementation->name + ")";
  Parameters resolved = Parameters::resolve(where, implementation->spec, parameters);
  auto leaf = std::make_unique<Leaf>(std::move(implementation), std::move(resolved));
  leaf->configure(std::move(name), {}, {}, period_of(10.0));
  children_.push_back({std::move(leaf), std::move(options)});
  return self();
}

template <typename Self>
Self& ContainerBuilder<Self>::add(std::string name, std::unique_ptr<Container> container, Options options) {
  if (!container) throw LogicError("container '" + name + "' is null");
  container->configure(std::move(name), {}, {}, period_of(10.0));
  children_.push_back({std::move(container), std::move(options)});
  return self();
}

template <typename Self>
std::vector<std::unique_ptr<Node>> ContainerBuilder<Self>::take_children(const std::string& kind) {
  if (children_.empty()) throw LogicError("a " + kind + " needs at least one state");
  if (interface_.outcomes.empty()) throw LogicError("a " + kind + " needs at least one outcome");
  check_interface(kind, interface_);
  std::unordered_set<std::string> names;
  std::vector<std::unique_ptr<Node>> nodes;
  for (auto& [node, options] : children_) {
    const std::string name = node->name();
    if (!is_identifier(name)) {
      throw LogicError("state name '" + name + "' is not an identifier: use letters, digits and '_'");
    }
    if (!names.insert(name).second) throw LogicError("two states in one " + kind + " are called '" + name + "'");
    std::vector<std::optional<Autonomy>> autonomy(node->outcomes().size());
    for (const auto& [outcome, level] : options.autonomy) {
      const auto i = node->outcome_index(outcome);
      if (!i) {
        throw LogicError("state '" + name + "' sets the autonomy of outcome '" + outcome +
                         "', which it does not have (its outcomes: " + list(node->outcomes()) + ")");
      }
      autonomy[*i] = level;
    }
    for (const auto& [own, outer] : options.remapping) {
      if (!contains(node->input_keys(), own) && !contains(node->output_keys(), own)) {
        throw LogicError("state '" + name + "' remaps key '" + own + "', which is none of its keys (inputs: " +
                         list(node->input_keys()) + "; outputs: " + list(node->output_keys()) + ")");
      }
      if (outer.empty()) throw LogicError("state '" + name + "' remaps key '" + own + "' to an empty key");
    }
    if (!(options.rate_hz > 0)) {
      throw LogicError("state '" + name + "' has tick rate " + std::to_string(options.rate_hz) +
                       " Hz: give it a positive rate");
    }
    node->configure(name, std::move(autonomy), options.remapping, period_of(options.rate_hz));
    nodes.push_back(std::move(node));
  }
  return nodes;
}

std::unique_ptr<StateMachine> StateMachineBuilder::build() {
  const std::string kind = priority_ ? "priority container" : "state machine";
  std::vector<std::vector<std::pair<std::string, std::string>>> links;
  for (auto& c : children_) links.push_back(c.options.transitions);
  auto nodes = take_children(kind);

  std::unordered_map<std::string_view, std::int32_t> by_name;
  for (std::size_t i = 0; i < nodes.size(); ++i) by_name.emplace(nodes[i]->name(), static_cast<std::int32_t>(i));
  const auto index_of = [&](std::string_view name) -> std::int32_t {
    const auto it = by_name.find(name);
    return it == by_name.end() ? -1 : it->second;
  };
  std::size_t initial = 0;
  if (!initial_.empty()) {
    const auto i = index_of(initial_);
    if (i < 0) throw LogicError("the initial state '" + initial_ + "' of the " + kind + " does not exist");
    initial = static_cast<std::size_t>(i);
  }
  std::vector<std::vector<Target>> transitions;
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const Node& n = *nodes[i];
    std::vector<Target> targets(n.outcomes().size());
    for (const auto& [outcome, target] : links[i]) {
      const auto o = n.outcome_index(outcome);
      if (!o) {
        throw LogicError("state '" + n.name() + "' connects outcome '" + outcome +
                         "', which it does not have (its outcomes: " + list(n.outcomes()) + ")");
      }
      const std::int32_t sibling = index_of(target);
      const auto container_outcome = std::find(interface_.outcomes.begin(), interface_.outcomes.end(), target);
      if (sibling >= 0 && container_outcome != interface_.outcomes.end()) {
        throw LogicError("state '" + n.name() + "' connects '" + outcome + "' to '" + target +
                         "', which names both a state and an outcome of the container: rename one");
      }
      if (sibling >= 0) {
        targets[*o].sibling = sibling;
      } else if (container_outcome != interface_.outcomes.end()) {
        targets[*o].outcome = static_cast<std::int32_t>(container_outcome - interface_.outcomes.begin());
      } else {
        throw LogicError("state '" + n.name() + "' connects '" + outcome + "' to '" + target +
                         "', which is neither a state of the " + kind + " nor one of its outcomes (" +
                         list(interface_.outcomes) + ")");
      }
    }
    for (std::size_t o = 0; o < targets.size(); ++o) {
      if (targets[o].sibling < 0 && targets[o].outcome < 0) {
        throw LogicError("state '" + n.name() + "' leaves outcome '" + n.outcomes()[o] +
                         "' unconnected: connect it to a state or to an outcome of the " + kind);
      }
    }
    transitions.push_back(std::move(targets));
  }
  if (priority_) {
    return std::make_unique<Priority>(std::move(interface_), std::move(nodes), std::move(transitions), initial);
  }
  return std::make_unique<StateMachine>(std::move(interface_), std::move(nodes), std::move(transitions), initial);
}

std::unique_ptr<Concurrency> ConcurrencyBuilder::build() {
  for (const auto& c : children_) {
    if (!c.options.transitions.empty()) {
      throw LogicError("state '" + c.node->name() +
                       "' of a concurrency container has transitions: map its outcomes with condition() instead");
    }
  }
  auto nodes = take_children("concurrency container");
  if (conditions_.empty()) throw LogicError("a concurrency container needs at least one outcome condition");
  std::vector<Condition> conditions;
  for (const auto& nc : conditions_) {
    const auto out = std::find(interface_.outcomes.begin(), interface_.outcomes.end(), nc.outcome);
    if (out == interface_.outcomes.end()) {
      throw LogicError("a concurrency condition leads to '" + nc.outcome +
                       "', which is not an outcome of the container (" + list(interface_.outcomes) + ")");
    }
    if (nc.when.empty()) throw LogicError("the concurrency condition for '" + nc.outcome + "' names no child");
    Condition c;
    c.outcome = static_cast<std::size_t>(out - interface_.outcomes.begin());
    for (const auto& [child, outcome] : nc.when) {
      const auto it = std::find_if(nodes.begin(), nodes.end(), [&](const auto& n) { return n->name() == child; });
      if (it == nodes.end()) {
        throw LogicError("the concurrency condition for '" + nc.outcome + "' names child '" + child +
                         "', which the container does not have");
      }
      const auto o = (*it)->outcome_index(outcome);
      if (!o) {
        throw LogicError("the concurrency condition for '" + nc.outcome + "' names outcome '" + outcome + "' of '" +
                         child + "', which it does not have (its outcomes: " + list((*it)->outcomes()) + ")");
      }
      c.when.emplace_back(static_cast<std::size_t>(it - nodes.begin()), *o);
    }
    conditions.push_back(std::move(c));
  }
  return std::make_unique<Concurrency>(std::move(interface_), std::move(nodes), std::move(conditions));
}

template class ContainerBuilder<StateMachineBuilder>;
template class ContainerBuilder<ConcurrencyBuilder>;

}  // namespace tandem
