#pragma once
// The one reader of behavior documents, for both of their forms: YAML text (parse.cpp, libfyaml's
// event stream) and the JSON form (json.cpp, a walk over the JSON value). A source turns its form
// into one stream of events (scalars, starts and ends of mappings and lists) and says where each
// event is in its own terms (line and column; JSON Pointer). The reader reads the stream by
// recursive descent straight into the model, so both forms give the same Document, the same checks
// and the same messages. Every deviation from the format is a diagnostic at the event's place;
// reading goes on after an error where it can, so one pass reports every mistake, and stops only
// when the source is broken.
//
// A source provides:
//   using Place;                          where an event is (cheap to copy)
//   static constexpr bool unique_keys;    its mappings cannot repeat a key (JSON objects)
//   static constexpr bool stable_text;    a key's text() stays valid after the next event
//   bool next(); bool fatal() const;      the next event; false once broken or at the end
//   Event type() const; Place here() const; Location location(Place) const;
//   std::string_view text() const;        the scalar's text (or its printed form)
//   std::optional<std::string_view> string() const;   the scalar as text, when it is one ("" for null)
//   Value value() const;                  the scalar's value
//   bool reference() const;               the scalar is a reference to a behavior parameter
//   void skip();                          past the node the current event starts, to its last event
//   std::size_t size() const;             how many entries the node it starts has, when known (else 0)
//   static const char* shape(Event); std::string found() const;   for messages
//   Diagnostic diagnostic(std::string code, std::string message, Place where) const;   an error there
//   std::vector<Diagnostic>& diagnostics();   where errors go
//   void end();                           after the document: what may follow it
//   static constexpr std::string_view reference_syntax, document_shape, format_hint;   for messages
//
// Format versions: `format_` holds the version the document declares. Version 1 is the only one so
// far; when the format changes, the handlers below branch on `format_` so that older files still read.

#include <algorithm>
#include <array>
#include <cstdint>
#include <deque>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/model/yaml.hpp"
#include "text.hpp"

namespace tandem::model::detail {

enum class Event : std::uint8_t { none, scalar, mapping, mapping_end, sequence, sequence_end, other };

inline constexpr int max_depth = 64;

/// What a value is, for messages: up to four pieces joined only when a message needs them, so that
/// reading a correct document builds no message text at all.
struct What {
  What(const char* a) noexcept : parts{a, {}, {}, {}} {}         // NOLINT(google-explicit-constructor)
  What(std::string_view a) noexcept : parts{a, {}, {}, {}} {}    // NOLINT(google-explicit-constructor)
  What(const std::string& a) noexcept : parts{a, {}, {}, {}} {}  // NOLINT(google-explicit-constructor)
  What(std::string_view a, std::string_view b, std::string_view c = {}, std::string_view d = {}) noexcept
      : parts{a, b, c, d} {}
  [[nodiscard]] std::string str() const {
    std::string out;
    for (auto p : parts) out += p;
    return out;
  }
  std::array<std::string_view, 4> parts;
};

/// The keys a state may have, and which kinds of state each applies to.
enum KeyFor : unsigned {
  for_leaf = 1,
  for_behavior = 2,
  for_machine = 4,  // state machine and priority containers
  for_concurrency = 8,
  for_root = 16,
  for_child = for_leaf | for_behavior | for_machine | for_concurrency,
  for_container = for_machine | for_concurrency,
};

enum class Key : std::uint8_t {
  name,
  implementation,
  container,
  behavior,
  parameters,
  outcomes,
  input_keys,
  output_keys,
  userdata,
  initial,
  states,
  conditions,
  transitions,
  autonomy,
  remapping,
  rate,
  position,
  layout
};

struct StateKey {
  std::string_view name;
  unsigned applies;
  Key key;
};

inline constexpr std::array state_keys{
    StateKey{"name", for_child, Key::name},
    StateKey{"implementation", for_leaf, Key::implementation},
    StateKey{"container", for_container | for_root, Key::container},
    StateKey{"behavior", for_behavior, Key::behavior},
    StateKey{"parameters", for_leaf | for_behavior, Key::parameters},
    StateKey{"outcomes", for_container, Key::outcomes},
    StateKey{"input_keys", for_container, Key::input_keys},
    StateKey{"output_keys", for_container, Key::output_keys},
    StateKey{"userdata", for_container, Key::userdata},
    StateKey{"initial", for_machine | for_root, Key::initial},
    StateKey{"states", for_container | for_root, Key::states},
    StateKey{"conditions", for_concurrency | for_root, Key::conditions},
    StateKey{"transitions", for_child, Key::transitions},
    StateKey{"autonomy", for_child, Key::autonomy},
    StateKey{"remapping", for_child, Key::remapping},
    StateKey{"rate", for_leaf, Key::rate},
    StateKey{"position", for_child, Key::position},
    StateKey{"layout", for_container | for_root, Key::layout},
};

template <typename Source>
class Reader {
public:
  using Place = typename Source::Place;

