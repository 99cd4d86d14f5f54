// Document -> C++ source. The code calls the builder API with exactly the arguments
// src/model/build.cpp passes for the same document, in the same order (each container built where
// it is added), so the compiled behavior is the interpreted one: same tree, same events.

#include <array>
#include <charconv>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <set>

#include "tandem/codegen/generate.hpp"
#include "tandem/core/error.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::codegen {

namespace {

using model::Container;
using model::ContainerKind;
using model::Document;
using model::State;
using model::StateKind;

constexpr std::size_t width = 120;
constexpr std::string_view delimiter = "tandem-model";

// ---- literals ----

void append_octal(std::string& out, unsigned char c) {
  out += '\\';
  out += static_cast<char>('0' + ((c >> 6) & 7));
  out += static_cast<char>('0' + ((c >> 3) & 7));
  out += static_cast<char>('0' + (c & 7));
}

/// A C++ string literal with exactly the bytes of `text` (UTF-8 passes through as it is).
std::string string_literal(std::string_view text) {
  std::string out = "\"";
  char previous = 0;
  for (const char ch : text) {
    const auto c = static_cast<unsigned char>(ch);
    if (ch == '?' && previous == '?') {
      out += "\\?";  // "??=" would read as a trigraph (and warn): no two '?' in a row
      continue;
    }
    previous = ch;
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          append_octal(out, c);  // three digits: never swallows a following digit
        } else {
          out += ch;
        }
    }
  }
  out += '"';
  if (text.find('\0') != std::string_view::npos) {
    return "std::string(" + out + ", " + std::to_string(text.size()) + ")";  // a C string would stop at the NUL
  }
  return out;
}

std::string double_literal(double v) {
  if (std::isnan(v)) return "std::numeric_limits<double>::quiet_NaN()";
  if (std::isinf(v))
    return v < 0 ? "-std::numeric_limits<double>::infinity()" : "std::numeric_limits<double>::infinity()";
  std::array<char, 64> buf{};
  const auto [end, ec] = std::to_chars(buf.data(), buf.data() + buf.size(), v);
  std::string out(buf.data(), end);
  if (out.find_first_of(".e") == std::string::npos) out += ".0";  // stays a double
  return out;
}

/// A C++ expression that gives a Value equal to `v`, of the same JSON type (integer, unsigned,
/// float), so that the compiled tree holds exactly what the document's reader produces.
std::string value_literal(const Value& v) {
  switch (v.type()) {
    case Value::value_t::null: return "nullptr";
    case Value::value_t::boolean: return v.get<bool>() ? "true" : "false";
    case Value::value_t::number_integer: {
      const auto i = v.get<std::int64_t>();
      if (i == std::numeric_limits<std::int64_t>::min()) return "std::numeric_limits<std::int64_t>::min()";
      return std::to_string(i);  // an int or a long: a signed integer either way
    }
    case Value::value_t::number_unsigned: return "std::uint64_t{" + std::to_string(v.get<std::uint64_t>()) + "u}";
    case Value::value_t::number_float: return double_literal(v.get<double>());
    case Value::value_t::string: return string_literal(v.get_ref<const std::string&>());
    case Value::value_t::array: {
      if (v.empty()) return "Value::array()";
      std::string out = "Value::array({";
      bool first = true;
      for (const auto& item : v) {
        out += first ? "" : ", ";
        first = false;
        out += value_literal(item);
      }
      return out + "})";
    }
    case Value::value_t::object: {
      if (v.empty()) return "Value::object()";
      std::string out = "Value::object({";
      bool first = true;
      for (const auto& [key, item] : v.items()) {
        out += first ? "{" : ", {";
        first = false;
        out += string_literal(key) + ", " + value_literal(item) + "}";
      }
      return out + "})";
    }
    case Value::value_t::binary:
    case Value::value_t::discarded: break;
  }
  throw LogicError(std::string("a value of type ") + type_name(v) + " has no C++ literal: documents hold JSON values");
}

