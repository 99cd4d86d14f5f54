// The consistency checker. One pass over the tree: the behavior's own fields, then each container
// with its states (names, implementations, parameters, transitions, autonomy, remapping), then the
// container's control flow (reachability) and data flow (keys that may be undefined). Embedded
// behaviors are resolved once each; their cycles are found by a depth-first search.

#include <algorithm>
#include <array>
#include <cmath>
#include <deque>
#include <set>
#include <string>
#include <unordered_map>
#include <unordered_set>

#include "tandem/core/error.hpp"
#include "tandem/core/parameters.hpp"
#include "tandem/model/check.hpp"

namespace tandem::model {

namespace {

std::string quote(std::string_view s) {
  return "'" + std::string(s) + "'";
}

template <typename Range>
std::string list(const Range& names) {
  std::string out;
  for (const auto& n : names) {
    if (!out.empty()) out += ", ";
    out += std::string_view(n);
  }
  return out.empty() ? "none" : out;
}

bool behavior_name_ok(std::string_view name) {
  const auto letter = [](char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); };
  if (name.empty() || !letter(name.front())) return false;
  return std::all_of(name.begin(), name.end(),
                     [&](char c) { return letter(c) || (c >= '0' && c <= '9') || c == ' ' || c == '_' || c == '-'; });
}

std::string_view type_word(ParamType t) {
  switch (t) {
    case ParamType::number: return "a number";
    case ParamType::integer: return "an integer";
    case ParamType::boolean: return "a bool";
    case ParamType::text: return "a text";
    case ParamType::enumeration: return "an enum";
    case ParamType::any: return "any value";
  }
  return "any value";
}

/// Whether every value a behavior parameter of type `from` (with `options`) can hold fits `to`.
bool type_fits(const BehaviorParameter& from, const ParameterSpec& to) {
  const ParamType f = core_type(from.type);
  switch (to.type) {
    case ParamType::any: return true;
    case ParamType::number: return f == ParamType::number || f == ParamType::integer;
    case ParamType::integer: return f == ParamType::integer;
    case ParamType::boolean: return f == ParamType::boolean;
    case ParamType::text: return f == ParamType::text || f == ParamType::enumeration;
    case ParamType::enumeration:
      if (f != ParamType::enumeration) return false;
      return std::all_of(from.options.begin(), from.options.end(), [&](const std::string& o) {
        return std::find(to.options.begin(), to.options.end(), o) != to.options.end();
      });
  }
  return false;
}

/// What the checker knows of one state of a container: its interface and the keys it brings its
/// own defaults for (a nested container's or an embedded behavior's default userdata).
struct Face {
  bool known = false;
  std::vector<std::string_view> outcomes, inputs, outputs, defaulted;

  [[nodiscard]] bool has_outcome(std::string_view o) const {
    return std::find(outcomes.begin(), outcomes.end(), o) != outcomes.end();
  }
  [[nodiscard]] bool has_key(std::string_view k) const {
    return std::find(inputs.begin(), inputs.end(), k) != inputs.end() ||
           std::find(outputs.begin(), outputs.end(), k) != outputs.end();
  }
};

/// The interface of a container as its own states see it.
struct Scope {
  ContainerKind kind = ContainerKind::state_machine;
  std::vector<std::string_view> outcomes, inputs, outputs, defaults;
};

/// Bit sets over the keys of one container, for the data-flow analysis.
class KeySet {
public:
  KeySet() = default;
  KeySet(std::size_t n, bool full) : words_((n + 63) / 64, full ? ~0ull : 0ull) {}
  void set(std::size_t i) { words_[i / 64] |= 1ull << (i % 64); }
  [[nodiscard]] bool test(std::size_t i) const { return (words_[i / 64] >> (i % 64)) & 1ull; }
  /// this &= other; returns whether this changed.
  bool intersect(const KeySet& other) {
    bool changed = false;
    for (std::size_t w = 0; w < words_.size(); ++w) {
      const auto v = words_[w] & other.words_[w];
      changed |= v != words_[w];
      words_[w] = v;
    }
    return changed;
  }
  void unite(const KeySet& other) {
    for (std::size_t w = 0; w < words_.size(); ++w) words_[w] |= other.words_[w];
  }
  bool operator==(const KeySet&) const = default;

private:
  std::vector<std::uint64_t> words_;
};

/// A set of the few names of one list (a state's outcomes, the keys it remaps, ...): a linear
/// search, with no allocation up to eight of them, where a std::set allocates every node.
class FewNames {
public:
  /// False when `name` is in the set already.
  bool insert(std::string_view name) {
    if (contains(name)) return false;
    if (size_ < inline_.size()) {
      inline_[size_] = name;
    } else {
      more_.push_back(name);
    }
    ++size_;
    return true;
  }
  [[nodiscard]] bool contains(std::string_view name) const noexcept {
    const std::size_t n = std::min(size_, inline_.size());
    return std::find(inline_.begin(), inline_.begin() + static_cast<std::ptrdiff_t>(n), name) !=
               inline_.begin() + static_cast<std::ptrdiff_t>(n) ||
           std::find(more_.begin(), more_.end(), name) != more_.end();
  }

private:
  std::array<std::string_view, 8> inline_{};
  std::size_t size_ = 0;
  std::vector<std::string_view> more_;
};

/// The path a diagnostic names: a container's, or a state's, made only when a diagnostic needs it.
class PathOf {
public:
  PathOf(std::string_view path) noexcept : parent_(path) {}    // NOLINT(google-explicit-constructor)
  PathOf(const std::string& path) noexcept : parent_(path) {}  // NOLINT(google-explicit-constructor)
  PathOf(const char* path) noexcept : parent_(path) {}         // NOLINT(google-explicit-constructor)
  PathOf(std::string_view parent, std::string_view state) noexcept : parent_(parent), state_(state), child_(true) {}
  [[nodiscard]] std::string str() const {
    return child_ ? child_path(parent_, state_.empty() ? "?" : state_) : std::string(parent_);
  }

private:
  std::string_view parent_, state_;
  bool child_ = false;
};

/// "state 'a' (Log)", "state 'b' (behavior 'Other')": how messages name a state, made when needed.
struct Who {
  std::string_view state, implementation;
  bool behavior = false;
  [[nodiscard]] std::string str() const {
    return "state " + quote(state) +
           (behavior ? " (behavior " + quote(implementation) + ")" : " (" + std::string(implementation) + ")");
  }
};

class Checker {
public:
  Checker(const StateRegistry& registry, const BehaviorResolver& resolver, const CheckOptions& options,
          std::vector<Diagnostic>& out)
      : registry_(registry), resolver_(resolver), options_(options), out_(out) {}

