#include "tandem/model/json.hpp"

#include <algorithm>
#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <utility>

#include "reader.hpp"

namespace tandem::model {

namespace {

using detail::Event;

/// The JSON form, written field by field in the order of its objects' keys (sorted): the one
/// description of the layout, for two writers. ValueWriter builds the Value (to_json); HashWriter
/// streams the bytes of that Value's dump() into the hash without building it (document_hash).
template <typename Out>
class Emitter {
public:
  explicit Emitter(Out& out) : o_(out) {}

  void document(const Document& d) {
    o_.begin_object();
    field("author", d.author);
    if (!d.date.empty()) field("date", d.date);
    field("description", d.description);
    o_.key("format");
    o_.integer(d.format);
    o_.key("interface");
    o_.begin_object();
    if (!d.interface.input_keys.empty()) names("input_keys", d.interface.input_keys);
    names("outcomes", d.interface.outcomes);
    if (!d.interface.output_keys.empty()) names("output_keys", d.interface.output_keys);
    o_.end_object();
    field("name", d.name);
    if (!d.parameters.empty()) {
      o_.key("parameters");
      o_.begin_array();
      for (const auto& p : d.parameters) parameter(p);
      o_.end_array();
    }
    o_.key("root");
    root(d.root);
    if (!d.tags.empty()) {
      o_.key("tags");
      o_.begin_array();
      for (const auto& t : d.tags) o_.string(t);
      o_.end_array();
    }
    if (!d.userdata.empty()) userdata(d.userdata);
    o_.end_object();
  }

private:
  void field(std::string_view key, std::string_view text) {
    o_.key(key);
    o_.string(text);
  }

  void names(std::string_view key, const std::vector<Name>& list) {
    o_.key(key);
    o_.begin_array();
    for (const auto& n : list) o_.string(n.text);
    o_.end_array();
  }

  void position(std::string_view key, const Position& p) {
    o_.key(key);
    o_.begin_array();
    o_.number(p.x);
    o_.number(p.y);
    o_.end_array();
  }

  /// A map written as a list in the model: its entries by key, the last of equal keys winning
  /// (as assigning them one after the other to a JSON object does).
  template <typename T, typename Key, typename Write>
  void map(std::string_view key, const std::vector<T>& items, Key key_of, Write write) {
    o_.key(key);
    o_.begin_object();
    const auto sorted = std::adjacent_find(items.begin(), items.end(), [&](const T& a, const T& b) {
                          return !(std::string_view(key_of(a)) < std::string_view(key_of(b)));
                        }) == items.end();
    if (sorted) {  // the usual case: nothing to sort
      for (const auto& item : items) {
        o_.key(key_of(item));
        write(item);
      }
    } else {
      std::vector<const T*> order;
      order.reserve(items.size());
      for (const auto& item : items) order.push_back(&item);
      std::stable_sort(order.begin(), order.end(), [&](const T* a, const T* b) {
        return std::string_view(key_of(*a)) < std::string_view(key_of(*b));
      });
      for (std::size_t i = 0; i < order.size(); ++i) {
        if (i + 1 < order.size() && std::string_view(key_of(*order[i])) == std::string_view(key_of(*order[i + 1]))) {
          continue;
        }
        o_.key(key_of(*order[i]));
        write(*order[i]);
      }
    }
    o_.end_object();
  }

  void userdata(const std::vector<UserdataEntry>& entries) {
    map(
        "userdata", entries, [](const UserdataEntry& e) -> const std::string& { return e.key; },
        [&](const UserdataEntry& e) { o_.value(e.value); });
  }

  void parameter(const BehaviorParameter& p) {
    o_.begin_object();
    if (p.default_value) {
      o_.key("default");
      o_.value(*p.default_value);
    }
    if (!p.hint.empty()) field("hint", p.hint);
    if (!p.label.empty()) field("label", p.label);
    if (p.max) {
      o_.key("max");
      o_.number(*p.max);
    }
    if (p.min) {
      o_.key("min");
      o_.number(*p.min);
    }
    field("name", p.name);
    if (!p.options.empty()) {
      o_.key("options");
      o_.begin_array();
      for (const auto& option : p.options) o_.string(option);
      o_.end_array();
    }
    field("type", to_string(p.type));
    o_.end_object();
  }

