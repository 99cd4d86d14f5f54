#include "tandem/model/json.hpp"

#include <cstdio>

#include "reader.hpp"

namespace tandem::model {

namespace {

using detail::Event;

Value names(const std::vector<Name>& list) {
  Value out = Value::array();
  for (const auto& n : list) out.push_back(n.text);
  return out;
}

Value position(const Position& p) {
  return Value::array({p.x, p.y});
}

Value userdata(const std::vector<UserdataEntry>& entries) {
  Value out = Value::object();
  for (const auto& e : entries) out[e.key] = e.value;
  return out;
}

void container_fields(Value& out, const Container& c, bool root) {
  if (!root) {
    if (!c.outcomes.empty()) out["outcomes"] = names(c.outcomes);
    if (!c.input_keys.empty()) out["input_keys"] = names(c.input_keys);
    if (!c.output_keys.empty()) out["output_keys"] = names(c.output_keys);
    if (!c.userdata.empty()) out["userdata"] = userdata(c.userdata);
  }
  if (!c.initial.text.empty()) out["initial"] = c.initial.text;
  if (!c.conditions.empty()) {
    Value conditions = Value::array();
    for (const auto& cond : c.conditions) {
      Value when = Value::object();
      for (const auto& w : cond.when) when[w.outcome] = w.target;
      conditions.push_back({{"outcome", cond.outcome}, {"when", when}});
    }
    out["conditions"] = conditions;
  }
  if (!c.layout.empty()) {
    Value layout = Value::object();
    if (!c.layout.outcomes.empty()) {
      for (const auto& [name, p] : c.layout.outcomes) layout["outcomes"][name] = position(p);
    }
    for (const auto& note : c.layout.notes) {
      Value n{{"text", note.text}, {"position", position(note.position)}};
      if (note.size) n["size"] = position(*note.size);
      layout["notes"].push_back(n);
    }
    out["layout"] = layout;
  }
  Value states = Value::array();
  for (const auto& s : c.states) {
    Value j{{"name", s.name}};
    switch (s.kind) {
      case StateKind::implementation: j["implementation"] = s.implementation; break;
      case StateKind::behavior: j["behavior"] = s.implementation; break;
      case StateKind::container: j["container"] = to_string(s.container.kind); break;
    }
    if (s.kind != StateKind::container && !s.parameters.empty()) {
      Value params = Value::object();
      for (const auto& p : s.parameters) {
        params[p.name] = p.is_reference() ? Value{{"$param", p.reference}} : p.literal;
      }
      j["parameters"] = params;
    }
    for (const auto& t : s.transitions) j["transitions"][t.outcome] = t.target;
    for (const auto& a : s.autonomy) j["autonomy"][a.outcome] = to_string(a.level);
    for (const auto& r : s.remapping) j["remapping"][r.key] = r.to;
    if (s.rate_hz && s.kind == StateKind::implementation) j["rate"] = *s.rate_hz;
    if (s.position) j["position"] = position(*s.position);
    if (s.kind == StateKind::container) container_fields(j, s.container, false);
    states.push_back(std::move(j));
  }
  out["states"] = std::move(states);
}

/// A JSON value as the reader's events (see reader.hpp for what a source provides): a walk with an
/// explicit stack, so that skipping a node costs nothing. Every member and item visited leaves a
/// step in a trail; a place is its index, turned into a JSON Pointer only for a message.
class JsonSource {
public:
  using Place = std::uint32_t;
  static constexpr bool unique_keys = true;
  static constexpr std::string_view reference_syntax = R"({"$param": NAME})";
  static constexpr std::string_view document_shape = R"(an object with "format": 1)";
  static constexpr std::string_view format_hint = R"("format": 1)";

  JsonSource(const Value& root, const std::string& source, std::vector<Diagnostic>& out) : source_(source), out_(out) {
    trail_.reserve(4096);
    trail_.push_back({no_parent, 0, nullptr});
    enter(root, 0);
  }