  void run(const Document& top) {
    std::vector<std::shared_ptr<const Document>> embedded;
    std::set<std::string, std::less<>> seen{top.name};
    collect_embedded(top.root, seen, embedded);
    document(top, "");
    cycles(top);
    if (!options_.embedded) return;
    for (std::size_t i = 0; i < embedded.size(); ++i) {
      // Breadth-first over every behavior reachable from the top one, each once.
      collect_embedded(embedded[i]->root, seen, embedded);
      document(*embedded[i], "in embedded behavior '" + embedded[i]->name + "': ");
    }
  }

private:
  // ---- reporting ----

  void report(Severity severity, std::string_view code, std::string message, const PathOf& path, Location where) {
    if (severity == Severity::warning && !options_.warnings) return;
    out_.push_back({severity, std::string(code), prefix_ + std::move(message), path.str(), doc_->file, where});
  }
  void error(std::string_view code, std::string message, const PathOf& path, Location where) {
    report(Severity::error, code, std::move(message), path, where);
  }
  void warning(std::string_view code, std::string message, const PathOf& path, Location where) {
    report(Severity::warning, code, std::move(message), path, where);
  }

  std::shared_ptr<const Document> resolve(std::string_view name) {
    if (auto it = resolved_.find(std::string(name)); it != resolved_.end()) return it->second;
    std::shared_ptr<const Document> d = resolver_ ? resolver_(name) : nullptr;
    resolved_.emplace(std::string(name), d);
    return d;
  }

  void collect_embedded(const Container& c, std::set<std::string, std::less<>>& seen,
                        std::vector<std::shared_ptr<const Document>>& out) {
    for (const auto& s : c.states) {
      if (s.kind == StateKind::container) collect_embedded(s.container, seen, out);
      if (s.kind != StateKind::behavior || seen.count(s.implementation)) continue;
      seen.insert(s.implementation);
      if (auto d = resolve(s.implementation)) out.push_back(std::move(d));
    }
  }

  // ---- the behavior ----

  void document(const Document& d, std::string prefix) {
    doc_ = &d;
    prefix_ = std::move(prefix);
    if (d.name.empty()) {
      error("name-missing", "the behavior has no name: give it one under 'name:'", "", d.where);
    } else if (!behavior_name_ok(d.name)) {
      error("name-invalid",
            "the behavior name " + quote(d.name) +
                " may hold only letters, digits, spaces, '_' and '-', and must start with a letter",
            "", d.where);
    }
    if (d.description.empty()) {
      warning("description-missing", "the behavior has no description: say in one sentence what it does", "", d.where);
    }
    if (d.author.empty()) warning("author-missing", "the behavior has no author: say who to ask about it", "", d.where);
    behavior_parameters(d);

    Scope scope;
    scope.kind = d.root.kind;
    if (d.interface.outcomes.empty()) {
      error("interface-no-outcome", "the behavior declares no outcome: list at least one under 'interface: outcomes:'",
            "", d.where);
    }
    declared_names(d.interface.outcomes, "outcome", "/", true);
    declared_names(d.interface.input_keys, "input key", "/", false);
    declared_names(d.interface.output_keys, "output key", "/", false);
    defaults(d.userdata, "/");
    for (const auto& k : d.interface.input_keys) {
      const bool has_default =
          std::any_of(d.userdata.begin(), d.userdata.end(), [&](const UserdataEntry& e) { return e.key == k.text; });
      if (!has_default) {
        warning("interface-key-without-default",
                "input key " + quote(k.text) +
                    " has no default: the behavior starts only when it is given (or give it a default under "
                    "'userdata:')",
                "", k.where);
      }
    }
    fill_scope(scope, d.interface.outcomes, d.interface.input_keys, d.interface.output_keys, d.userdata);
    container(d.root, scope, "/", true);
  }

