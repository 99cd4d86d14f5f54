#include "tandem/ocs/structure.hpp"

#include <algorithm>

#include "tandem/core/parameters.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/json.hpp"

namespace tandem::ocs {

namespace {

using Values = std::vector<std::pair<std::string, Value>>;

[[nodiscard]] const Value* find_value(const Values& values, std::string_view name) {
  for (const auto& [k, v] : values) {
    if (k == name) return &v;
  }
  return nullptr;
}

[[nodiscard]] NodeKind kind_of(model::ContainerKind kind) noexcept {
  switch (kind) {
    case model::ContainerKind::state_machine: return NodeKind::state_machine;
    case model::ContainerKind::concurrency: return NodeKind::concurrency;
    case model::ContainerKind::priority: return NodeKind::priority;
  }
  return NodeKind::state_machine;
}

[[nodiscard]] std::vector<std::string> texts(const std::vector<model::Name>& names) {
  std::vector<std::string> out;
  out.reserve(names.size());
  for (const auto& n : names) out.push_back(n.text);
  return out;
}

/// The parameter values of a behavior as far as they are known: the given ones that fit, then
/// the defaults. Never throws: the station shows what it can.
[[nodiscard]] Values known_parameters(const model::Document& d, const Values& given) {
  try {
    return model::resolve_behavior_parameters(d, given);
  } catch (const std::exception&) {
  }
  Values out;
  for (const auto& p : d.parameters) {
    if (const Value* v = find_value(given, p.name)) {
      out.emplace_back(p.name, *v);
    } else if (p.default_value) {
      out.emplace_back(p.name, *p.default_value);
    }
  }
  return out;
}

/// A state's parameter values with references replaced, leaving out what is not known.
[[nodiscard]] Parameters values_of(const model::State& s, const Values& behavior_parameters) {
  Parameters out;
  for (const auto& pv : s.parameters) {
    if (!pv.is_reference()) {
      out.set(pv.name, pv.literal);
    } else if (const Value* v = find_value(behavior_parameters, pv.reference)) {
      out.set(pv.name, *v);
    }
  }
  return out;
}

}  // namespace

/// Walks the document the way model::build_behavior does, so that paths and ids are the robot's.
class StructureBuilder {
public:
  StructureBuilder(Structure& out, const StateRegistry* registry, const model::BehaviorResolver& resolver)
      : out_(out), registry_(registry), resolver_(resolver) {}

  void root(const model::Document& d, const Values& given) {
    StructureNode node;
    node.path = "/";
    node.id = state_id_of(node.path);
    node.kind = kind_of(d.root.kind);
    node.outcomes = texts(d.interface.outcomes);
    const std::size_t index = add(std::move(node));
    stack_.push_back(d.name);
    container(d, d.root, index, known_parameters(d, given));
    stack_.pop_back();
  }

private:
  std::size_t add(StructureNode node) {
    const std::size_t index = out_.nodes_.size();
    out_.by_id_.emplace(node.id, index);
    out_.nodes_.push_back(std::move(node));
    return index;
  }

