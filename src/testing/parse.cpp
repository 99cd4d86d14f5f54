// Reading test files (docs/behavior-tests.md): the located YAML tree, walked key by key. Every
// mistake is a diagnostic where it was written; reading goes on after one, so one pass reports them
// all.

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <initializer_list>
#include <iterator>
#include <set>

#include "tandem/core/spec.hpp"
#include "tandem/testing/test_file.hpp"
#include "text.hpp"  // src/model: clip, closest
#include "yaml_tree.hpp"

namespace tandem::testing {

namespace {

using detail::YamlEntry;
using detail::YamlNode;
using model::detail::clip;

struct KindName {
  std::string_view name;
  EventKind kind;
};

/// The names an event pattern may use for each kind: the short one first, then the core's own.
constexpr KindName kind_names[] = {
    {"started", EventKind::behavior_started},
    {"finished", EventKind::behavior_finished},
    {"failed", EventKind::behavior_failed},
    {"preempted", EventKind::behavior_preempted},
    {"entered", EventKind::entered},
    {"exited", EventKind::exited},
    {"requested", EventKind::outcome_requested},
    {"withdrawn", EventKind::request_withdrawn},
    {"held", EventKind::outcome_held},
    {"paused", EventKind::paused},
    {"resumed", EventKind::resumed},
    {"locked", EventKind::locked},
    {"unlocked", EventKind::unlocked},
    {"autonomy", EventKind::autonomy_changed},
    {"feedback", EventKind::feedback},
    {"log", EventKind::log},
    {"input", EventKind::input_requested},
    {"telemetry", EventKind::telemetry},
};

std::optional<EventKind> parse_kind(std::string_view name) {
  for (const auto& k : kind_names) {
    if (k.name == name || to_string(k.kind) == name) return k.kind;
  }
  return std::nullopt;
}

constexpr const char* kind_list =
    "started, finished, failed, preempted, entered, exited, requested, withdrawn, held, paused, resumed, locked, "
    "unlocked, autonomy, feedback, log, input, telemetry";

std::optional<Severity> parse_severity(std::string_view text) {
  for (const auto s : {Severity::debug, Severity::info, Severity::warning, Severity::error}) {
    if (to_string(s) == text) return s;
  }
  return std::nullopt;
}

std::vector<std::string_view> words(std::string_view text) {
  std::vector<std::string_view> out;
  std::size_t i = 0;
  while (i < text.size()) {
    while (i < text.size() && (text[i] == ' ' || text[i] == '\t')) ++i;
    const std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t') ++i;
    if (i > start) out.push_back(text.substr(start, i - start));
  }
  return out;
}

struct ActionName {
  std::string_view name;
  ActionKind kind;
};
constexpr ActionName action_names[] = {
    {"confirm", ActionKind::confirm}, {"force", ActionKind::force},      {"autonomy", ActionKind::autonomy},
    {"lock", ActionKind::lock},       {"unlock", ActionKind::unlock},    {"pause", ActionKind::pause},
    {"resume", ActionKind::resume},   {"preempt", ActionKind::preempt},  {"repeat", ActionKind::repeat},
    {"answer", ActionKind::answer},   {"switch", ActionKind::switch_to}, {"breakpoint", ActionKind::breakpoint},
};
constexpr const char* action_list =
    "confirm, force, autonomy, lock, unlock, pause, resume, preempt, repeat, answer, "
    "switch, breakpoint";

/// Which arguments each action takes.
enum Arg : unsigned {
  arg_path = 1,
  arg_outcome = 2,
  arg_level = 4,
  arg_value = 8,
  arg_file = 16,
  arg_parameters = 32,
  arg_enabled = 64,
};

unsigned arguments_of(ActionKind kind) {
  switch (kind) {
    case ActionKind::confirm: return arg_path | arg_outcome;
    case ActionKind::force: return arg_path | arg_outcome;
    case ActionKind::autonomy: return arg_level;
    case ActionKind::lock:
    case ActionKind::unlock:
    case ActionKind::repeat: return arg_path;
    case ActionKind::pause:
    case ActionKind::resume:
    case ActionKind::preempt: return 0;
    case ActionKind::answer: return arg_path | arg_value;
    case ActionKind::switch_to: return arg_file | arg_parameters;
    case ActionKind::breakpoint: return arg_path | arg_enabled;
  }
  return 0;
}

std::filesystem::path resolve_against(const std::string& file, const std::string& written) {
  const std::filesystem::path p(written);
  if (p.is_absolute() || file.empty()) return p.lexically_normal();
  return (std::filesystem::path(file).parent_path() / p).lexically_normal();
}

std::string default_name(const std::string& file) {
  if (file.empty()) return "test";
  std::string name = std::filesystem::path(file).filename().string();
  for (std::string_view suffix : {test_suffix, std::string_view(".yaml"), std::string_view(".yml")}) {
    if (name.size() > suffix.size() && name.ends_with(suffix)) {
      name.resize(name.size() - suffix.size());
      break;
    }
  }
  return name;
}

class Reader {
public:
  Reader(std::string file, std::vector<Diagnostic>& out) : file_(std::move(file)), out_(out) {}