  void behavior_parameters(const Document& d) {
    FewNames names;
    for (const auto& p : d.parameters) {
      const std::string what = "behavior parameter " + quote(p.name);
      if (p.name.empty()) {
        error("parameter-name-missing", "a behavior parameter has no name: give it one under 'name:'", "", p.where);
      } else if (!is_identifier(p.name)) {
        error("identifier-invalid",
              what + " is not an identifier: use letters, digits and '_', not starting with a digit", "", p.where);
      } else if (!names.insert(p.name)) {
        error("parameter-duplicate", "two behavior parameters are called " + quote(p.name) + ": rename one", "",
              p.where);
      }
      const bool numeric = p.type == ParameterType::number || p.type == ParameterType::integer;
      if (p.type == ParameterType::enumeration && p.options.empty()) {
        error("parameter-enum-without-options",
              what + " is an enum without options: list the values it may take under 'options:'", "", p.where);
      }
      if (p.type != ParameterType::enumeration && !p.options.empty()) {
        error("parameter-limits-invalid",
              what + " lists options, but it is " + std::string(to_string(p.type)) + ": only an enum has options", "",
              p.where);
      }
      if (!numeric && (p.min || p.max)) {
        error("parameter-limits-invalid",
              what + " has min or max, but it is " + std::string(to_string(p.type)) +
                  ": only number and integer parameters have limits",
              "", p.where);
      }
      if (p.min && p.max && *p.min > *p.max) {
        error("parameter-limits-invalid",
              what + " has min " + Value(*p.min).dump() + " above max " + Value(*p.max).dump() + ": swap them", "",
              p.where);
      }
      if (p.default_value && !(p.type == ParameterType::enumeration && p.options.empty())) {
        if (auto why = parameter_mismatch(p.spec(), *p.default_value)) {
          error("parameter-default-invalid", what + ": its default " + *why, "", p.where);
        }
      }
    }
  }

  /// Outcomes and keys a container declares: identifiers, no duplicates, no 'preempted'.
  void declared_names(const std::vector<Name>& names, std::string_view what, const PathOf& path, bool outcomes) {
    FewNames seen;
    for (const auto& n : names) {
      if (!is_identifier(n.text)) {
        error("identifier-invalid",
              "the " + std::string(what) + " " + quote(n.text) +
                  " is not an identifier: use letters, digits and '_', not starting with a digit",
              path, n.where);
      } else if (!seen.insert(n.text)) {
        error("duplicate-name", "the " + std::string(what) + " " + quote(n.text) + " is declared twice: keep one", path,
              n.where);
      }
      if (outcomes && n.text == preempted_outcome) {
        error("outcome-reserved", "the outcome 'preempted' is reserved for preemption: call it something else", path,
              n.where);
      }
    }
  }

  void defaults(const std::vector<UserdataEntry>& entries, const PathOf& path) {
    FewNames seen;
    for (const auto& e : entries) {
      if (!is_identifier(e.key)) {
        error("identifier-invalid", "the userdata key " + quote(e.key) + " is not an identifier", path, e.where);
      } else if (!seen.insert(e.key)) {
        error("duplicate-name", "the userdata key " + quote(e.key) + " has two defaults: keep one", path, e.where);
      }
    }
  }

  static void fill_scope(Scope& scope, const std::vector<Name>& outcomes, const std::vector<Name>& inputs,
                         const std::vector<Name>& outputs, const std::vector<UserdataEntry>& userdata) {
    for (const auto& n : outcomes) scope.outcomes.push_back(n.text);
    for (const auto& n : inputs) scope.inputs.push_back(n.text);
    for (const auto& n : outputs) scope.outputs.push_back(n.text);
    for (const auto& e : userdata) scope.defaults.push_back(e.key);
  }

  // ---- containers ----