  bool next() {
    if (stack_.empty()) {
      type_ = Event::none;
      return false;
    }
    Frame& f = stack_.back();
    if (f.object) {
      if (f.at_value) {
        f.at_value = false;
        const Value& v = f.it.value();
        ++f.it;
        enter(v, key_place_);
        return true;
      }
      if (f.it == f.end) return leave(Event::mapping_end);
      key_place_ = step(f.place, 0, &f.it.key());
      f.at_value = true;
      type_ = Event::scalar;
      place_ = key_place_;
      key_ = &f.it.key();
      node_ = nullptr;
      reference_ = false;
      return true;
    }
    if (f.it == f.end) return leave(Event::sequence_end);
    const Value& v = *f.it;
    ++f.it;
    const Place p = step(f.place, f.index++, nullptr);
    enter(v, p);
    return true;
  }

  [[nodiscard]] static constexpr bool fatal() noexcept { return false; }
  [[nodiscard]] Event type() const noexcept { return type_; }
  [[nodiscard]] Place here() const noexcept { return place_; }
  /// JSON has no lines worth naming: its places are JSON Pointers, in the diagnostics.
  [[nodiscard]] static Location location(Place) noexcept { return {}; }

  [[nodiscard]] std::string_view text() const {
    if (key_) return *key_;
    if (node_->is_string()) return node_->get_ref<const std::string&>();
    printed_ = node_->dump();
    return printed_;
  }
  /// A string, or null as "": no other JSON scalar is text.
  [[nodiscard]] std::optional<std::string_view> string() const {
    if (key_) return std::string_view(*key_);
    if (node_->is_string()) return std::string_view(node_->get_ref<const std::string&>());
    if (node_->is_null()) return std::string_view{};
    return std::nullopt;
  }
  [[nodiscard]] Value value() const { return key_ ? Value(*key_) : *node_; }
  [[nodiscard]] bool reference() const noexcept { return reference_; }

  void skip() {
    if (type_ == Event::mapping) {
      leave(Event::mapping_end);
    } else if (type_ == Event::sequence) {
      leave(Event::sequence_end);
    }
  }

  [[nodiscard]] static const char* shape(Event e) noexcept {
    switch (e) {
      case Event::mapping: return "an object";
      case Event::sequence: return "an array";
      case Event::scalar: return "a string";
      default: return "nothing";
    }
  }
  /// The current node, for messages: "an array", "the number 3", "the string \"fast\"".
  [[nodiscard]] std::string found() const {
    if (type_ != Event::scalar) return shape(type_);
    if (reference_) return "a parameter reference";
    if (key_ || node_->is_string()) return "the string " + Value(detail::clip(text(), 40)).dump();
    if (node_->is_number()) return "the number " + node_->dump();
    if (node_->is_binary()) return "binary data";
    return node_->dump();  // true, false, null
  }

  [[nodiscard]] Diagnostic diagnostic(std::string code, std::string message, Place where) const {
    return {Severity::error, std::move(code), std::move(message), {}, source_, {}, pointer(where)};
  }
  [[nodiscard]] std::vector<Diagnostic>& diagnostics() noexcept { return out_; }
  static void end() noexcept {}

private:
  static constexpr Place no_parent = ~Place{0};

  /// One member (`key`) or item (`index`) of the node at `parent`.
  struct Step {
    Place parent;
    std::uint32_t index;
    const std::string* key;
  };
  struct Frame {
    Value::const_iterator it, end;
    Place place;
    std::uint32_t index = 0;
    bool object = false;
    bool at_value = false;
  };

  Place step(Place parent, std::uint32_t index, const std::string* key) {
    trail_.push_back({parent, index, key});
    return static_cast<Place>(trail_.size() - 1);
  }