  void read(const YamlNode& root, TestFile& t) {
    t.file = file_;
    t.where = root.where;
    t.name = default_name(file_);
    if (!root.is_mapping()) {
      error("wrong-type", "a test file must be a mapping starting with 'format: 1', not " + root.shape(), root.where);
      return;
    }
    bool has_format = false, has_run = false, has_expect = false;
    for (const YamlEntry& e : root.entries) {
      const YamlNode& v = e.value;
      if (e.key == "format") {
        has_format = true;
        read_format(v, t);
      } else if (e.key == "name") {
        if (auto s = string(v, "name")) t.name = std::move(*s);
      } else if (e.key == "description") {
        if (auto s = string(v, "description")) t.description = std::move(*s);
      } else if (e.key == "run") {
        has_run = true;
        read_target(v, t.target);
      } else if (e.key == "parameters") {
        t.parameters = assignments(v, "parameters");
      } else if (e.key == "inputs") {
        t.inputs = assignments(v, "inputs");
      } else if (e.key == "autonomy") {
        if (auto l = level(v, "the autonomy level")) t.autonomy = *l;
      } else if (e.key == "time_limit") {
        if (auto d = seconds(v, "time_limit")) {
          if (*d <= Duration::zero()) {
            error("bad-value", "time_limit must be more than 0 seconds", v.where);
          } else {
            t.time_limit = *d;
          }
        }
      } else if (e.key == "library") {
        if (v.is_scalar()) {
          if (auto s = string(v, "library")) t.library.push_back(resolve_against(file_, *s));
        } else if (expect_list(v, "library")) {
          for (const auto& item : v.items) {
            if (auto s = string(item, "a library directory")) t.library.push_back(resolve_against(file_, *s));
          }
        }
      } else if (e.key == "environment") {
        t.environment = environment(v);
      } else if (e.key == "substitutes") {
        if (expect_list(v, "substitutes")) {
          for (const auto& item : v.items) t.substitutes.push_back(substitute(item));
        }
      } else if (e.key == "operator") {
        if (expect_list(v, "operator")) {
          for (const auto& item : v.items) t.script.push_back(step(item));
        }
      } else if (e.key == "expect") {
        has_expect = true;
        read_expect(v, t.expect);
      } else {
        unknown_key(e, "a test file",
                    {"format", "name", "description", "run", "parameters", "inputs", "autonomy", "time_limit",
                     "library", "environment", "substitutes", "operator", "expect"});
      }
    }
    if (!has_format) {
      error("format-missing", "the test file does not say its format version: add 'format: 1' as its first line",
            root.where);
    }
    if (!has_run) {
      error("missing-field",
            "the test does not say what it runs: add 'run:' with 'behavior: FILE' or 'state: IMPLEMENTATION'",
            root.where);
    }
    if (!has_expect) {
      error("missing-field", "the test expects nothing: add 'expect:' with at least 'outcome:' or 'status:'",
            root.where);
    }
  }

private:
  // ---- helpers ----

  void error(std::string code, std::string message, Location where) {
    out_.push_back({Severity::error, std::move(code), std::move(message), {}, file_, where});
  }

  void unknown_key(const YamlEntry& e, std::string_view in, std::initializer_list<std::string_view> known) {
    error("unknown-key", model::detail::unknown_key_message(e.key, in, known), e.where);
  }

  bool expect_mapping(const YamlNode& v, std::string_view what) {
    if (v.is_mapping()) return true;
    error("wrong-type", std::string(what) + " must be a mapping, not " + v.shape(), v.where);
    return false;
  }

  bool expect_list(const YamlNode& v, std::string_view what) {
    if (v.is_sequence()) return true;
    error("wrong-type", std::string(what) + " must be a list, not " + v.shape(), v.where);
    return false;
  }

  std::optional<std::string> string(const YamlNode& v, std::string_view what) {
    if (!v.is_scalar()) {
      error("wrong-type", std::string(what) + " must be a text, not " + v.shape(), v.where);
      return std::nullopt;
    }
    if (v.is_null()) return std::string{};
    return v.text;
  }

