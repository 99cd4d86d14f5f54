// Document -> runtime behavior, through the core's builders. One pass over the tree; every state
// costs one registry lookup, its parameter values and the core's own construction.

#include <algorithm>

#include "tandem/core/builder.hpp"
#include "tandem/model/build.hpp"

namespace tandem::model {

namespace {

using Values = std::vector<std::pair<std::string, Value>>;

/// A LogicError that already names the state path and the place in the file.
class BuildError final : public LogicError {
 public:
  using LogicError::LogicError;
};

std::string located(const Document& d, Location where, const std::string& message) {
  std::string out;
  if (!d.file.empty()) out += d.file + ":";
  if (where.known()) out += std::to_string(where.line) + ":" + std::to_string(where.column) + ":";
  if (!out.empty()) out += " ";
  return out + message;
}

const Value* find_value(const Values& values, std::string_view name) {
  for (const auto& [k, v] : values) {
    if (k == name) return &v;
  }
  return nullptr;
}

ContainerInterface interface_of(const Container& c) {
  ContainerInterface itf;
  for (const auto& n : c.outcomes) itf.outcomes.push_back(n.text);
  for (const auto& n : c.input_keys) itf.input_keys.push_back(n.text);
  for (const auto& n : c.output_keys) itf.output_keys.push_back(n.text);
  for (const auto& e : c.userdata) itf.userdata.emplace_back(e.key, e.value);
  return itf;
}

ContainerInterface interface_of(const Document& d) {
  ContainerInterface itf;
  for (const auto& n : d.interface.outcomes) itf.outcomes.push_back(n.text);
  for (const auto& n : d.interface.input_keys) itf.input_keys.push_back(n.text);
  for (const auto& n : d.interface.output_keys) itf.output_keys.push_back(n.text);
  for (const auto& e : d.userdata) itf.userdata.emplace_back(e.key, e.value);
  return itf;
}

class Builder {
 public:
  Builder(const StateRegistry& registry, const BehaviorResolver& resolver) : registry_(registry), resolver_(resolver) {}

  std::unique_ptr<tandem::Container> behavior(const Document& d, const Values& given, const std::string& path) {
    if (std::find(stack_.begin(), stack_.end(), d.name) != stack_.end()) {
      throw BuildError(
          path, located(d, d.where, "behavior '" + d.name + "' embeds itself: a behavior cannot contain itself"));
    }
    stack_.push_back(d.name);
    const Values parameters = resolve_behavior_parameters(d, given);
    auto root = container(d, d.root, interface_of(d), parameters, path);
    stack_.pop_back();
    return root;
  }

 private:
  std::unique_ptr<tandem::Container> container(const Document& d, const Container& c, ContainerInterface itf,
                                               const Values& parameters, const std::string& path) {
    try {
      if (c.kind == ContainerKind::concurrency) {
        ConcurrencyBuilder b;
        set_interface(b, std::move(itf));
        children(b, d, c, parameters, path);
        for (const auto& cond : c.conditions) {
          std::vector<std::pair<std::string, std::string>> when;
          when.reserve(cond.when.size());
          for (const auto& p : cond.when) when.emplace_back(p.outcome, p.target);
          b.condition(cond.outcome, std::move(when));
        }
        return b.build();
      }
      StateMachineBuilder b;
      set_interface(b, std::move(itf));
      b.initial(c.initial.text);
      b.priority(c.kind == ContainerKind::priority);
      children(b, d, c, parameters, path);
      return b.build();
    } catch (const BuildError&) {
      throw;
    } catch (const std::exception& e) {
      throw BuildError(path, located(d, c.where, e.what()));
    }
  }

  template <typename B>
  static void set_interface(B& b, ContainerInterface itf) {
    b.outcomes(std::move(itf.outcomes));
    b.input_keys(std::move(itf.input_keys));
    b.output_keys(std::move(itf.output_keys));
    for (auto& [k, v] : itf.userdata) b.userdata(std::move(k), std::move(v));
  }