  void container(const Container& c, const Scope& scope, const std::string& path, bool root) {
    const std::string kind = c.kind == ContainerKind::concurrency ? "concurrency container"
                             : c.kind == ContainerKind::priority  ? "priority container"
                                                                  : "state machine";
    const std::string where_text = root ? "the root " + kind : "the " + kind + " " + quote(path);
    if (c.states.empty()) {
      error("container-empty", where_text + " has no states: add at least one", path, c.where);
    }
    // The states' interfaces first: transitions and conditions need their siblings' outcomes.
    std::vector<Face> faces(c.states.size());
    std::unordered_map<std::string_view, std::size_t> index;
    index.reserve(c.states.size());
    for (std::size_t i = 0; i < c.states.size(); ++i) {
      const State& s = c.states[i];
      const PathOf spath(path, s.name);
      if (s.name.empty()) {
        error("identifier-invalid", "a state has no name: give it one under 'name:'", spath, s.where);
      } else if (!is_identifier(s.name)) {
        error("identifier-invalid",
              "the state name " + quote(s.name) +
                  " is not an identifier: use letters, digits and '_', not starting with a digit",
              spath, s.where);
      }
      if (!index.emplace(s.name, i).second) {
        error("state-duplicate", where_text + " has two states called " + quote(s.name) + ": rename one", spath,
              s.where);
      }
      faces[i] = state(s, scope, spath);
    }

    if (c.kind == ContainerKind::concurrency) {
      conditions(c, faces, index, scope, path, where_text);
    } else if (c.initial.text.empty()) {
      if (!c.states.empty()) {
        error("initial-missing", where_text + " has no initial state: name one under 'initial:'", path, c.where);
      }
    } else if (!index.count(c.initial.text)) {
      error("initial-unknown",
            where_text + " starts at " + quote(c.initial.text) + ", which is none of its states (" + list(names_of(c)) +
                ")",
            path, c.initial.where.known() ? c.initial.where : c.where);
    }

    std::vector<bool> reachable(c.states.size(), c.kind == ContainerKind::concurrency);
    std::vector<std::vector<std::size_t>> successors(c.states.size());
    std::vector<std::vector<std::pair<std::size_t, std::size_t>>> exits;  // (outcome, from state)
    exits.resize(scope.outcomes.size());
    if (c.kind != ContainerKind::concurrency) {
      for (std::size_t i = 0; i < c.states.size(); ++i) {
        transitions(c.states[i], faces[i], index, scope, PathOf(path, c.states[i].name), kind, successors[i], exits, i);
      }
      if (const auto it = index.find(c.initial.text); it != index.end()) {
        std::vector<std::size_t> stack{it->second};
        reachable[it->second] = true;
        while (!stack.empty()) {
          const std::size_t u = stack.back();
          stack.pop_back();
          for (std::size_t v : successors[u]) {
            if (!reachable[v]) reachable[v] = true, stack.push_back(v);
          }
        }
        for (std::size_t i = 0; i < c.states.size(); ++i) {
          if (!reachable[i]) {
            warning("state-unreachable",
                    "state " + quote(c.states[i].name) + " is never reached: no transition from " +
                        quote(c.initial.text) + " leads to it",
                    child_path(path, c.states[i].name), c.states[i].where);
          }
        }
      }
      for (std::size_t o = 0; o < scope.outcomes.size(); ++o) {
        if (exits[o].empty() && !c.states.empty() && index.count(c.initial.text)) {
          warning("outcome-unused",
                  "no transition leads to the outcome " + quote(scope.outcomes[o]) + " of " + where_text, path,
                  c.where);
        }
      }
    }
    dataflow(c, faces, index, scope, path, successors, reachable, exits);

    // Nested containers last, so that diagnostics follow the document's order within a container.
    for (std::size_t i = 0; i < c.states.size(); ++i) {
      const State& s = c.states[i];
      if (s.kind != StateKind::container) continue;
      Scope inner;
      inner.kind = s.container.kind;
      fill_scope(inner, s.container.outcomes, s.container.input_keys, s.container.output_keys, s.container.userdata);
      container(s.container, inner, child_path(path, s.name), false);
    }
  }

  static std::vector<std::string_view> names_of(const Container& c) {
    std::vector<std::string_view> out;
    for (const auto& s : c.states) out.push_back(s.name);
    return out;
  }

  void conditions(const Container& c, const std::vector<Face>& faces,
                  const std::unordered_map<std::string_view, std::size_t>& index, const Scope& scope,
                  const std::string& path, const std::string& where_text) {
    if (c.conditions.empty()) {
      error("concurrency-no-condition",
            where_text +
                " has no outcome conditions: say under 'conditions:' which child outcomes lead to which "
                "of its outcomes",
            path, c.where);
    }
    std::vector<FewNames> used(c.states.size());
    std::vector<bool> outcome_used(scope.outcomes.size(), false);
    for (const auto& cond : c.conditions) {
      const auto o = std::find(scope.outcomes.begin(), scope.outcomes.end(), cond.outcome);
      if (o == scope.outcomes.end()) {
        error("condition-outcome-unknown",
              "a condition of " + where_text + " leads to " + quote(cond.outcome) +
                  ", which is not one of its outcomes (" + list(scope.outcomes) + ")",
              path, cond.where);
      } else {
        outcome_used[static_cast<std::size_t>(o - scope.outcomes.begin())] = true;
      }
      if (cond.when.empty()) {
        error("condition-empty",
              "the condition for " + quote(cond.outcome) + " of " + where_text +
                  " names no child: list the (child: outcome) pairs that must all hold",
              path, cond.where);
      }
      FewNames children;
      for (const auto& pair : cond.when) {
        const auto it = index.find(pair.outcome);
        if (it == index.end()) {
          error("condition-child-unknown",
                "the condition for " + quote(cond.outcome) + " names " + quote(pair.outcome) + ", which is none of " +
                    "the children of " + where_text + " (" + list(names_of(c)) + ")",
                path, pair.where);
          continue;
        }
        if (!children.insert(pair.outcome)) {
          error("duplicate-name",
                "the condition for " + quote(cond.outcome) + " names child " + quote(pair.outcome) + " twice", path,
                pair.where);
        }
        const Face& f = faces[it->second];
        if (f.known && !f.has_outcome(pair.target)) {
          error("condition-child-outcome-unknown",
                "the condition for " + quote(cond.outcome) + " waits for outcome " + quote(pair.target) + " of " +
                    quote(pair.outcome) + ", which it does not have (its outcomes: " + list(f.outcomes) + ")",
                path, pair.where);
        }
        used[it->second].insert(pair.target);
      }
    }
    for (std::size_t i = 0; i < c.states.size(); ++i) {
      if (!faces[i].known) continue;
      for (const auto& o : faces[i].outcomes) {
        if (!used[i].contains(o)) {
          warning("concurrency-outcome-unused",
                  "no condition of " + where_text + " waits for outcome " + quote(o) + " of " +
                      quote(c.states[i].name) + ": when it ends so, the container waits for its other children",
                  child_path(path, c.states[i].name), c.states[i].where);
        }
      }
    }
    for (std::size_t o = 0; o < scope.outcomes.size(); ++o) {
      if (!outcome_used[o] && !c.conditions.empty()) {
        warning("outcome-unused", "no condition leads to the outcome " + quote(scope.outcomes[o]) + " of " + where_text,
                path, c.where);
      }
    }
  }