  std::optional<std::string> nonempty(const YamlNode& v, std::string_view what) {
    auto s = string(v, what);
    if (s && s->empty()) {
      error("bad-value", std::string(what) + " must not be empty", v.where);
      return std::nullopt;
    }
    return s;
  }

  std::optional<double> number(const YamlNode& v, std::string_view what) {
    if (v.is_scalar() && v.plain) {
      const Value n = v.value();
      if (n.is_number()) return n.get<double>();
    }
    error("wrong-type", std::string(what) + " must be a number, not " + v.shape(), v.where);
    return std::nullopt;
  }

  /// A duration written in seconds: a number, at least 0.
  std::optional<Duration> seconds(const YamlNode& v, std::string_view what) {
    const auto s = number(v, what);
    if (!s) return std::nullopt;
    if (!std::isfinite(*s) || *s < 0 || *s > 1e9) {
      error("bad-value", std::string(what) + " must be a number of seconds from 0 to 1e9, not " + v.shape(), v.where);
      return std::nullopt;
    }
    return Duration(std::llround(*s * 1e9));
  }

  std::optional<bool> boolean(const YamlNode& v, std::string_view what) {
    if (v.is_scalar() && v.plain) {
      const Value b = v.value();
      if (b.is_boolean()) return b.get<bool>();
    }
    error("wrong-type", std::string(what) + " must be true or false, not " + v.shape(), v.where);
    return std::nullopt;
  }

  std::optional<Autonomy> level(const YamlNode& v, std::string_view what) {
    auto s = string(v, what);
    if (!s) return std::nullopt;
    if (auto l = parse_autonomy(*s)) return l;
    error("bad-value", std::string(what) + " '" + clip(*s, 40) + "' does not exist: use off, low, high or full",
          v.where);
    return std::nullopt;
  }

  std::vector<Assignment> assignments(const YamlNode& v, std::string_view what) {
    std::vector<Assignment> out;
    if (!expect_mapping(v, what)) return out;
    for (const auto& e : v.entries) out.push_back({e.key, e.value.value(), e.where});
    return out;
  }

  /// `NAME: TEXT` or `NAME: {file: PATH}` (the path taken from the test file's directory, so that
  /// the test runs from anywhere).
  std::vector<EnvironmentVariable> environment(const YamlNode& v) {
    std::vector<EnvironmentVariable> out;
    if (!expect_mapping(v, "environment")) return out;
    for (const auto& e : v.entries) {
      if (e.key.empty() || e.key.find('=') != std::string::npos) {
        error("bad-value", "'" + clip(e.key, 40) + "' is not an environment variable's name", e.where);
        continue;
      }
      const YamlNode& value = e.value;
      if (value.is_mapping()) {
        if (value.entries.size() != 1 || value.entries.front().key != "file") {
          error("wrong-type", "environment: " + e.key + " must be a text or {file: PATH}, not " + value.shape(),
                value.where);
          continue;
        }
        if (auto f = nonempty(value.entries.front().value, "environment: " + e.key + ": file")) {
          out.push_back({e.key, resolve_against(file_, *f).string(), e.where});
        }
      } else if (auto text = string(value, "environment: " + e.key)) {
        out.push_back({e.key, std::move(*text), e.where});
      }
    }
    return out;
  }

  std::optional<std::string> state_path(const YamlNode& v, std::string_view what) {
    auto s = string(v, what);
    if (!s || s->empty()) return s;
    if (s->front() != '/') {
      error("bad-value",
            std::string(what) + " '" + clip(*s, 60) + "' is not a state path: paths start at the root, as in '/" +
                clip(*s, 60) + "'",
            v.where);
      return std::nullopt;
    }
    return s;
  }

  // ---- sections ----

  void read_format(const YamlNode& v, TestFile& t) {
    if (v.is_scalar() && v.plain) {
      const Value n = v.value();
      if (n.is_number_integer() && n.get<std::int64_t>() >= 1) {
        const auto version = n.get<std::int64_t>();
        if (version > current_test_format) {
          error("format-unsupported",
                "the test file is written in format " + std::to_string(version) +
                    ", but this Tandem reads test formats up to " + std::to_string(current_test_format) +
                    ": update Tandem to read it",
                v.where);
        } else {
          t.format = static_cast<int>(version);
        }
        return;
      }
    }
    error("format-unsupported",
          "the format version must be a positive whole number such as " + std::to_string(current_test_format) +
              ", not " + v.shape(),
          v.where);
  }