  Reader(Source& source, std::string file) : src_(source), file_(std::move(file)) {}

  /// Reads the document whose first event is the current one.
  void read(Document& doc) {
    doc.file = file_;
    document_place_ = here();
    doc.where = at(document_place_);
    document(doc);
    if (!fatal()) src_.end();
    finish();
  }

private:
  // ---- events ----

  [[nodiscard]] Event type() const noexcept { return src_.type(); }
  [[nodiscard]] bool fatal() const noexcept { return src_.fatal(); }
  [[nodiscard]] Place here() const noexcept { return src_.here(); }
  [[nodiscard]] Location at(Place p) const noexcept { return src_.location(p); }
  bool next() { return src_.next(); }
  void skip() { src_.skip(); }

  void error(std::string code, std::string message, Place where) {
    src_.diagnostics().push_back(src_.diagnostic(std::move(code), std::move(message), where));
  }

  void finish() {
    if (future_) {
      // A newer format may have any key: the only useful thing to say is which version it is.
      auto& out = src_.diagnostics();
      Diagnostic d = *future_;
      out.erase(out.begin() + static_cast<std::ptrdiff_t>(std::min(first_diagnostic_, out.size())), out.end());
      out.push_back(std::move(d));
    }
  }

  // ---- shapes ----

  /// True when the current event starts a node of type `want`; else reports and skips the node.
  bool expect(Event want, const What& what, const char* wanted = nullptr) {
    if (type() == want) return true;
    error("wrong-type", what.str() + " must be " + (wanted ? wanted : Source::shape(want)) + ", not " + src_.found(),
          here());
    skip();
    return false;
  }

  /// Reads a mapping: `on_key(key, where)` is called with the current event at the value's first
  /// event and must consume the value. Reports non-scalar and duplicate keys.
  template <typename F>
  void mapping(const What& what, F&& on_key) {
    if (!expect(Event::mapping, what)) return;
    // The keys seen so far, in a list reused by every mapping at this depth.
    if (seen_.size() <= depth_) seen_.resize(depth_ + 1);
    ++depth_;
    struct Leave {
      std::size_t& depth;
      ~Leave() { --depth; }
    } leave{depth_};
    std::vector<std::string>& seen = seen_[depth_ - 1];
    seen.clear();
    while (next()) {
      if (type() == Event::mapping_end) return;
      if (type() != Event::scalar) {
        error("wrong-type", "the keys of " + what.str() + " must be names, not " + src_.found(), here());
        skip();
        if (!next()) return;
        skip();
        continue;
      }
      // A key's text lives until the next event, unless the source keeps it (JSON).
      const std::conditional_t<Source::stable_text, std::string_view, std::string> key(src_.text());
      const Place where = here();
      if (src_.reference()) {
        error("yaml-unsupported", std::string(Source::reference_syntax) + " applies to parameter values, not to keys",
              where);
      }
      if constexpr (!Source::unique_keys) {
        if (std::find(seen.begin(), seen.end(), key) != seen.end()) {
          error("duplicate-key", "'" + std::string(key) + "' appears twice in " + what.str() + ": keep one", where);
          if (!next()) return;
          skip();
          continue;
        }
        seen.emplace_back(key);
      }
      if (!next()) return;
      on_key(std::string_view(key), where);
    }
  }

  template <typename F>
  void sequence(const What& what, F&& on_item) {
    if (!expect(Event::sequence, what)) return;
    while (next()) {
      if (type() == Event::sequence_end) return;
      on_item();
    }
  }

  void unknown_key(std::string_view key, Place where, std::string_view in,
                   std::initializer_list<std::string_view> known) {
    error("unknown-key", unknown_key_message(key, in, known), where);
    skip();
  }