  // A state's keys and its container's interleave in sorted order: each is written in its place.

  void root(const Container& c) {
    o_.begin_object();
    conditions(c);
    field("container", to_string(c.kind));
    if (!c.initial.text.empty()) field("initial", c.initial.text);
    layout(c.layout);
    states(c);
    o_.end_object();
  }

  void state(const State& s) {
    const bool nested = s.kind == StateKind::container;
    const Container& c = s.container;
    o_.begin_object();
    if (!s.autonomy.empty()) {
      map(
          "autonomy", s.autonomy, [](const AutonomyGuard& a) -> const std::string& { return a.outcome; },
          [&](const AutonomyGuard& a) { o_.string(to_string(a.level)); });
    }
    if (s.kind == StateKind::behavior) field("behavior", s.implementation);
    if (nested) {
      conditions(c);
      field("container", to_string(c.kind));
    }
    if (s.kind == StateKind::implementation) field("implementation", s.implementation);
    if (nested) {
      if (!c.initial.text.empty()) field("initial", c.initial.text);
      if (!c.input_keys.empty()) names("input_keys", c.input_keys);
      layout(c.layout);
    }
    field("name", s.name);
    if (nested) {
      if (!c.outcomes.empty()) names("outcomes", c.outcomes);
      if (!c.output_keys.empty()) names("output_keys", c.output_keys);
    } else if (!s.parameters.empty()) {
      map(
          "parameters", s.parameters, [](const ParameterValue& p) -> const std::string& { return p.name; },
          [&](const ParameterValue& p) {
            if (!p.is_reference()) return o_.value(p.literal);
            o_.begin_object();
            field("$param", p.reference);
            o_.end_object();
          });
    }
    if (s.position) position("position", *s.position);
    if (s.rate_hz && s.kind == StateKind::implementation) {
      o_.key("rate");
      o_.number(*s.rate_hz);
    }
    if (!s.remapping.empty()) {
      map(
          "remapping", s.remapping, [](const KeyRemap& r) -> const std::string& { return r.key; },
          [&](const KeyRemap& r) { o_.string(r.to); });
    }
    if (nested) states(c);
    if (!s.transitions.empty()) {
      map(
          "transitions", s.transitions, [](const Transition& t) -> const std::string& { return t.outcome; },
          [&](const Transition& t) { o_.string(t.target); });
    }
    if (nested && !c.userdata.empty()) userdata(c.userdata);
    o_.end_object();
  }

  void conditions(const Container& c) {
    if (c.conditions.empty()) return;
    o_.key("conditions");
    o_.begin_array();
    for (const auto& cond : c.conditions) {
      o_.begin_object();
      field("outcome", cond.outcome);
      map(
          "when", cond.when, [](const Transition& t) -> const std::string& { return t.outcome; },
          [&](const Transition& t) { o_.string(t.target); });
      o_.end_object();
    }
    o_.end_array();
  }

  void layout(const ContainerLayout& l) {
    if (l.empty()) return;
    o_.key("layout");
    o_.begin_object();
    if (!l.notes.empty()) {
      o_.key("notes");
      o_.begin_array();
      for (const auto& note : l.notes) {
        o_.begin_object();
        position("position", note.position);
        if (note.size) position("size", *note.size);
        field("text", note.text);
        o_.end_object();
      }
      o_.end_array();
    }
    if (!l.outcomes.empty()) {
      using Entry = std::pair<std::string, Position>;
      map(
          "outcomes", l.outcomes, [](const Entry& e) -> const std::string& { return e.first; },
          [&](const Entry& e) {
            o_.begin_array();
            o_.number(e.second.x);
            o_.number(e.second.y);
            o_.end_array();
          });
    }
    o_.end_object();
  }