  // ---- states ----

  Face state(const State& s, const Scope& scope, const PathOf& path) {
    Face face;
    if (s.rate_hz && !(std::isfinite(*s.rate_hz) && *s.rate_hz > 0)) {
      error("rate-invalid",
            "state " + quote(s.name) + " has tick rate " + Value(*s.rate_hz).dump() + ": give a positive rate in Hz",
            path, s.where);
    }
    switch (s.kind) {
      case StateKind::implementation: face = leaf(s, path); break;
      case StateKind::behavior: face = embedded(s, path); break;
      case StateKind::container: {
        const Container& c = s.container;
        face.known = true;
        for (const auto& n : c.outcomes) face.outcomes.push_back(n.text);
        for (const auto& n : c.input_keys) face.inputs.push_back(n.text);
        for (const auto& n : c.output_keys) face.outputs.push_back(n.text);
        for (const auto& e : c.userdata) face.defaulted.push_back(e.key);
        if (c.outcomes.empty()) {
          error("container-no-outcome",
                "the container " + quote(s.name) + " declares no outcome: list at least one under 'outcomes:'", path,
                s.where);
        }
        declared_names(c.outcomes, "outcome", path, true);
        declared_names(c.input_keys, "input key", path, false);
        declared_names(c.output_keys, "output key", path, false);
        defaults(c.userdata, path);
        break;
      }
    }
    if (scope.kind == ContainerKind::concurrency && !s.transitions.empty()) {
      error("concurrency-transition",
            "state " + quote(s.name) +
                " is a child of a concurrency container, which has no transitions: map its outcomes with the "
                "container's 'conditions:' instead",
            path, s.transitions.front().where);
    }
    if (!face.known) return face;
    FewNames guarded;
    for (const auto& g : s.autonomy) {
      if (!face.has_outcome(g.outcome)) {
        error("autonomy-outcome-unknown",
              "state " + quote(s.name) + " sets the autonomy of outcome " + quote(g.outcome) +
                  ", which it does not have (its outcomes: " + list(face.outcomes) + ")",
              path, g.where);
      } else if (!guarded.insert(g.outcome)) {
        error("duplicate-name", "state " + quote(s.name) + " sets the autonomy of " + quote(g.outcome) + " twice", path,
              g.where);
      }
    }
    FewNames remapped;
    for (const auto& r : s.remapping) {
      if (!face.has_key(r.key)) {
        error("remapping-invalid",
              "state " + quote(s.name) + " remaps key " + quote(r.key) + ", which is none of its keys (inputs: " +
                  list(face.inputs) + "; outputs: " + list(face.outputs) + ")",
              path, r.where);
      } else if (!is_identifier(r.to)) {
        error("remapping-invalid",
              "state " + quote(s.name) + " remaps key " + quote(r.key) + " to " + quote(r.to) +
                  ", which is not an identifier",
              path, r.where);
      } else if (!remapped.insert(r.key)) {
        error("duplicate-name", "state " + quote(s.name) + " remaps key " + quote(r.key) + " twice", path, r.where);
      }
    }
    return face;
  }

  Face leaf(const State& s, const PathOf& path) {
    Face face;
    const auto impl = registry_.find(s.implementation);
    if (!impl) {
      std::string why;
      try {
        (void)registry_.at(s.implementation);
      } catch (const std::exception& e) {
        why = e.what();
      }
      error("implementation-unknown", "state " + quote(s.name) + ": " + why, path, s.where);
      return face;
    }
    const Who who{s.name, impl->name};
    const bool complete = parameter_values(s, impl->spec.parameters, who, path, "");
    const StateSpec* spec = &impl->spec;
    if (impl->specialize) {
      if (complete) {
        try {
          Parameters given;
          for (const auto& pv : s.parameters) given.set(pv.name, *value_of(pv));
          const Parameters resolved = Parameters::resolve(who.str(), impl->spec, given);
          owned_specs_.push_back(impl->instance_spec(resolved));
          validate_spec(impl->name, owned_specs_.back());
          spec = &owned_specs_.back();
        } catch (const std::exception& e) {
          error("instance-rejected", who.str() + " cannot be made with these parameter values: " + e.what(), path,
                s.where);
          return face;
        }
      }
    }
    face.known = true;
    for (const auto& o : spec->outcomes) face.outcomes.push_back(o);
    for (const auto& k : spec->input_keys) face.inputs.push_back(k.name);
    for (const auto& k : spec->output_keys) face.outputs.push_back(k.name);
    return face;
  }

  /// The value a parameter takes for checking: its literal, or the referenced behavior parameter's
  /// default; nullptr when a reference has no default to go by.
  const Value* value_of(const ParameterValue& pv) const {
    if (!pv.is_reference()) return &pv.literal;
    const BehaviorParameter* bp = doc_->parameter(pv.reference);
    return bp && bp->default_value ? &*bp->default_value : nullptr;
  }