  /// A scalar as text; null reads as "".
  std::optional<std::string> string(const What& what) {
    if (!expect(Event::scalar, what)) return std::nullopt;
    no_reference(what);
    if (auto t = src_.string()) return std::string(*t);
    error("wrong-type", what.str() + " must be " + Source::shape(Event::scalar) + ", not " + src_.found(), here());
    return std::nullopt;
  }

  void no_reference(const What& what) {
    if (src_.reference()) {
      error("yaml-unsupported",
            std::string(Source::reference_syntax) + " applies to parameter values of states, not to " + what.str(),
            here());
    }
  }

  std::optional<double> number(const What& what) {
    if (!expect(Event::scalar, what, "a number")) return std::nullopt;
    no_reference(what);
    if (const Value v = src_.value(); v.is_number()) return v.get<double>();
    error("wrong-type", what.str() + " must be a number, not " + src_.found(), here());
    return std::nullopt;
  }

  /// A list of names.
  std::vector<Name> names(std::string_view what) {
    std::vector<Name> out;
    out.reserve(src_.size());
    sequence(what, [&] {
      const Place where = here();
      if (auto s = string({what, " items"})) out.push_back({std::move(*s), at(where)});
    });
    return out;
  }

  std::vector<std::string> strings(std::string_view what) {
    std::vector<std::string> out;
    sequence(what, [&] {
      if (auto s = string({what, " items"})) out.push_back(std::move(*s));
    });
    return out;
  }

  /// Any value, as the JSON value it denotes.
  Value value(const What& what, int depth = 0) {
    if (depth > max_depth) {
      error("wrong-type", what.str() + " is nested too deeply (more than 64 levels)", here());
      skip();
      return nullptr;
    }
    switch (type()) {
      case Event::scalar: no_reference(what); return src_.value();
      case Event::sequence: {
        Value out = Value::array();
        sequence(what, [&] { out.push_back(value(what, depth + 1)); });
        return out;
      }
      case Event::mapping: {
        Value out = Value::object();
        mapping(what, [&](std::string_view key, Place) { out[std::string(key)] = value(what, depth + 1); });
        return out;
      }
      default: return nullptr;  // an alias, already reported
    }
  }

  std::optional<Position> position(const What& what) {
    if (!expect(Event::sequence, what, "two numbers [x, y]")) return std::nullopt;
    const Place where = here();
    std::array<double, 2> xy{};
    std::size_t n = 0;
    bool ok = true;
    while (next()) {
      if (type() == Event::sequence_end) break;
      if (auto d = number({what.parts[0], what.parts[1], what.parts[2], " coordinates"})) {
        if (n < xy.size()) xy[n] = *d;
        ++n;
      } else {
        ok = false;
        ++n;
      }
    }
    if (!ok) return std::nullopt;
    if (n != 2) {
      error("wrong-type", what.str() + " must be two numbers [x, y], not " + std::to_string(n), where);
      return std::nullopt;
    }
    return Position{xy[0], xy[1]};
  }

  // ---- the document ----

  void document(Document& doc) {
    if (type() != Event::mapping) {
      error("wrong-type",
            "a behavior document must be " + std::string(Source::document_shape) + ", not " + src_.found(), here());
      skip();
      return;
    }
    first_diagnostic_ = src_.diagnostics().size();
    bool has_format = false, has_root = false;
    mapping("the document", [&](std::string_view key, Place where) {
      if (key == "format") {
        has_format = true;
        read_format(doc);
      } else if (key == "name") {
        if (auto s = string("name")) doc.name = std::move(*s);
      } else if (key == "description") {
        if (auto s = string("description")) doc.description = std::move(*s);
      } else if (key == "author") {
        if (auto s = string("author")) doc.author = std::move(*s);
      } else if (key == "date") {
        if (auto s = string("date")) doc.date = std::move(*s);
      } else if (key == "tags") {
        doc.tags = strings("tags");
      } else if (key == "parameters") {
        sequence("parameters", [&] { doc.parameters.push_back(parameter()); });
      } else if (key == "interface") {
        interface(doc.interface);
      } else if (key == "userdata") {
        doc.userdata = userdata("userdata");
      } else if (key == "root") {
        has_root = true;
        doc.root.where = at(here());
        State holder;
        state(holder, for_root, 0);
        doc.root = std::move(holder.container);
      } else {
        unknown_key(
            key, where, "a behavior document",
            {"format", "name", "description", "author", "date", "tags", "parameters", "interface", "userdata", "root"});
      }
    });
    if (fatal()) return;
    const Place start = document_place_;
    if (!has_format) {
      error("format-missing", "the document does not say its format version: add " + std::string(Source::format_hint),
            start);
    }
    if (!has_root) error("missing-field", "the document has no 'root' container: add one", start);
  }