/// Text for a one-line comment: control characters become spaces, so nothing ends the comment early
/// or continues it onto the next line.
std::string comment_text(std::string_view text) {
  std::string out;
  for (const char ch : text) out += static_cast<unsigned char>(ch) < 0x20 || ch == 0x7f ? ' ' : ch;
  while (!out.empty() && (out.back() == '\\' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string autonomy_literal(Autonomy a) {
  switch (a) {
    case Autonomy::off: return "Autonomy::off";
    case Autonomy::low: return "Autonomy::low";
    case Autonomy::high: return "Autonomy::high";
    case Autonomy::full: return "Autonomy::full";
  }
  return "Autonomy::off";
}

// ---- layout ----

/// One argument of a call: flat text, or a braced list that may be broken one item per line.
struct Arg {
  std::string open;
  std::vector<std::string> items;
  std::string close;

  static Arg plain(std::string text) { return {std::move(text), {}, {}}; }
  [[nodiscard]] std::string flat() const {
    std::string out = open;
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ", " : "") + items[i];
    return out + close;
  }
  /// At column `column`; items after the first line up under the first.
  [[nodiscard]] std::string render(std::size_t column, std::size_t tail) const {
    std::string f = flat();
    if (items.size() < 2 || column + f.size() + tail <= width) return f;
    std::string out = open;
    const std::string pad(column + open.size(), ' ');
    for (std::size_t i = 0; i < items.size(); ++i) out += (i ? ",\n" + pad : "") + items[i];
    return out + close;
  }
};

/// `head(args...)` on one line when it fits, else the first two arguments on the first line and
/// each further one on its own line, aligned after the parenthesis.
std::string call(const std::string& indent, const std::string& head, const std::vector<Arg>& args) {
  std::string line = indent + head + "(";
  for (std::size_t i = 0; i < args.size(); ++i) line += (i ? ", " : "") + args[i].flat();
  line += ")";
  if (line.size() <= width) return line;
  const std::size_t column = indent.size() + head.size() + 1;
  const std::string pad(column, ' ');
  std::string out = indent + head + "(";
  const std::size_t first = std::min<std::size_t>(2, args.size());
  for (std::size_t i = 0; i < first; ++i) out += (i ? ", " : "") + args[i].flat();
  for (std::size_t i = first; i < args.size(); ++i) {
    out += ",\n" + pad + args[i].render(column, i + 1 == args.size() ? 1 : 2);
  }
  return out + ")";
}

Arg string_list(const std::vector<model::Name>& names) {
  Arg a{"{", {}, "}"};
  for (const auto& n : names) a.items.push_back(string_literal(n.text));
  return a;
}

template <typename Pairs, typename First, typename Second>
std::string pairs(const Pairs& items, First first, Second second) {
  std::string out = "{";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += (i ? ", {" : "{") + first(items[i]) + ", " + second(items[i]) + "}";
  }
  return out + "}";
}

// ---- the generator ----

class Generator {
public:
  Generator(const Document& d, const std::vector<ManualSection>& manual) : d_(d) {
    for (const auto& s : manual) {
      const auto& names = manual_section_names();
      if (std::find(names.begin(), names.end(), s.name) == names.end()) {
        std::string known;
        for (const auto& n : names) known += (known.empty() ? "" : ", ") + n;
        throw LogicError("there is no manual section '" + s.name + "' in a generated file (the sections: " + known +
                         "): move its code into one of those");
      }
      manual_[s.name] = s.text;
    }
  }

  std::string source() {
    const std::string yaml = model::write_document(d_);
    if (yaml.find(")" + std::string(delimiter) + "\"") != std::string::npos) {
      throw LogicError("the document holds the text ')" + std::string(delimiter) +
                       "\"', which ends the raw string it is embedded in: change that text");
    }
    const std::string hash = model::document_hash(d_);
    const std::string id = identifier_of(d_.name);
    const std::string root_body = chain(d_.root, root_interface(), "/", "  ");

    std::string out;
    out += "// Generated by tandem codegen from the model of behavior \"" + comment_text(d_.name) +
           "\" (model version " + hash + ",\n";
    out += "// generator " + std::to_string(generator_version) +
           "): the behavior built with Tandem's builder API, compiled into a behavior plugin.\n";
    out +=
        "//\n"
        "// The model is the source: change the behavior in the editor or in its document, then run\n"
        "// `tandem codegen` again. The code between a `// [manual NAME]` line and its `// [/manual NAME]`\n"
        "// line is yours and is kept byte for byte when this file is regenerated; everything else is\n"
        "// rewritten, and `tandem codegen` refuses to overwrite a file whose generated part was edited.\n"
        "// The model is embedded at the end, so that the station and the editor can open this behavior\n"
        "// as a model again. See docs/codegen.md.\n"
        "// clang-format off\n"
        "\n"
        "#include <tandem/codegen/behavior_plugin.hpp>\n"
        "\n";
    section(out, "", "includes", "Your #include lines.");
    out += "\nnamespace " + id + "_behavior {\n\nusing namespace tandem;\n\n";
    section(out, "", "helpers", "Functions and state classes of this behavior; register its state classes below.");
    out +=
        "\n"
        "/// Registers the state classes of the manual sections: the model uses them by name like the\n"
        "/// states of the library, and the editor lists them once the plugin is loaded.\n"
        "void register_states(StateRegistry& states) {\n";
    section(out, "  ", "states", "For example: states.add<MyState>(\"MyState\");");
    out += "  static_cast<void>(states);\n}\n";
    for (const auto& f : functions_) out += "\n" + f;
    out += "\n/// The behavior: its root " + kind_words(d_.root.kind) +
           ". `ctx` gives the state library, the values of\n"
           "/// the behavior's parameters and the behaviors it embeds.\n"
           "std::unique_ptr<Container> build(const codegen::Build& ctx) {\n";
    section(out, "  ", "creation", "Code run each time the behavior is created, before its states are built.");
    out += root_body;
    out += "}\n\n";
    out +=
        "// [model] The document this file was generated from, in canonical YAML. Generated: change the\n"
        "// model, not this text.\n";
    out += "constexpr char model[] = R\"" + std::string(delimiter) + "(\n" + yaml + ")" + std::string(delimiter) +
           "\";\n// [/model]\n\n";
    out += "TANDEM_COMPILED_BEHAVIOR(" + string_literal(d_.name) + ", model, \"" + hash +
           "\", build, register_states);\n\n";
    out += "}  // namespace " + id + "_behavior\n";
    return out;
  }

private:
  struct Interface {
    const std::vector<model::Name>* outcomes;
    const std::vector<model::Name>* input_keys;
    const std::vector<model::Name>* output_keys;
    const std::vector<model::UserdataEntry>* userdata;
  };

  Interface root_interface() const {
    return {&d_.interface.outcomes, &d_.interface.input_keys, &d_.interface.output_keys, &d_.userdata};
  }
  static Interface interface_of(const Container& c) {
    return {&c.outcomes, &c.input_keys, &c.output_keys, &c.userdata};
  }

  static std::string kind_words(ContainerKind k) {
    switch (k) {
      case ContainerKind::state_machine: return "state machine";
      case ContainerKind::concurrency: return "concurrency container";
      case ContainerKind::priority: return "priority container";
    }
    return "container";
  }

  void section(std::string& out, const std::string& indent, const std::string& name, const std::string& purpose) {
    out += indent + "// [manual " + name + "] " + purpose + "\n";
    out += manual_[name];
    out += indent + "// [/manual " + name + "]\n";
  }

  /// The name of the function that builds the container at `path`, unique in the file.
  std::string function_name(const std::string& path) {
    std::string base = "build";
    for (const char c : path) base += c == '/' ? '_' : c;
    std::string name = base;
    for (int n = 2; !names_.insert(name).second; ++n) name = base + "_" + std::to_string(n);
    return name;
  }

  /// `return XBuilder()...build();` for container `c`, indented by `indent`. Nested containers get
  /// their functions first (added to functions_), so that they are defined before they are used.
  std::string chain(const Container& c, const Interface& itf, const std::string& path, const std::string& indent) {
    const std::string cont = indent + "    ";
    std::vector<std::string> lines;
    const bool concurrency = c.kind == ContainerKind::concurrency;
    lines.push_back(indent + "return " + (concurrency ? "ConcurrencyBuilder()" : "StateMachineBuilder()"));
    if (c.kind == ContainerKind::priority) lines.push_back(cont + ".priority()");
    if (!itf.outcomes->empty()) lines.push_back(call(cont, ".outcomes", {string_list(*itf.outcomes)}));
    if (!itf.input_keys->empty()) lines.push_back(call(cont, ".input_keys", {string_list(*itf.input_keys)}));
    if (!itf.output_keys->empty()) lines.push_back(call(cont, ".output_keys", {string_list(*itf.output_keys)}));
    for (const auto& e : *itf.userdata) {
      lines.push_back(call(cont, ".userdata", {Arg::plain(string_literal(e.key)), Arg::plain(value_literal(e.value))}));
    }
    if (!concurrency && !c.initial.text.empty()) {
      lines.push_back(call(cont, ".initial", {Arg::plain(string_literal(c.initial.text))}));
    }
    for (const auto& s : c.states) lines.push_back(add(s, model::child_path(path, s.name), cont));
    if (concurrency) {
      for (const auto& cond : c.conditions) {
        const std::string when = pairs(
            cond.when, [](const model::Transition& t) { return string_literal(t.outcome); },
            [](const model::Transition& t) { return string_literal(t.target); });
        lines.push_back(call(cont, ".condition", {Arg::plain(string_literal(cond.outcome)), Arg::plain(when)}));
      }
    }
    lines.push_back(cont + ".build();");
    std::string out;
    for (const auto& l : lines) out += l + "\n";
    return out;
  }

  std::string add(const State& s, const std::string& path, const std::string& cont) {
    std::vector<Arg> args{Arg::plain(string_literal(s.name))};
    const Arg options = options_of(s);
    switch (s.kind) {
      case StateKind::implementation: {
        args.push_back(Arg::plain("ctx.state(" + string_literal(s.implementation) + ")"));
        const Arg params = parameters_of(s);
        if (!params.items.empty() || !options.items.empty()) args.push_back(params);
        break;
      }
      case StateKind::container: {
        const std::string name = function_name(path);
        std::string f = "/// " + path + ": a " + kind_words(s.container.kind) + ".\n";
        f += "std::unique_ptr<Container> " + name + "(const codegen::Build& ctx) {\n";
        f += chain(s.container, interface_of(s.container), path, "  ");
        f += "}\n";
        functions_.push_back(std::move(f));
        args.push_back(Arg::plain(name + "(ctx)"));
        break;
      }
      case StateKind::behavior:
        args.push_back(
            Arg::plain("ctx.embed(" + string_literal(s.implementation) + ", " + parameters_of(s).flat() + ")"));
        break;
    }
    if (!options.items.empty()) args.push_back(options);
    return call(cont, ".add", args);
  }

  /// The instantiation's parameter values, in document order; references read the behavior's.
  static Arg parameters_of(const State& s) {
    Arg a{"{", {}, "}"};
    for (const auto& p : s.parameters) {
      const std::string value =
          p.is_reference() ? "ctx.parameter(" + string_literal(p.reference) + ")" : value_literal(p.literal);
      a.items.push_back("{" + string_literal(p.name) + ", " + value + "}");
    }
    return a;
  }

  /// tandem::Options with the fields the document sets, in declaration order.
  static Arg options_of(const State& s) {
    Arg a{"{", {}, "}"};
    const auto lit = [](const std::string& x) { return string_literal(x); };
    if (!s.transitions.empty()) {
      a.items.push_back(".transitions = " + pairs(
                                                s.transitions, [&](const auto& t) { return lit(t.outcome); },
                                                [&](const auto& t) { return lit(t.target); }));
    }
    if (!s.autonomy.empty()) {
      a.items.push_back(".autonomy = " + pairs(
                                             s.autonomy, [&](const auto& g) { return lit(g.outcome); },
                                             [](const auto& g) { return autonomy_literal(g.level); }));
    }
    if (!s.remapping.empty()) {
      a.items.push_back(".remapping = " + pairs(
                                              s.remapping, [&](const auto& r) { return lit(r.key); },
                                              [&](const auto& r) { return lit(r.to); }));
    }
    if (s.rate_hz) a.items.push_back(".rate_hz = " + double_literal(*s.rate_hz));
    return a;
  }

  const Document& d_;
  std::map<std::string, std::string> manual_;
  std::vector<std::string> functions_;
  std::set<std::string> names_;
};

}  // namespace