  /// Checks the values of `s` against `declared`. True when every value is known (so that the
  /// implementation can be asked for the instance's interface).
  bool parameter_values(const State& s, const std::vector<ParameterSpec>& declared, const Who& who, const PathOf& path,
                        const std::string& of) {
    bool complete = true;
    FewNames given;
    for (const auto& pv : s.parameters) {
      const auto spec =
          std::find_if(declared.begin(), declared.end(), [&](const ParameterSpec& p) { return p.name == pv.name; });
      if (!given.insert(pv.name)) {
        error("duplicate-name", who.str() + " sets parameter " + quote(pv.name) + " twice", path, pv.where);
        continue;
      }
      if (spec == declared.end()) {
        std::vector<std::string_view> names;
        for (const auto& p : declared) names.push_back(p.name);
        error("parameter-unknown",
              who.str() + " has no parameter " + quote(pv.name) + of + " (its parameters: " + list(names) + ")", path,
              pv.where);
        complete = false;
        continue;
      }
      if (!pv.is_reference()) {
        if (auto why = parameter_mismatch(*spec, pv.literal)) {
          error("parameter-mismatch", who.str() + ": parameter " + quote(pv.name) + " " + *why, path, pv.where);
          complete = false;
        }
        continue;
      }
      const BehaviorParameter* bp = doc_->parameter(pv.reference);
      if (!bp) {
        std::vector<std::string_view> names;
        for (const auto& p : doc_->parameters) names.push_back(p.name);
        error("parameter-reference-unknown",
              who.str() + ": parameter " + quote(pv.name) + " refers to behavior parameter " + quote(pv.reference) +
                  ", which the behavior does not have (its parameters: " + list(names) + ")",
              path, pv.where);
        complete = false;
        continue;
      }
      if (!type_fits(*bp, *spec)) {
        error("parameter-reference-mismatch",
              who.str() + ": parameter " + quote(pv.name) + " expects " + std::string(type_word(spec->type)) +
                  ", but behavior parameter " + quote(bp->name) + " is " + std::string(to_string(bp->type)) +
                  (bp->type == ParameterType::enumeration && spec->type == ParamType::enumeration
                       ? " with options the state does not have"
                       : ""),
              path, pv.where);
        complete = false;
        continue;
      }
      if (bp->default_value) {
        if (auto why = parameter_mismatch(*spec, *bp->default_value)) {
          error("parameter-reference-mismatch",
                who.str() + ": parameter " + quote(pv.name) + " gets the default of behavior parameter " +
                    quote(bp->name) + ", which " + *why,
                path, pv.where);
          complete = false;
        }
      } else {
        complete = false;  // known only when the behavior starts
      }
    }
    for (const auto& p : declared) {
      if (!p.default_value && !given.contains(p.name)) {
        error("parameter-missing",
              who.str() + " gives no value to parameter " + quote(p.name) + of + ", which has no default: give it one",
              path, s.where);
        complete = false;
      }
    }
    return complete;
  }

  Face embedded(const State& s, const PathOf& path) {
    Face face;
    const auto d = resolve(s.implementation);
    if (!d) {
      error("behavior-unknown",
            "state " + quote(s.name) + " embeds behavior " + quote(s.implementation) +
                ", which cannot be found: is its document in the behavior library?",
            path, s.where);
      return face;
    }
    std::vector<ParameterSpec> declared;
    declared.reserve(d->parameters.size());
    for (const auto& p : d->parameters) declared.push_back(p.spec());
    (void)parameter_values(s, declared, Who{s.name, d->name, true}, path, "");
    face.known = true;
    for (const auto& n : d->interface.outcomes) face.outcomes.push_back(n.text);
    for (const auto& n : d->interface.input_keys) face.inputs.push_back(n.text);
    for (const auto& n : d->interface.output_keys) face.outputs.push_back(n.text);
    for (const auto& e : d->userdata) face.defaulted.push_back(e.key);
    return face;
  }

  void transitions(const State& s, const Face& face, const std::unordered_map<std::string_view, std::size_t>& index,
                   const Scope& scope, const PathOf& path, const std::string& kind,
                   std::vector<std::size_t>& successors,
                   std::vector<std::vector<std::pair<std::size_t, std::size_t>>>& exits, std::size_t self) {
    FewNames connected;
    for (const auto& t : s.transitions) {
      std::optional<std::size_t> outcome_index;
      if (face.known) {
        const auto o = std::find(face.outcomes.begin(), face.outcomes.end(), t.outcome);
        if (o == face.outcomes.end()) {
          error("transition-outcome-unknown",
                "state " + quote(s.name) + " connects outcome " + quote(t.outcome) +
                    ", which it does not have (its outcomes: " + list(face.outcomes) + ")",
                path, t.where);
          continue;
        }
        outcome_index = static_cast<std::size_t>(o - face.outcomes.begin());
      }
      if (!connected.insert(t.outcome)) {
        error("duplicate-name", "state " + quote(s.name) + " connects outcome " + quote(t.outcome) + " twice", path,
              t.where);
        continue;
      }
      const auto sibling = index.find(t.target);
      const auto out = std::find(scope.outcomes.begin(), scope.outcomes.end(), t.target);
      if (sibling != index.end() && out != scope.outcomes.end()) {
        error("transition-ambiguous",
              "state " + quote(s.name) + " connects " + quote(t.outcome) + " to " + quote(t.target) +
                  ", which names both a state and an outcome of the " + kind + ": rename one",
              path, t.where);
      } else if (sibling != index.end()) {
        successors.push_back(sibling->second);
      } else if (out != scope.outcomes.end()) {
        exits[static_cast<std::size_t>(out - scope.outcomes.begin())].emplace_back(outcome_index.value_or(0), self);
      } else {
        error("transition-target-unknown",
              "state " + quote(s.name) + " connects " + quote(t.outcome) + " to " + quote(t.target) +
                  ", which is neither a state of the " + kind + " nor one of its outcomes (" + list(scope.outcomes) +
                  ")",
              path, t.where);
      }
    }
    if (!face.known) return;
    for (const auto& o : face.outcomes) {
      if (!connected.contains(o)) {
        error("outcome-unconnected",
              "state " + quote(s.name) + " leaves outcome " + quote(o) + " unconnected: connect it to a state or " +
                  "to an outcome of the " + kind,
              path, s.where);
      }
    }
  }