  void read_target(const YamlNode& v, Target& target) {
    target.where = v.where;
    if (!expect_mapping(v, "run")) return;
    int kinds = 0;
    const YamlEntry* guards = nullptr;
    const YamlEntry* rate = nullptr;
    for (const auto& e : v.entries) {
      if (e.key == "state" || e.key == "behavior" || e.key == "compiled") {
        ++kinds;
        target.kind = e.key == "state"      ? TargetKind::state
                      : e.key == "behavior" ? TargetKind::behavior
                                            : TargetKind::compiled;
        if (auto s = nonempty(e.value, "run: " + e.key)) {
          target.name = *s;
          if (target.kind == TargetKind::behavior) target.file = resolve_against(file_, *s);
        }
      } else if (e.key == "autonomy") {
        guards = &e;
        if (!expect_mapping(e.value, "run: autonomy")) continue;
        for (const auto& g : e.value.entries) {
          if (auto l = level(g.value, "the autonomy level of outcome '" + g.key + "'")) {
            target.guards.push_back({g.key, *l, g.where});
          }
        }
      } else if (e.key == "rate") {
        rate = &e;
        if (auto r = number(e.value, "run: rate")) {
          if (*r <= 0 || !std::isfinite(*r)) {
            error("bad-value", "run: rate must be a number of ticks per second above 0", e.value.where);
          } else {
            target.rate_hz = *r;
          }
        }
      } else {
        unknown_key(e, "run", {"state", "behavior", "compiled", "autonomy", "rate"});
      }
    }
    if (kinds != 1) {
      error(kinds == 0 ? "missing-field" : "state-kind",
            kinds == 0 ? "run: says neither 'state:' (an implementation), 'behavior:' (a document) nor 'compiled:' "
                         "(a generated behavior): give it exactly one"
                       : "run: has more than one of 'state:', 'behavior:' and 'compiled:': keep one",
            v.where);
      return;
    }
    if (target.kind != TargetKind::state) {
      for (const YamlEntry* e : {guards, rate}) {
        if (e) {
          error("key-not-allowed",
                "'" + e->key + "' applies to a state test only: a behavior's states say their own in its document",
                e->where);
        }
      }
    }
  }

  Substitute substitute(const YamlNode& v) {
    Substitute s;
    s.where = v.where;
    if (!expect_mapping(v, "a substitute")) return s;
    int targets = 0;
    bool has_returns = false;
    SubstituteEntry single;
    single.where = v.where;
    const YamlEntry* single_key = nullptr;
    for (const auto& e : v.entries) {
      if (e.key == "path") {
        ++targets;
        if (auto p = state_path(e.value, "the substitute's path")) {
          s.path = *p;
          if (s.path == "/") error("bad-value", "the root cannot be substituted: substitute its states", e.value.where);
        }
      } else if (e.key == "implementation") {
        ++targets;
        if (auto n = nonempty(e.value, "the substitute's implementation")) s.implementation = *n;
      } else if (e.key == "returns") {
        has_returns = true;
        if (!expect_list(e.value, "returns")) continue;
        if (e.value.items.empty()) error("bad-value", "returns must list at least one entry", e.value.where);
        for (const auto& item : e.value.items) {
          SubstituteEntry entry;
          entry.where = item.where;
          if (!expect_mapping(item, "an entry of returns")) continue;
          for (const auto& k : item.entries) {
            if (!entry_key(k, entry)) unknown_key(k, "an entry of returns", {"outcome", "after", "outputs"});
          }
          s.entries.push_back(std::move(entry));
        }
      } else if (entry_key(e, single)) {
        if (!single_key) single_key = &e;
      } else {
        unknown_key(e, "a substitute", {"path", "implementation", "outcome", "after", "outputs", "returns"});
      }
    }
    if (targets != 1) {
      error(targets == 0 ? "missing-field" : "bad-value",
            targets == 0 ? "a substitute says neither 'path:' (a state) nor 'implementation:' (every state of one): "
                           "give it one"
                         : "a substitute has both 'path:' and 'implementation:': keep one",
            v.where);
    }
    if (has_returns && single_key) {
      error("key-not-allowed",
            "'" + single_key->key + "' and 'returns:' do not go together: put it in an entry of 'returns:'",
            single_key->where);
    } else if (!has_returns) {
      s.entries.push_back(std::move(single));
    }
    return s;
  }

  /// outcome / after / outputs of a substitute entry; false for any other key.
  bool entry_key(const YamlEntry& e, SubstituteEntry& entry) {
    if (e.key == "outcome") {
      if (auto o = string(e.value, "the substitute's outcome"); o && !o->empty()) entry.outcome = *o;
    } else if (e.key == "after") {
      if (auto d = seconds(e.value, "after")) entry.after = *d;
    } else if (e.key == "outputs") {
      entry.outputs = assignments(e.value, "outputs");
    } else {
      return false;
    }
    return true;
  }