  void read_format(Document& doc) {
    const Place where = here();
    if (type() == Event::scalar && !src_.reference()) {
      const Value v = src_.value();
      if (v.is_number_integer() && v.get<std::int64_t>() >= 1) {
        const auto version = v.get<std::int64_t>();
        if (version > current_format) {
          future_ = src_.diagnostic("format-unsupported",
                                    "the document is written in format " + std::to_string(version) +
                                        ", but this Tandem reads formats up to " + std::to_string(current_format) +
                                        ": update Tandem to read it",
                                    where);
        } else {
          doc.format = static_cast<int>(version);
          format_ = doc.format;
        }
        return;
      }
    }
    error("format-unsupported",
          "the format version must be a positive whole number such as " + std::to_string(current_format) + ", not " +
              src_.found(),
          where);
    skip();
  }

  BehaviorParameter parameter() {
    BehaviorParameter p;
    const Place start = here();
    p.where = at(start);
    bool has_type = false;
    mapping("a behavior parameter", [&](std::string_view key, Place where) {
      if (key == "name") {
        if (auto s = string("the parameter name")) p.name = std::move(*s);
      } else if (key == "type") {
        has_type = true;
        if (auto s = string("the parameter type")) {
          if (auto t = parse_parameter_type(*s)) {
            p.type = *t;
          } else {
            error("bad-value",
                  "the parameter type '" + *s + "' does not exist: use enum, number, integer, bool, text or yaml",
                  here());
          }
        }
      } else if (key == "label") {
        if (auto s = string("the parameter label")) p.label = std::move(*s);
      } else if (key == "hint") {
        if (auto s = string("the parameter hint")) p.hint = std::move(*s);
      } else if (key == "default") {
        p.default_value = value("the parameter default");
      } else if (key == "min") {
        p.min = number("min");
      } else if (key == "max") {
        p.max = number("max");
      } else if (key == "options") {
        p.options = strings("options");
      } else {
        unknown_key(key, where, "a behavior parameter",
                    {"name", "type", "label", "hint", "default", "min", "max", "options"});
      }
    });
    if (!has_type && !fatal()) {
      error("missing-field",
            "the behavior parameter '" + p.name +
                "' has no type: add 'type:' (enum, number, integer, bool, text or yaml)",
            start);
    }
    return p;
  }

  void interface(Interface& itf) {
    mapping("the interface", [&](std::string_view key, Place where) {
      if (key == "outcomes") {
        itf.outcomes = names("outcomes");
      } else if (key == "input_keys") {
        itf.input_keys = names("input_keys");
      } else if (key == "output_keys") {
        itf.output_keys = names("output_keys");
      } else {
        unknown_key(key, where, "the interface", {"outcomes", "input_keys", "output_keys"});
      }
    });
  }

  std::vector<UserdataEntry> userdata(std::string_view what) {
    std::vector<UserdataEntry> out;
    mapping(what, [&](std::string_view key, Place where) {
      out.push_back({std::string(key), value({"the default of '", key, "'"}), at(where)});
    });
    return out;
  }

  template <typename Item, typename Make>
  std::vector<Item> string_map(std::string_view what, Make make) {
    std::vector<Item> out;
    out.reserve(src_.size());
    mapping(what, [&](std::string_view key, Place where) {
      if (auto s = string({what, " of '", key, "'"})) out.push_back(make(key, std::move(*s), at(where)));
    });
    return out;
  }

  std::vector<ParameterValue> parameter_values() {
    std::vector<ParameterValue> out;
    out.reserve(src_.size());
    mapping("parameters", [&](std::string_view key, Place where) {
      ParameterValue pv;
      pv.name = key;
      pv.where = at(where);
      if (type() == Event::scalar && src_.reference()) {
        pv.reference = std::string(src_.text());
        if (pv.reference.empty()) {
          error("bad-value",
                std::string(Source::reference_syntax) +
                    " needs the name of a behavior parameter: " + std::string(Source::reference_syntax),
                here());
        }
      } else {
        pv.literal = value({"the value of parameter '", key, "'"});
      }
      out.push_back(std::move(pv));
    });
    return out;
  }

