#include "tandem/model/json.hpp"

#include <cstdio>

namespace tandem::model {

namespace {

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

/// JSON is YAML's flow syntax; the one thing JSON cannot say is a tag, so {"$param": NAME} is
/// written back as `!param NAME`. One element per line keeps the diagnostics' lines meaningful.
void emit(std::string& out, const Value& v, int depth) {
  const auto newline = [&](int d) {
    out += '\n';
    out.append(static_cast<std::size_t>(2 * d), ' ');
  };
  if (v.is_object()) {
    if (v.size() == 1 && v.contains("$param") && v["$param"].is_string()) {
      out += "!param ";
      out += v["$param"].dump();
      return;
    }
    if (v.empty()) {
      out += "{}";
      return;
    }
    out += '{';
    bool first = true;
    for (const auto& [k, x] : v.items()) {
      if (!first) out += ',';
      first = false;
      newline(depth + 1);
      out += Value(k).dump();
      out += ": ";
      emit(out, x, depth + 1);
    }
    newline(depth);
    out += '}';
  } else if (v.is_array()) {
    if (v.empty()) {
      out += "[]";
      return;
    }
    out += '[';
    bool first = true;
    for (const auto& x : v) {
      if (!first) out += ',';
      first = false;
      newline(depth + 1);
      emit(out, x, depth + 1);
    }
    newline(depth);
    out += ']';
  } else {
    out += v.dump();
  }
}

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
  std::string text;
  emit(text, json, 0);
  text += '\n';
  return parse_document(text, std::move(source));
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