  OperatorStep step(const YamlNode& v) {
    OperatorStep s;
    s.where = v.where;
    if (!expect_mapping(v, "an operator step")) return s;
    const YamlEntry* action = v.find("do");
    bool has_action = false;
    if (!action) {
      error("missing-field",
            "an operator step says not what the operator does: add 'do:' (" + std::string(action_list) + ")", v.where);
    } else if (auto name = string(action->value, "do")) {
      const auto it = std::find_if(std::begin(action_names), std::end(action_names),
                                   [&](const ActionName& a) { return a.name == *name; });
      if (it == std::end(action_names)) {
        error("bad-value", "the operator action '" + clip(*name, 40) + "' does not exist: use " + action_list,
              action->value.where);
      } else {
        s.action = it->kind;
        has_action = true;
      }
    }
    const unsigned allowed = has_action ? arguments_of(s.action) : ~0u;
    unsigned given = 0;
    const auto argument = [&](const YamlEntry& e, Arg arg) {
      given |= arg;
      if ((allowed & arg) != 0) return true;
      error("key-not-allowed", "'" + e.key + "' does not apply to '" + std::string(to_string(s.action)) + "'", e.where);
      return false;
    };
    for (const auto& e : v.entries) {
      const YamlNode& value = e.value;
      if (e.key == "do") continue;
      if (e.key == "at") {
        s.at = seconds(value, "at");
      } else if (e.key == "after") {
        s.after = seconds(value, "after");
      } else if (e.key == "on") {
        s.on = pattern(value);
      } else if (e.key == "refused") {
        if (value.is_scalar() && value.plain && value.value().is_boolean()) {
          if (value.value().get<bool>()) s.refused = std::string{};
        } else if (auto text = string(value, "refused")) {
          s.refused = *text;
        }
      } else if (e.key == "path") {
        if (argument(e, arg_path)) {
          if (auto p = state_path(value, "the path")) s.path = *p;
        }
      } else if (e.key == "outcome") {
        if (argument(e, arg_outcome)) {
          if (auto o = string(value, "the outcome")) s.outcome = *o;
        }
      } else if (e.key == "level") {
        if (argument(e, arg_level)) {
          if (auto l = level(value, "the autonomy level")) s.level = *l;
        }
      } else if (e.key == "value") {
        if (argument(e, arg_value)) s.value = value.value();
      } else if (e.key == "file") {
        if (argument(e, arg_file)) {
          if (auto f = nonempty(value, "the file")) s.file = resolve_against(file_, *f);
        }
      } else if (e.key == "parameters") {
        if (argument(e, arg_parameters)) s.parameters = assignments(value, "parameters");
      } else if (e.key == "enabled") {
        if (argument(e, arg_enabled)) {
          if (auto b = boolean(value, "enabled")) s.enabled = *b;
        }
      } else {
        unknown_key(e, "an operator step",
                    {"do", "at", "after", "on", "refused", "path", "outcome", "level", "value", "file", "parameters",
                     "enabled"});
      }
    }
    if (s.at && s.after && !s.on) {
      error("bad-value", "an operator step has both 'at:' and 'after:': keep one", v.where);
    }
    if (s.at && s.on) error("bad-value", "an operator step has both 'at:' and 'on:': keep one", v.where);
    if (!has_action) return s;
    const auto require = [&](Arg arg, const char* key, const char* what) {
      if ((given & arg) == 0) {
        error("missing-field", "'" + std::string(to_string(s.action)) + "' needs '" + key + ":' (" + what + ")",
              v.where);
      }
    };
    switch (s.action) {
      case ActionKind::force: require(arg_outcome, "outcome", "the outcome to force"); break;
      case ActionKind::autonomy: require(arg_level, "level", "off, low, high or full"); break;
      case ActionKind::answer: require(arg_value, "value", "the answer; ~ cancels"); break;
      case ActionKind::switch_to: require(arg_file, "file", "the behavior document to switch to"); break;
      case ActionKind::breakpoint: require(arg_path, "path", "the state"); break;
      default: break;
    }
    return s;
  }