  // ---- data flow ----

  /// Proves that every key a state reads is defined whenever it is entered: written by a state on
  /// every path from the initial state, an input key of the container, or a default. Also warns when
  /// an output key of the container may be undefined when it finishes.
  void dataflow(const Container& c, const std::vector<Face>& faces,
                const std::unordered_map<std::string_view, std::size_t>& index, const Scope& scope,
                const std::string& path, const std::vector<std::vector<std::size_t>>& successors,
                const std::vector<bool>& reachable,
                const std::vector<std::vector<std::pair<std::size_t, std::size_t>>>& exits) {
    const std::size_t n = c.states.size();
    if (n == 0) return;
    const bool concurrent = c.kind == ContainerKind::concurrency;
    const auto initial = index.find(c.initial.text);
    if (!concurrent && initial == index.end()) return;

    // Intern the container's keys.
    std::unordered_map<std::string_view, std::size_t> keys;
    std::vector<std::string_view> key_names;
    const auto intern = [&](std::string_view k) {
      const auto [it, inserted] = keys.emplace(k, key_names.size());
      if (inserted) key_names.push_back(k);
      return it->second;
    };
    std::vector<std::vector<std::size_t>> reads(n), writes(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Face& f = faces[i];
      if (!f.known) continue;
      const State& s = c.states[i];
      const auto remapped = [&](std::string_view k) -> std::string_view {
        for (const auto& r : s.remapping) {
          if (r.key == k) return r.to;
        }
        return k;
      };
      for (const auto& k : f.inputs) {
        if (std::find(f.defaulted.begin(), f.defaulted.end(), k) != f.defaulted.end()) continue;
        reads[i].push_back(intern(remapped(k)));
      }
      for (const auto& k : f.outputs) writes[i].push_back(intern(remapped(k)));
    }
    std::vector<std::size_t> entry_keys;
    for (const auto& k : scope.inputs) entry_keys.push_back(intern(k));
    for (const auto& k : scope.defaults) entry_keys.push_back(intern(k));
    std::vector<std::size_t> output_keys;
    for (const auto& k : scope.outputs) output_keys.push_back(intern(k));
    const std::size_t m = key_names.size();
    if (m == 0) return;

    KeySet entry(m, false);
    for (auto k : entry_keys) entry.set(k);
    std::vector<KeySet> in(n, KeySet(m, !concurrent));
    std::vector<KeySet> out(n);
    const auto out_of = [&](std::size_t i) {
      KeySet o = in[i];
      for (auto k : writes[i]) o.set(k);
      return o;
    };
    if (concurrent) {
      for (std::size_t i = 0; i < n; ++i) in[i] = entry;
    } else {
      // Must-analysis: in[s] = intersection of out[p] over predecessors, starting from "all keys";
      // a state is (re)visited when first reached and whenever its in-set shrinks.
      const std::size_t start = initial->second;
      in[start] = entry;
      std::vector<bool> visited(n, false), queued(n, false);
      std::vector<std::size_t> work{start};
      queued[start] = true;
      while (!work.empty()) {
        const std::size_t u = work.back();
        work.pop_back();
        queued[u] = false;
        visited[u] = true;
        out[u] = out_of(u);
        for (std::size_t v : successors[u]) {
          const bool changed = in[v].intersect(out[u]);
          if ((changed || !visited[v]) && !queued[v]) {
            queued[v] = true;
            work.push_back(v);
          }
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      if (!reachable[i] || !faces[i].known) continue;
      for (auto k : reads[i]) {
        if (in[i].test(k)) continue;
        const State& s = c.states[i];
        std::string how;
        if (concurrent) {
          how = "nothing writes it before the concurrency container starts its children, and it has no default";
        } else {
          how = "it is not written on the path " + undefined_path(c, successors, writes, initial->second, i, k) +
                ", and it has no default";
        }
        error("key-may-be-undefined",
              "key " + quote(key_names[k]) + " may be undefined when state " + quote(s.name) + " reads it: " + how +
                  ". Write it before, or give it a default under 'userdata:'",
              child_path(path, s.name), s.where);
      }
    }
    // The container's output keys when it finishes.
    if (concurrent) {
      for (const auto& cond : c.conditions) {
        KeySet done = entry;
        std::string pairs;
        for (const auto& p : cond.when) {
          if (const auto it = index.find(p.outcome); it != index.end()) {
            for (auto k : writes[it->second]) done.set(k);
          }
          pairs += (pairs.empty() ? "" : ", ") + p.outcome + ": " + p.target;
        }
        for (auto k : output_keys) {
          if (!done.test(k)) {
            warning("output-may-be-undefined",
                    "output key " + quote(key_names[k]) + " may be undefined when the container ends with " +
                        quote(cond.outcome) + ": none of " + pairs + " writes it, and it has no default",
                    path, cond.where);
          }
        }
      }
      return;
    }
    for (std::size_t o = 0; o < exits.size(); ++o) {
      for (const auto& [outcome_index, from] : exits[o]) {
        if (!reachable[from]) continue;
        const KeySet done = out_of(from);
        for (auto k : output_keys) {
          if (done.test(k)) continue;
          warning("output-may-be-undefined",
                  "output key " + quote(key_names[k]) + " may be undefined when the container ends with " +
                      quote(scope.outcomes[o]) + ": it is not written on the path " +
                      undefined_path(c, successors, writes, initial->second, from, k) + " -> " +
                      std::string(scope.outcomes[o]) + ", and it has no default",
                  path, c.states[from].where);
        }
      }
    }
  }

  /// A path from the initial state to `target` on which no state writes key `k` (before `target`,
  /// the target itself may), as "a -> b -> target".
  static std::string undefined_path(const Container& c, const std::vector<std::vector<std::size_t>>& successors,
                                    const std::vector<std::vector<std::size_t>>& writes, std::size_t start,
                                    std::size_t target, std::size_t k) {
    const auto writes_k = [&](std::size_t i) {
      return std::find(writes[i].begin(), writes[i].end(), k) != writes[i].end();
    };
    std::vector<std::int64_t> parent(c.states.size(), -2);
    std::deque<std::size_t> queue{start};
    parent[start] = -1;
    bool found = false;
    while (!queue.empty()) {
      const std::size_t u = queue.front();
      queue.pop_front();
      if (u == target) {
        found = true;
        break;
      }
      if (writes_k(u)) continue;
      for (std::size_t v : successors[u]) {
        if (parent[v] == -2) {
          parent[v] = static_cast<std::int64_t>(u);
          queue.push_back(v);
        }
      }
    }
    if (!found) return c.states[target].name;
    std::vector<std::string_view> names;
    for (std::int64_t v = static_cast<std::int64_t>(target); v >= 0; v = parent[static_cast<std::size_t>(v)]) {
      names.push_back(c.states[static_cast<std::size_t>(v)].name);
    }
    std::string out;
    for (auto it = names.rbegin(); it != names.rend(); ++it) out += (out.empty() ? "" : " -> ") + std::string(*it);
    return out;
  }

  // ---- embedded behavior cycles ----

  void cycles(const Document& top) {
    doc_ = &top;
    prefix_.clear();
    std::vector<std::string> stack{top.name};
    visit_for_cycles(top.root, "/", stack, true);
  }

  /// Depth-first search over embedded behaviors; reports each cycle at the top document's state
  /// that leads into it.
  void visit_for_cycles(const Container& c, const std::string& path, std::vector<std::string>& stack, bool top) {
    for (const auto& s : c.states) {
      const std::string spath = top ? child_path(path, s.name) : path;
      if (s.kind == StateKind::container) {
        visit_for_cycles(s.container, spath, stack, top);
        continue;
      }
      if (s.kind != StateKind::behavior) continue;
      if (const auto it = std::find(stack.begin(), stack.end(), s.implementation); it != stack.end()) {
        if (!cycle_reported_) {
          std::string chain;
          for (auto i = it; i != stack.end(); ++i) chain += *i + " -> ";
          chain += s.implementation;
          error("behavior-cycle", "embedded behaviors form a cycle, " + chain + ": a behavior cannot contain itself",
                cycle_path_.empty() ? spath : cycle_path_, cycle_where_.known() ? cycle_where_ : s.where);
          cycle_reported_ = true;
        }
        continue;
      }
      if (acyclic_.count(s.implementation)) continue;
      const auto d = resolve(s.implementation);
      if (!d) continue;
      if (top) {
        cycle_reported_ = false;
        cycle_path_ = spath;
        cycle_where_ = s.where;
      }
      stack.push_back(s.implementation);
      const std::size_t before = out_.size();
      visit_for_cycles(d->root, spath, stack, false);
      stack.pop_back();
      if (out_.size() == before) acyclic_.insert(s.implementation);
      if (top) {
        cycle_path_.clear();
        cycle_where_ = {};
      }
    }
  }

  const StateRegistry& registry_;
  const BehaviorResolver& resolver_;
  const CheckOptions& options_;
  std::vector<Diagnostic>& out_;
  const Document* doc_ = nullptr;
  std::string prefix_;
  std::deque<StateSpec> owned_specs_;
  std::unordered_map<std::string, std::shared_ptr<const Document>> resolved_;
  std::unordered_set<std::string> acyclic_;
  bool cycle_reported_ = false;
  std::string cycle_path_;
  Location cycle_where_{};
};

}  // namespace

std::vector<Diagnostic> check(const Document& document, const StateRegistry& registry, const BehaviorResolver& resolver,
                              const CheckOptions& options) {
  std::vector<Diagnostic> out;
  Checker(registry, resolver, options, out).run(document);
  return out;
}

}  // namespace tandem::model