  template <typename B>
  void children(B& b, const Document& d, const Container& c, const Values& parameters, const std::string& path) {
    for (const auto& s : c.states) {
      const std::string spath = child_path(path, s.name);
      Options options;
      options.transitions.reserve(s.transitions.size());
      for (const auto& t : s.transitions) options.transitions.emplace_back(t.outcome, t.target);
      for (const auto& a : s.autonomy) options.autonomy.emplace_back(a.outcome, a.level);
      for (const auto& r : s.remapping) options.remapping.emplace_back(r.key, r.to);
      if (s.rate_hz) options.rate_hz = *s.rate_hz;
      try {
        switch (s.kind) {
          case StateKind::implementation: {
            const auto impl = registry_.find(s.implementation);
            if (!impl) (void)registry_.at(s.implementation);  // throws with the closest names
            b.add(s.name, impl, values_of(d, s, parameters), std::move(options));
            break;
          }
          case StateKind::container:
            b.add(s.name, container(d, s.container, interface_of(s.container), parameters, spath), std::move(options));
            break;
          case StateKind::behavior: {
            const auto embedded = resolver_ ? resolver_(s.implementation) : nullptr;
            if (!embedded) {
              throw LogicError("embeds behavior '" + s.implementation + "', which cannot be found");
            }
            const Parameters given = values_of(d, s, parameters);
            b.add(s.name, behavior(*embedded, given.items(), spath), std::move(options));
            break;
          }
        }
      } catch (const BuildError&) {
        throw;
      } catch (const std::exception& e) {
        throw BuildError(spath, located(d, s.where, e.what()));
      }
    }
  }

  /// The state's parameter values, references replaced by the behavior's values.
  static Parameters values_of(const Document& d, const State& s, const Values& parameters) {
    Parameters out;
    for (const auto& pv : s.parameters) {
      if (!pv.is_reference()) {
        out.set(pv.name, pv.literal);
        continue;
      }
      const Value* v = find_value(parameters, pv.reference);
      if (!v) {
        throw LogicError("parameter '" + pv.name + "' refers to behavior parameter '" + pv.reference +
                         "', which behavior '" + d.name + "' does not have");
      }
      out.set(pv.name, *v);
    }
    return out;
  }

  const StateRegistry& registry_;
  const BehaviorResolver& resolver_;
  std::vector<std::string> stack_;
};

}  // namespace

std::vector<std::pair<std::string, Value>> resolve_behavior_parameters(
    const Document& document, const std::vector<std::pair<std::string, Value>>& given) {
  const std::string who = "behavior '" + document.name + "'";
  for (const auto& [name, value] : given) {
    if (!document.parameter(name)) {
      std::string known;
      for (const auto& p : document.parameters) known += (known.empty() ? "" : ", ") + p.name;
      throw LogicError(who + " has no parameter '" + name + "'" +
                       (known.empty() ? ": it takes no parameters" : " (its parameters: " + known + ")"));
    }
  }
  Values out;
  out.reserve(document.parameters.size());
  for (const auto& p : document.parameters) {
    const Value* v = find_value(given, p.name);
    if (!v && p.default_value) v = &*p.default_value;
    if (!v) throw LogicError(who + ": parameter '" + p.name + "' has no value and no default: give it a value");
    if (auto why = parameter_mismatch(p.spec(), *v)) throw LogicError(who + ": parameter '" + p.name + "' " + *why);
    out.emplace_back(p.name, *v);
  }
  return out;
}

std::unique_ptr<tandem::Container> build_container(const Document& document, const StateRegistry& registry,
                                                   const BehaviorResolver& resolver,
                                                   const std::vector<std::pair<std::string, Value>>& parameters) {
  return Builder(registry, resolver).behavior(document, parameters, "/");
}

std::unique_ptr<Behavior> build_behavior(const Document& document, const StateRegistry& registry,
                                         const BehaviorResolver& resolver, BuildOptions options) {
  auto root = build_container(document, registry, resolver, options.parameters);
  BehaviorOptions bo;
  bo.name = document.name;
  bo.autonomy = options.autonomy;
  bo.inputs = std::move(options.inputs);
  bo.breakpoints = std::move(options.breakpoints);
  return std::make_unique<Behavior>(std::move(root), std::move(bo));
}

}  // namespace tandem::model