  std::optional<EventPattern> pattern(const YamlNode& v) {
    if (v.is_scalar()) {
      auto text = string(v, "an event");
      if (!text) return std::nullopt;
      std::string why;
      auto p = parse_event_pattern(*text, why);
      if (!p) {
        error("bad-value", why, v.where);
        return std::nullopt;
      }
      p->where = v.where;
      return p;
    }
    if (!expect_mapping(v, "an event")) return std::nullopt;
    EventPattern p;
    p.where = v.where;
    const YamlEntry* kind = v.find("event");
    if (!kind) {
      // `- log /report Payload: 2 kg` is a mapping to YAML, because of the ': ' in it.
      const auto first = v.entries.size() == 1 ? words(v.entries.front().key) : std::vector<std::string_view>{};
      const bool line_meant = !first.empty() && parse_kind(first.front()).has_value();
      error("missing-field",
            line_meant ? "an event pattern needs 'event:'; if this is meant as an event line, quote it: the ': ' in "
                         "it makes it a mapping to YAML"
                       : std::string("an event pattern needs 'event:' (") + kind_list + ")",
            v.where);
      return std::nullopt;
    }
    bool ok = true;
    if (auto name = string(kind->value, "event")) {
      if (auto k = parse_kind(*name)) {
        p.kind = *k;
      } else {
        error("bad-value", "the event '" + clip(*name, 40) + "' does not exist: use " + kind_list, kind->value.where);
        ok = false;
      }
    }
    for (const auto& e : v.entries) {
      const YamlNode& value = e.value;
      if (e.key == "event") continue;
      if (e.key == "path") {
        if (auto s = state_path(value, "the path")) p.path = *s;
      } else if (e.key == "outcome" || e.key == "command") {
        if (auto s = string(value, e.key)) p.outcome = *s;
      } else if (e.key == "message") {
        if (auto s = string(value, "message")) p.message = *s;
      } else if (e.key == "level") {
        p.level = level(value, "the autonomy level");
      } else if (e.key == "severity") {
        if (auto s = string(value, "severity")) {
          p.severity = parse_severity(*s);
          if (!p.severity) {
            error("bad-value", "the severity '" + clip(*s, 40) + "' does not exist: use debug, info, warning or error",
                  value.where);
          }
        }
      } else if (e.key == "accepted") {
        p.accepted = boolean(value, "accepted");
      } else if (e.key == "data") {
        p.data = value.value();
      } else if (e.key == "at") {
        p.at = seconds(value, "at");
      } else {
        unknown_key(e, "an event pattern",
                    {"event", "path", "outcome", "command", "message", "level", "severity", "accepted", "data", "at"});
      }
    }
    p.text = describe_pattern(p);
    if (!ok) return std::nullopt;
    return p;
  }

  static std::string describe_pattern(const EventPattern& p) {
    std::string out;
    for (const auto& k : kind_names) {
      if (k.kind == p.kind) {
        out = k.name;
        break;
      }
    }
    if (!p.path.empty()) out += " " + p.path;
    if (!p.outcome.empty()) out += " " + p.outcome;
    if (p.level) out += " " + std::string(to_string(*p.level));
    if (p.accepted) out += *p.accepted ? " accepted" : " refused";
    if (!p.message.empty()) out += " \"" + p.message + "\"";
    if (p.data) out += " " + p.data->dump();
    return out;
  }

  void read_expect(const YamlNode& v, Expectation& x) {
    x.where = v.where;
    x.status_where = v.where;
    if (!expect_mapping(v, "expect")) return;
    bool has_status = false, has_outcome = false;
    const YamlNode* tolerance = nullptr;
    for (const auto& e : v.entries) {
      const YamlNode& value = e.value;
      if (e.key == "outcome") {
        has_outcome = true;
        x.status_where = value.where;
        if (auto s = nonempty(value, "the expected outcome")) x.outcome = *s;
      } else if (e.key == "status") {
        has_status = true;
        x.status_where = value.where;
        if (auto s = string(value, "status")) {
          bool known = false;
          for (const auto st :
               {ExpectedStatus::finished, ExpectedStatus::failed, ExpectedStatus::preempted, ExpectedStatus::running}) {
            if (to_string(st) == *s) x.status = st, known = true;
          }
          if (!known) {
            error("bad-value",
                  "the status '" + clip(*s, 40) + "' does not exist: use finished, failed, preempted or running",
                  value.where);
          }
        }
      } else if (e.key == "failure") {
        if (auto s = string(value, "failure")) x.failure = *s;
      } else if (e.key == "outputs") {
        for (auto& a : assignments(value, "outputs")) x.outputs.push_back({a.name, std::move(a.value), 0, a.where});
      } else if (e.key == "tolerance") {
        tolerance = &value;
      } else if (e.key == "events") {
        if (!expect_list(value, "events")) continue;
        for (const auto& item : value.items) {
          if (auto p = pattern(item)) x.events.push_back(std::move(*p));
        }
      } else {
        unknown_key(e, "expect", {"outcome", "status", "failure", "outputs", "tolerance", "events"});
      }
    }
    if (const YamlEntry* failure = v.find("failure")) {
      if (!has_status) x.status = ExpectedStatus::failed;
      if (x.status != ExpectedStatus::failed) {
        error("bad-value", "'failure:' goes with 'status: failed' only", failure->where);
      }
    }
    if (has_outcome && has_status && x.status != ExpectedStatus::finished) {
      error("bad-value",
            "an expected outcome goes with 'status: finished' only: a behavior that is " +
                std::string(to_string(x.status)) + " has no outcome",
            v.where);
    }
    if (!has_outcome && !has_status && !v.find("failure")) {
      error("missing-field",
            "expect: says neither 'outcome:' nor 'status:' (finished, failed, preempted or running): say how the run "
            "ends",
            v.where);
    }
    if (tolerance) read_tolerance(*tolerance, x);
  }