  std::vector<AutonomyGuard> autonomy() {
    std::vector<AutonomyGuard> out;
    out.reserve(src_.size());
    mapping("autonomy", [&](std::string_view key, Place where) {
      if (auto s = string({"the autonomy level of '", key, "'"})) {
        if (auto level = parse_autonomy(*s)) {
          out.push_back({std::string(key), *level, at(where)});
        } else {
          error("bad-value",
                "the autonomy level '" + *s + "' of outcome '" + std::string(key) +
                    "' does not exist: use off, low, high or full",
                here());
        }
      }
    });
    return out;
  }

  std::vector<ConcurrencyCondition> conditions() {
    std::vector<ConcurrencyCondition> out;
    sequence("conditions", [&] {
      ConcurrencyCondition c;
      const Place start = here();
      c.where = at(start);
      bool has_outcome = false, has_when = false;
      mapping("a concurrency condition", [&](std::string_view key, Place where) {
        if (key == "outcome") {
          has_outcome = true;
          if (auto s = string("the condition's outcome")) c.outcome = std::move(*s);
        } else if (key == "when") {
          has_when = true;
          c.when = string_map<Transition>("when", [](std::string_view child, std::string outcome, Location w) {
            return Transition{std::string(child), std::move(outcome), w};
          });
        } else {
          unknown_key(key, where, "a concurrency condition", {"outcome", "when"});
        }
      });
      if (!fatal() && (!has_outcome || !has_when)) {
        error("missing-field",
              std::string("a concurrency condition needs 'outcome:' (the container's outcome) and 'when:' (child: "
                          "outcome, ...); this one has no ") +
                  (has_outcome ? "'when'" : "'outcome'"),
              start);
      }
      out.push_back(std::move(c));
    });
    return out;
  }

  void layout(ContainerLayout& l) {
    mapping("layout", [&](std::string_view key, Place where) {
      if (key == "outcomes") {
        mapping("layout outcomes", [&](std::string_view outcome, Place) {
          if (auto p = position({"the position of outcome '", outcome, "'"}))
            l.outcomes.emplace_back(std::string(outcome), *p);
        });
      } else if (key == "notes") {
        sequence("notes", [&] {
          Note n;
          n.where = at(here());
          mapping("a note", [&](std::string_view k, Place w) {
            if (k == "text") {
              if (auto s = string("the note text")) n.text = std::move(*s);
            } else if (k == "position") {
              if (auto p = position("the note position")) n.position = *p;
            } else if (k == "size") {
              n.size = position("the note size");
            } else {
              unknown_key(k, w, "a note", {"text", "position", "size"});
            }
          });
          l.notes.push_back(std::move(n));
        });
      } else {
        unknown_key(key, where, "layout", {"outcomes", "notes"});
      }
    });
  }