  void enter(const Value& v, Place place) {
    place_ = place;
    key_ = nullptr;
    node_ = &v;
    reference_ = false;
    if (v.is_object()) {
      // {"$param": NAME} is the JSON form of YAML's `!param NAME`.
      if (v.size() == 1) {
        const auto it = v.find("$param");
        if (it != v.end() && it->is_string()) {
          type_ = Event::scalar;
          node_ = &*it;
          reference_ = true;
          return;
        }
      }
      type_ = Event::mapping;
      stack_.push_back({v.cbegin(), v.cend(), place, 0, true, false});
    } else if (v.is_array()) {
      type_ = Event::sequence;
      stack_.push_back({v.cbegin(), v.cend(), place, 0, false, false});
    } else {
      type_ = Event::scalar;
    }
  }

  bool leave(Event end) {
    place_ = stack_.back().place;
    stack_.pop_back();
    type_ = end;
    key_ = nullptr;
    reference_ = false;
    return true;
  }

  /// RFC 6901: "/root/states/3/name", with '~' and '/' in keys escaped as ~0 and ~1.
  [[nodiscard]] std::string pointer(Place p) const {
    std::vector<const Step*> steps;
    for (; p != no_parent && trail_[p].parent != no_parent; p = trail_[p].parent) steps.push_back(&trail_[p]);
    std::string out;
    for (auto it = steps.rbegin(); it != steps.rend(); ++it) {
      out += '/';
      if (!(*it)->key) {
        out += std::to_string((*it)->index);
        continue;
      }
      for (const char c : *(*it)->key) {
        if (c == '~') {
          out += "~0";
        } else if (c == '/') {
          out += "~1";
        } else {
          out += c;
        }
      }
    }
    return out;
  }

  const std::string& source_;
  std::vector<Diagnostic>& out_;
  std::vector<Step> trail_;
  std::vector<Frame> stack_;
  Event type_ = Event::none;
  Place place_ = 0;
  Place key_place_ = 0;
  const std::string* key_ = nullptr;
  const Value* node_ = nullptr;
  bool reference_ = false;
  mutable std::string printed_;
};

std::uint64_t fnv1a64(std::string_view text) noexcept {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : text) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

Value to_json(const Document& d) {
  Value out{{"format", d.format}, {"name", d.name}, {"description", d.description}, {"author", d.author}};
  if (!d.date.empty()) out["date"] = d.date;
  if (!d.tags.empty()) out["tags"] = d.tags;
  for (const auto& p : d.parameters) {
    Value j{{"name", p.name}, {"type", to_string(p.type)}};
    if (!p.label.empty()) j["label"] = p.label;
    if (!p.hint.empty()) j["hint"] = p.hint;
    if (p.default_value) j["default"] = *p.default_value;
    if (p.min) j["min"] = *p.min;
    if (p.max) j["max"] = *p.max;
    if (!p.options.empty()) j["options"] = p.options;
    out["parameters"].push_back(std::move(j));
  }
  Value interface {
    { "outcomes", names(d.interface.outcomes) }
  };
  if (!d.interface.input_keys.empty()) interface["input_keys"] = names(d.interface.input_keys);
  if (!d.interface.output_keys.empty()) interface["output_keys"] = names(d.interface.output_keys);
  out["interface"] = std::move(interface);
  if (!d.userdata.empty()) out["userdata"] = userdata(d.userdata);
  Value root{{"container", to_string(d.root.kind)}};
  container_fields(root, d.root, true);
  out["root"] = std::move(root);
  return out;
}

ParseResult document_from_json(const Value& json, std::string source) {
  ParseResult result;
  JsonSource events(json, source, result.diagnostics);
  detail::Reader<JsonSource>(events, source).read(result.document);
  return result;
}

std::string document_hash(const Document& document) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(fnv1a64(to_json(document).dump())));
  return buf;
}

std::uint32_t behavior_id_of(const std::string& hash) noexcept {
  const std::uint64_t h = fnv1a64(hash);
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

}  // namespace tandem::model