  void read_tolerance(const YamlNode& v, Expectation& x) {
    const auto check = [&](const YamlNode& n, const std::string& what) -> std::optional<double> {
      auto d = number(n, what);
      if (d && (!std::isfinite(*d) || *d < 0)) {
        error("bad-value", what + " must be a number of at least 0", n.where);
        return std::nullopt;
      }
      return d;
    };
    if (v.is_scalar()) {
      if (auto d = check(v, "tolerance")) {
        for (auto& o : x.outputs) o.tolerance = *d;
      }
      return;
    }
    if (!expect_mapping(v, "tolerance")) return;
    for (const auto& e : v.entries) {
      const auto it =
          std::find_if(x.outputs.begin(), x.outputs.end(), [&](const ExpectedOutput& o) { return o.key == e.key; });
      if (it == x.outputs.end()) {
        error("bad-value", "tolerance for '" + e.key + "', which expect: outputs: does not list", e.where);
        continue;
      }
      if (auto d = check(e.value, "the tolerance of '" + e.key + "'")) it->tolerance = *d;
    }
  }

  std::string file_;
  std::vector<Diagnostic>& out_;
};

}  // namespace

std::string_view to_string(TargetKind kind) noexcept {
  switch (kind) {
    case TargetKind::state: return "state";
    case TargetKind::behavior: return "behavior";
    case TargetKind::compiled: return "compiled";
  }
  return "behavior";
}

std::string_view to_string(ActionKind kind) noexcept {
  for (const auto& a : action_names) {
    if (a.kind == kind) return a.name;
  }
  return "confirm";
}

std::string_view to_string(ExpectedStatus status) noexcept {
  switch (status) {
    case ExpectedStatus::finished: return "finished";
    case ExpectedStatus::failed: return "failed";
    case ExpectedStatus::preempted: return "preempted";
    case ExpectedStatus::running: return "running";
  }
  return "finished";
}

std::optional<EventPattern> parse_event_pattern(std::string_view text, std::string& error) {
  const auto w = words(text);
  if (w.empty()) {
    error = std::string("an event pattern names the event first (") + kind_list + ")";
    return std::nullopt;
  }
  const auto kind = parse_kind(w[0]);
  if (!kind) {
    error = "the event '" + clip(w[0], 40) + "' does not exist: use " + kind_list;
    return std::nullopt;
  }
  EventPattern p;
  p.kind = *kind;
  p.text = std::string(text);
  const auto too_many = [&](std::size_t allowed, const char* form) {
    if (w.size() <= allowed) return false;
    error = "'" + clip(text, 60) + "' says more than this event has: write it as '" + form + "'";
    return true;
  };
  const auto path_at = [&](std::size_t i) {
    if (w.size() <= i) return true;
    if (w[i].front() != '/') {
      error = "'" + std::string(w[i]) + "' in '" + clip(text, 60) +
              "' is not a state path: paths start at the root, as in '/" + std::string(w[i]) + "'";
      return false;
    }
    p.path = std::string(w[i]);
    return true;
  };
  switch (*kind) {
    case EventKind::behavior_started:
    case EventKind::behavior_preempted:
    case EventKind::paused:
    case EventKind::resumed:
      if (too_many(1, std::string(w[0]).c_str())) return std::nullopt;
      break;
    case EventKind::behavior_finished:
      if (too_many(2, "finished [OUTCOME]")) return std::nullopt;
      if (w.size() > 1) p.outcome = std::string(w[1]);
      break;
    case EventKind::behavior_failed:
    case EventKind::entered:
    case EventKind::request_withdrawn:
    case EventKind::locked:
    case EventKind::unlocked:
    case EventKind::input_requested:
      if (too_many(2, (std::string(w[0]) + " [PATH]").c_str()) || !path_at(1)) return std::nullopt;
      break;
    case EventKind::exited:
    case EventKind::outcome_requested:
    case EventKind::outcome_held:
      if (too_many(3, (std::string(w[0]) + " [PATH [OUTCOME]]").c_str()) || !path_at(1)) return std::nullopt;
      if (w.size() > 2) p.outcome = std::string(w[2]);
      break;
    case EventKind::autonomy_changed:
      if (too_many(2, "autonomy LEVEL")) return std::nullopt;
      if (w.size() > 1) {
        p.level = parse_autonomy(w[1]);
        if (!p.level) {
          error = "the autonomy level '" + clip(w[1], 40) + "' does not exist: use off, low, high or full";
          return std::nullopt;
        }
      }
      break;
    case EventKind::feedback:
      if (too_many(3, "feedback [COMMAND [accepted|refused]]")) return std::nullopt;
      if (w.size() > 1) p.outcome = std::string(w[1]);
      if (w.size() > 2) {
        if (w[2] != "accepted" && w[2] != "refused") {
          error = "'" + clip(text, 60) + "': a feedback is 'accepted' or 'refused', not '" + std::string(w[2]) + "'";
          return std::nullopt;
        }
        p.accepted = w[2] == "accepted";
      }
      break;
    case EventKind::log: {
      std::size_t next = 1;
      if (w.size() > 1 && w[1].front() == '/') {
        p.path = std::string(w[1]);
        next = 2;
      }
      if (w.size() > next) {
        // The message is the rest of the line as written, spaces kept.
        const std::size_t start = static_cast<std::size_t>(w[next].data() - text.data());
        p.message = std::string(text.substr(start));
        while (!p.message.empty() && (p.message.back() == ' ' || p.message.back() == '\t')) p.message.pop_back();
      }
      break;
    }
    case EventKind::telemetry:
      if (too_many(2, "telemetry [TOPIC]")) return std::nullopt;
      if (w.size() > 1) p.message = std::string(w[1]);
      break;
  }
  return p;
}

TestParse parse_test(std::string_view text, std::string file) {
  TestParse result;
  result.test.file = file;
  result.test.name = default_name(file);
  detail::YamlTree tree = detail::read_yaml(text, file);
  result.diagnostics = std::move(tree.diagnostics);
  if (!tree.root) {
    if (result.diagnostics.empty()) {
      result.diagnostics.push_back({Severity::error,
                                    "missing-field",
                                    "the file is empty: a test file starts with 'format: 1'",
                                    {},
                                    file,
                                    {1, 1}});
    }
    return result;
  }
  Reader(file, result.diagnostics).read(*tree.root, result.test);
  // In the order of the file, as a reader goes through it.
  std::stable_sort(result.diagnostics.begin(), result.diagnostics.end(), [](const Diagnostic& a, const Diagnostic& b) {
    return std::pair(a.where.line, a.where.column) < std::pair(b.where.line, b.where.column);
  });
  return result;
}

TestParse load_test(const std::filesystem::path& file) {
  const auto unreadable = [&](const std::string& why) {
    TestParse r;
    r.test.file = file.string();
    r.test.name = default_name(file.string());
    r.diagnostics.push_back({Severity::error, "file-unreadable", why, {}, file.string(), {}});
    return r;
  };
  std::error_code ec;
  if (std::filesystem::is_directory(file, ec)) return unreadable("it is a directory, not a test file");
  std::ifstream in(file, std::ios::binary);
  if (!in) return unreadable("the file cannot be opened: " + std::string(std::strerror(errno)));
  std::string text(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>{});
  if (in.bad()) return unreadable("the file cannot be read: " + std::string(std::strerror(errno)));
  return parse_test(text, file.string());
}

Discovery find_test_files(const std::vector<std::filesystem::path>& paths) {
  Discovery out;
  std::set<std::filesystem::path> found;
  for (const auto& path : paths) {
    std::error_code ec;
    const auto status = std::filesystem::status(path, ec);
    if (ec || !std::filesystem::exists(status)) {
      out.diagnostics.push_back(
          {Severity::error, "file-unreadable", "there is no file or directory here", {}, path.string(), {}});
      continue;
    }
    if (!std::filesystem::is_directory(status)) {
      found.insert(path.lexically_normal());
      continue;
    }
    std::filesystem::recursive_directory_iterator it(path, std::filesystem::directory_options::skip_permission_denied,
                                                     ec);
    for (const std::filesystem::recursive_directory_iterator end; !ec && it != end; it.increment(ec)) {
      const std::string name = it->path().filename().string();
      if (name.size() > test_suffix.size() && name.ends_with(test_suffix) && it->is_regular_file(ec)) {
        found.insert(it->path().lexically_normal());
      }
    }
    if (ec) {
      out.diagnostics.push_back({Severity::error,
                                 "file-unreadable",
                                 "the directory cannot be listed: " + ec.message(),
                                 {},
                                 path.string(),
                                 {}});
    }
  }
  out.files.assign(found.begin(), found.end());
  return out;
}

}  // namespace tandem::testing