  void states(const Container& c) {
    o_.key("states");
    o_.begin_array();
    for (const auto& s : c.states) state(s);
    o_.end_array();
  }

  Out& o_;
};

/// A JSON value as the reader's events (see reader.hpp for what a source provides): a walk with an
/// explicit stack, so that skipping a node costs nothing. Every member and item visited leaves a
/// step in a trail; a place is its index, turned into a JSON Pointer only for a message.
class JsonSource {
public:
  using Place = std::uint32_t;
  static constexpr bool unique_keys = true;
  static constexpr bool stable_text = true;  // keys and strings live in the Value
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

  [[nodiscard]] std::size_t size() const noexcept {
    return type_ == Event::mapping || type_ == Event::sequence ? node_->size() : 0;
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

std::uint64_t fnv1a64(std::string_view text, std::uint64_t h = 14695981039346656037ull) noexcept {
  for (const char c : text) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  return h;
}

/// Builds the Value; keys arrive sorted, so each goes at the end of its object.
class ValueWriter {
public:
  Value result;

  void begin_object() { open(Value::object()); }
  void begin_array() { open(Value::array()); }
  void end_object() { stack_.pop_back(); }
  void end_array() { stack_.pop_back(); }
  void key(std::string_view k) {
    auto& object = stack_.back()->get_ref<Value::object_t&>();
    pending_ = &object.emplace_hint(object.end(), std::string(k), nullptr)->second;
  }
  void string(std::string_view text) { slot() = std::string(text); }
  void number(double x) { slot() = x; }
  void integer(std::int64_t x) { slot() = x; }
  void value(const Value& v) { slot() = v; }

private:
  void open(Value v) {
    Value& s = slot();
    s = std::move(v);
    stack_.push_back(&s);
  }
  /// Where the next value goes: the root, after a key, or at the end of the open array.
  Value& slot() {
    if (stack_.empty()) return result;
    if (Value* top = stack_.back(); top->is_array()) return top->get_ref<Value::array_t&>().emplace_back();
    return *std::exchange(pending_, nullptr);
  }

  std::vector<Value*> stack_;  // the open objects and arrays: their places never move
  Value* pending_ = nullptr;
};

/// Feeds the bytes of the compact dump() of the JSON into FNV-1a 64, building nothing.
class HashWriter {
public:
  std::uint64_t hash = 14695981039346656037ull;

  void begin_object() { open('{'); }
  void begin_array() { open('['); }
  void end_object() { close('}'); }
  void end_array() { close(']'); }
  void key(std::string_view k) {
    separate();
    quoted(k);
    put(':');
    after_key_ = true;
  }
  void string(std::string_view text) {
    separate();
    quoted(text);
  }
  /// As dump() writes numbers: the shortest form that reads back (nlohmann's own), null when not finite.
  void number(double x) {
    separate();
    if (!std::isfinite(x)) return bytes("null");
    std::array<char, 64> buf{};
    bytes({buf.data(),
           static_cast<std::size_t>(nlohmann::detail::to_chars(buf.data(), buf.data() + buf.size(), x) - buf.data())});
  }
  void integer(std::int64_t x) {
    separate();
    std::array<char, 24> buf{};
    bytes(
        {buf.data(), static_cast<std::size_t>(std::to_chars(buf.data(), buf.data() + buf.size(), x).ptr - buf.data())});
  }
  void value(const Value& v) {
    switch (v.type()) {
      case Value::value_t::string: separate(); return quoted(v.get_ref<const std::string&>());
      case Value::value_t::number_float: return number(v.get<double>());
      case Value::value_t::number_integer: return integer(v.get<std::int64_t>());
      default: separate(); hash = fnv1a64(v.dump(), hash);
    }
  }

private:
  void bytes(std::string_view text) { hash = fnv1a64(text, hash); }
  void put(char c) { hash = fnv1a64(std::string_view(&c, 1), hash); }
  void separate() {
    if (after_key_) {
      after_key_ = false;
    } else if (!first_.empty()) {
      if (!first_.back()) put(',');
      first_.back() = false;
    }
  }
  void open(char c) {
    separate();
    put(c);
    first_.push_back(true);
  }
  void close(char c) {
    first_.pop_back();
    put(c);
  }
  /// As dump() writes a string: printable ASCII as it is; the rest (escapes, UTF-8) by dump() itself.
  void quoted(std::string_view text) {
    const bool plain = std::all_of(text.begin(), text.end(), [](char c) {
      return static_cast<unsigned char>(c) >= 0x20 && static_cast<unsigned char>(c) < 0x80 && c != '"' && c != '\\';
    });
    if (!plain) {
      hash = fnv1a64(Value(std::string(text)).dump(), hash);
      return;
    }
    put('"');
    hash = fnv1a64(text, hash);
    put('"');
  }

  std::vector<bool> first_;  // per open object or array: nothing written in it yet
  bool after_key_ = false;
};

/// Compares a Value with what ValueWriter would build, as the emitter goes, building nothing.
class Matcher {
public:
  explicit Matcher(const Value& json) : root_(&json) {}
  [[nodiscard]] bool same() const noexcept { return same_; }

  void begin_object() { open(Value::value_t::object); }
  void begin_array() { open(Value::value_t::array); }
  void end_object() { close(); }
  void end_array() { close(); }
  void key(std::string_view k) {
    if (!same_) return;
    Open& top = stack_.back();
    if (top.it == top.end || top.it.key() != k) return fail();
    pending_ = &top.it.value();
    ++top.it;
  }
  void string(std::string_view text) {
    if (const Value* v = next(); v && !(v->is_string() && v->get_ref<const std::string&>() == text)) fail();
  }
  void number(double x) { value(Value(x)); }
  void integer(std::int64_t x) { value(Value(x)); }
  void value(const Value& x) {
    if (const Value* v = next(); v && *v != x) fail();
  }

private:
  struct Open {
    Value::const_iterator it, end;
  };
  void fail() noexcept { same_ = false; }
  /// The value the next one written is compared with; nullptr once they differ.
  const Value* next() {
    if (!same_) return nullptr;
    if (stack_.empty()) return std::exchange(root_, nullptr);
    Open& top = stack_.back();
    if (!pending_) {  // in an array
      if (top.it == top.end) {
        fail();
        return nullptr;
      }
      return &*top.it++;
    }
    return std::exchange(pending_, nullptr);
  }
  void open(Value::value_t type) {
    const Value* v = next();
    if (!v) return;
    if (v->type() != type) return fail();
    stack_.push_back({v->cbegin(), v->cend()});
  }
  void close() {
    if (!same_) return;
    if (stack_.back().it != stack_.back().end) return fail();  // more than the document has
    stack_.pop_back();
  }

  const Value* root_;
  const Value* pending_ = nullptr;
  std::vector<Open> stack_;
  bool same_ = true;
};

}  // namespace

Value to_json(const Document& d) {
  ValueWriter out;
  Emitter(out).document(d);
  return std::move(out.result);
}

bool is_json_of(const Value& json, const Document& document) {
  Matcher match(json);
  Emitter(match).document(document);
  return match.same();
}

ParseResult document_from_json(const Value& json, std::string source) {
  ParseResult result;
  JsonSource events(json, source, result.diagnostics);
  detail::Reader<JsonSource>(events, source).read(result.document);
  return result;
}

std::string document_hash(const Document& document) {
  char buf[17];
  HashWriter out;
  Emitter(out).document(document);
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(out.hash));
  return buf;
}

std::uint32_t behavior_id_of(const std::string& hash) noexcept {
  const std::uint64_t h = fnv1a64(hash);
  return static_cast<std::uint32_t>(h ^ (h >> 32));
}

}  // namespace tandem::model