const std::vector<std::string>& manual_section_names() {
  static const std::vector<std::string> names{"includes", "helpers", "states", "creation"};
  return names;
}

std::string identifier_of(std::string_view behavior_name) {
  std::string out;
  char previous = 0;
  for (const char ch : behavior_name) {
    const auto c = static_cast<unsigned char>(ch);
    const bool upper = c >= 'A' && c <= 'Z';
    const bool alnum = upper || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9');
    if (!alnum) {
      if (!out.empty() && out.back() != '_') out += '_';
    } else {
      // "WatchBattery" -> "watch_battery": a capital after a lower-case letter starts a word.
      if (upper && previous >= 'a' && previous <= 'z') {
        out += '_';
      }
      out += upper ? static_cast<char>(c - 'A' + 'a') : ch;
    }
    previous = ch;
  }
  while (!out.empty() && out.back() == '_') out.pop_back();
  while (!out.empty() && out.front() == '_') out.erase(out.begin());
  if (out.empty()) {
    throw LogicError("behavior name '" + std::string(behavior_name) +
                     "' has no letter or digit to name its C++ source after: rename the behavior");
  }
  if (out.front() >= '0' && out.front() <= '9') out.insert(out.begin(), 'b');
  return out;
}

std::string generate_source(const model::Document& document, const std::vector<ManualSection>& manual) {
  return Generator(document, manual).source();
}

}  // namespace tandem::codegen