  /// A state (or, with `for_root`, the root container). Reads every key, then checks which keys
  /// fit the kind of state the keys say it is.
  void state(State& s, unsigned place, int depth) {
    const Place start = here();
    s.where = at(start);
    s.container.where = s.where;
    if (depth > max_depth) {
      error("wrong-type", "containers are nested too deeply (more than 64 levels)", start);
      skip();
      return;
    }
    const bool root = place == for_root;
    std::array<std::pair<const StateKey*, Place>, state_keys.size()> present_keys{};
    std::size_t present_count = 0;
    int kinds = 0;
    bool has_container = false;
    mapping(root ? "the root container" : "a state", [&](std::string_view key, Place where) {
      const auto it =
          std::find_if(state_keys.begin(), state_keys.end(), [&](const StateKey& k) { return k.name == key; });
      if (it == state_keys.end()) {
        unknown_key(key, where, root ? "the root container" : "a state",
                    {"name", "implementation", "container", "behavior", "parameters", "transitions", "autonomy",
                     "remapping", "rate", "position", "outcomes", "input_keys", "output_keys", "userdata", "initial",
                     "states", "conditions", "layout"});
        return;
      }
      present_keys[present_count++] = {&*it, where};
      Container& c = s.container;
      switch (it->key) {
        case Key::name:
          if (auto v = string("the state name")) s.name = std::move(*v);
          break;
        case Key::implementation:
          ++kinds;
          s.kind = StateKind::implementation;
          if (auto v = string("the implementation")) s.implementation = std::move(*v);
          break;
        case Key::behavior:
          ++kinds;
          s.kind = StateKind::behavior;
          if (auto v = string("the embedded behavior's name")) s.implementation = std::move(*v);
          break;
        case Key::container:
          ++kinds;
          has_container = true;
          s.kind = StateKind::container;
          if (auto v = string("the container kind")) {
            if (auto k = parse_container_kind(*v)) {
              c.kind = *k;
            } else {
              error("bad-value",
                    "the container kind '" + *v + "' does not exist: use state_machine, concurrency or priority",
                    here());
            }
          }
          break;
        case Key::parameters: s.parameters = parameter_values(); break;
        case Key::outcomes: c.outcomes = names("outcomes"); break;
        case Key::input_keys: c.input_keys = names("input_keys"); break;
        case Key::output_keys: c.output_keys = names("output_keys"); break;
        case Key::userdata: c.userdata = userdata("userdata"); break;
        case Key::initial: {
          const Location w = at(here());
          if (auto v = string("the initial state")) c.initial = {std::move(*v), w};
          break;
        }
        case Key::states:
          c.states.reserve(src_.size());
          sequence("states", [&] {
            c.states.emplace_back();
            state(c.states.back(), for_child, depth + 1);
          });
          break;
        case Key::conditions: c.conditions = conditions(); break;
        case Key::layout: layout(c.layout); break;
        case Key::transitions:
          s.transitions =
              string_map<Transition>("transitions", [](std::string_view outcome, std::string target, Location w) {
                return Transition{std::string(outcome), std::move(target), w};
              });
          break;
        case Key::remapping:
          s.remapping = string_map<KeyRemap>("remapping", [](std::string_view own, std::string to, Location w) {
            return KeyRemap{std::string(own), std::move(to), w};
          });
          break;
        case Key::autonomy: s.autonomy = autonomy(); break;
        case Key::rate: s.rate_hz = number("rate"); break;
        case Key::position: s.position = position("position"); break;
      }
    });
    if (fatal()) return;
    if (root) {
      s.kind = StateKind::container;
      if (!has_container) {
        error("missing-field",
              "the root container does not say its kind: add 'container: state_machine' (or "
              "concurrency, priority)",
              start);
      }
    } else if (kinds != 1) {
      error("state-kind",
            (s.name.empty() ? std::string("a state") : "state '" + s.name + "'") +
                (kinds == 0 ? " says neither 'implementation:', 'container:' nor 'behavior:': give it exactly one"
                            : " has more than one of 'implementation:', 'container:' and 'behavior:': keep one"),
            start);
      return;
    }
    unsigned kind_bit = for_leaf;
    switch (s.kind) {
      case StateKind::implementation: kind_bit = for_leaf; break;
      case StateKind::behavior: kind_bit = for_behavior; break;
      case StateKind::container:
        kind_bit = s.container.kind == ContainerKind::concurrency ? for_concurrency : for_machine;
        break;
    }
    for (std::size_t i = 0; i < present_count; ++i) {
      const auto& [key, where] = present_keys[i];
      const bool allowed = (key->applies & kind_bit) != 0 && (!root || (key->applies & for_root) != 0);
      if (allowed) continue;
      const std::string name(key->name);
      if (root && (name == "outcomes" || name == "input_keys" || name == "output_keys" || name == "userdata")) {
        error("key-not-allowed",
              "the root container's " + name +
                  " are the behavior's: write them under 'interface:' (outcomes and keys) or the top-level "
                  "'userdata:'",
              where);
      } else {
        error("key-not-allowed", "'" + name + "' does not apply to " + what_kind(s, root), where);
      }
    }
  }

  static std::string what_kind(const State& s, bool root) {
    if (root) return "the root " + std::string(to_string(s.container.kind)) + " container";
    switch (s.kind) {
      case StateKind::implementation: return "a state of an implementation";
      case StateKind::behavior: return "an embedded behavior";
      case StateKind::container: return "a " + std::string(to_string(s.container.kind)) + " container";
    }
    return "a state";
  }

  Source& src_;
  std::string file_;
  Place document_place_{};
  std::deque<std::vector<std::string>> seen_;  // a deque: growing it keeps the outer lists in place
  std::size_t depth_ = 0;
  int format_ = current_format;
  std::size_t first_diagnostic_ = 0;
  std::optional<Diagnostic> future_;
};

}  // namespace tandem::model::detail