  void container(const model::Document& d, const model::Container& c, std::size_t index, const Values& parameters) {
    const std::string path = out_.nodes_[index].path;
    const std::size_t depth = out_.nodes_[index].depth + 1;
    std::vector<std::size_t> children;
    for (const auto& s : c.states) {
      StructureNode node;
      node.path = model::child_path(path, s.name);
      node.id = state_id_of(node.path);
      node.name = s.name;
      node.parent = index;
      node.depth = depth;
      node.implementation = s.implementation;
      const model::Document* inner_document = nullptr;
      const model::Container* inner = nullptr;
      Values inner_parameters;
      switch (s.kind) {
        case model::StateKind::implementation: leaf_outcomes(node, s, parameters); break;
        case model::StateKind::container:
          node.kind = kind_of(s.container.kind);
          node.outcomes = texts(s.container.outcomes);
          inner_document = &d;
          inner = &s.container;
          inner_parameters = parameters;
          break;
        case model::StateKind::behavior: {
          node.embedded = true;
          const auto embedded = resolver_ ? resolver_(s.implementation) : nullptr;
          if (!embedded || std::find(stack_.begin(), stack_.end(), embedded->name) != stack_.end()) {
            if (std::find(out_.missing_.begin(), out_.missing_.end(), s.implementation) == out_.missing_.end()) {
              out_.missing_.push_back(s.implementation);
            }
            node.kind = NodeKind::state_machine;
            connected_outcomes(node, s);
            break;
          }
          keep_.push_back(embedded);
          node.kind = kind_of(embedded->root.kind);
          node.outcomes = texts(embedded->interface.outcomes);
          inner_document = embedded.get();
          inner = &embedded->root;
          inner_parameters = known_parameters(*embedded, values_of(s, parameters).items());
          break;
        }
      }
      const std::size_t child = add(std::move(node));
      children.push_back(child);
      if (inner != nullptr) {
        const bool nested = inner_document != &d;
        if (nested) stack_.push_back(inner_document->name);
        container(*inner_document, *inner, child, inner_parameters);
        if (nested) stack_.pop_back();
      }
    }
    out_.nodes_[index].children = children;
    // Transitions and the initial state, now that every sibling has its index.
    const auto sibling = [&](std::string_view name) -> std::optional<std::size_t> {
      for (const std::size_t i : children) {
        if (out_.nodes_[i].name == name) return i;
      }
      return std::nullopt;
    };
    if (c.kind != model::ContainerKind::concurrency) out_.nodes_[index].initial = sibling(c.initial.text);
    const std::vector<std::string>& container_outcomes = out_.nodes_[index].outcomes;
    for (std::size_t k = 0; k < c.states.size(); ++k) {
      StructureNode& node = out_.nodes_[children[k]];
      node.targets.assign(node.outcomes.size(), {});
      if (!node.outcomes_known || c.kind == model::ContainerKind::concurrency) continue;
      for (std::size_t o = 0; o < node.outcomes.size(); ++o) {
        const model::Transition* t = c.states[k].transition(node.outcomes[o]);
        if (t == nullptr) continue;
        if (auto s = sibling(t->target)) {
          node.targets[o].sibling = s;
        } else if (const auto it = std::find(container_outcomes.begin(), container_outcomes.end(), t->target);
                   it != container_outcomes.end()) {
          node.targets[o].outcome = static_cast<std::size_t>(it - container_outcomes.begin());
        }
      }
    }
  }

  void leaf_outcomes(StructureNode& node, const model::State& s, const Values& parameters) const {
    const auto impl = registry_ ? registry_->find(s.implementation) : nullptr;
    if (!impl) {
      connected_outcomes(node, s);
      return;
    }
    const StateSpec* spec = &impl->spec;
    StateSpec specialized;
    if (impl->specialize) {
      try {
        const Parameters resolved = Parameters::resolve(node.path, impl->spec, values_of(s, parameters));
        specialized = impl->instance_spec(resolved);
        spec = &specialized;
      } catch (const std::exception&) {
        // The representative interface stands in: the robot would have refused a start otherwise.
      }
    }
    node.outcomes = spec->outcomes;
  }

  /// The outcomes a document connects, for a state whose implementation the station lacks.
  static void connected_outcomes(StructureNode& node, const model::State& s) {
    node.outcomes_known = false;
    for (const auto& t : s.transitions) node.outcomes.push_back(t.outcome);
    for (const auto& a : s.autonomy) {
      if (std::find(node.outcomes.begin(), node.outcomes.end(), a.outcome) == node.outcomes.end()) {
        node.outcomes.push_back(a.outcome);
      }
    }
  }

  Structure& out_;
  const StateRegistry* registry_;
  const model::BehaviorResolver& resolver_;
  std::vector<std::string> stack_;
  std::vector<std::shared_ptr<const model::Document>> keep_;  ///< embedded documents, alive while walked
};

Structure Structure::of(std::shared_ptr<const model::Document> document, const StateRegistry* registry,
                        const model::BehaviorResolver& resolver,
                        const std::vector<std::pair<std::string, Value>>& parameters) {
  Structure out;
  out.document_ = std::move(document);
  out.hash_ = model::document_hash(*out.document_);
  out.behavior_id_ = model::behavior_id_of(out.hash_);
  StructureBuilder(out, registry, resolver).root(*out.document_, parameters);
  return out;
}

const StructureNode* Structure::find(StateId id) const noexcept {
  const auto it = by_id_.find(id);
  return it == by_id_.end() ? nullptr : &nodes_[it->second];
}

std::optional<std::size_t> Structure::index_of(StateId id) const noexcept {
  const auto it = by_id_.find(id);
  if (it == by_id_.end()) return std::nullopt;
  return it->second;
}

std::string Structure::path_of(StateId id) const {
  const StructureNode* n = find(id);
  return n ? n->path : "#" + std::to_string(id);
}

std::string Structure::outcome_name(StateId id, std::size_t index) const {
  const StructureNode* n = find(id);
  if (n == nullptr || !n->outcomes_known || index >= n->outcomes.size()) return "#" + std::to_string(index);
  return n->outcomes[index];
}

}  // namespace tandem::ocs
