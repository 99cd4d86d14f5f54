// Running one test file (docs/behavior-tests.md, "How a test runs").

#include "tandem/testing/runner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <memory>
#include <optional>

#include "substitute.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/core/builder.hpp"
#include "tandem/core/switch.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/model/yaml.hpp"
#include "text.hpp"  // src/model: clip, closest

namespace tandem::testing {

namespace {

using model::detail::clip;
using model::detail::closest;

std::string seconds(Time t) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.3f s", std::chrono::duration<double>(t).count());
  return buffer;
}

std::string list(const std::vector<std::string>& names) {
  std::string out;
  for (const auto& n : names) out += (out.empty() ? "" : ", ") + n;
  return out.empty() ? "none" : out;
}

std::string quoted(const std::string& text) {
  return "'" + text + "'";
}

/// Whether `actual` equals `expected`, numbers (also nested) within `tolerance`.
bool close_enough(const Value& expected, const Value& actual, double tolerance) {
  if (expected.is_number() && actual.is_number()) {
    const double e = expected.get<double>(), a = actual.get<double>();
    if (std::isnan(e) || std::isnan(a)) return std::isnan(e) && std::isnan(a);
    return e == a || std::fabs(e - a) <= tolerance;
  }
  if (expected.is_array() && actual.is_array()) {
    if (expected.size() != actual.size()) return false;
    for (std::size_t i = 0; i < expected.size(); ++i) {
      if (!close_enough(expected[i], actual[i], tolerance)) return false;
    }
    return true;
  }
  if (expected.is_object() && actual.is_object()) {
    if (expected.size() != actual.size()) return false;
    for (auto it = expected.begin(); it != expected.end(); ++it) {
      const auto other = actual.find(it.key());
      if (other == actual.end() || !close_enough(*it, *other, tolerance)) return false;
    }
    return true;
  }
  return expected == actual;
}

/// Every field of `pattern` is in `data`, equal (objects recursively; anything else exactly).
bool contains(const Value& data, const Value& pattern) {
  if (pattern.is_object() && data.is_object()) {
    for (auto it = pattern.begin(); it != pattern.end(); ++it) {
      const auto other = data.find(it.key());
      if (other == data.end() || !contains(*other, *it)) return false;
    }
    return true;
  }
  return close_enough(pattern, data, 0);
}

std::string describe_step(const OperatorStep& s) {
  std::string out(to_string(s.action));
  switch (s.action) {
    case ActionKind::autonomy: out += " " + std::string(to_string(s.level)); break;
    case ActionKind::force:
    case ActionKind::confirm:
      if (!s.outcome.empty()) out += " " + s.outcome;
      break;
    case ActionKind::answer: out += " " + clip(s.value.dump(), 60); break;
    case ActionKind::switch_to: out += " " + s.file.string(); break;
    case ActionKind::breakpoint: out += s.enabled ? " on" : " off"; break;
    default: break;
  }
  if (!s.path.empty()) out += " " + s.path;
  return out;
}

std::string describe_trigger(const OperatorStep& s) {
  if (s.on) return "on: " + s.on->text + (s.after ? ", after " + seconds(*s.after) : "");
  if (s.at) return "at: " + seconds(*s.at);
  return "after: " + seconds(s.after.value_or(Duration::zero()));
}

class Tracker final : public Observer {
public:
  explicit Tracker(std::vector<EventRecord>& events) : events_(events) {}
  void on_event(const Event& e) override { events_.push_back(record_event(e)); }

private:
  std::vector<EventRecord>& events_;
};

/// The test's environment variables, set for as long as it runs; the old values come back after.
class ScopedEnvironment {
public:
  explicit ScopedEnvironment(const std::vector<EnvironmentVariable>& variables) {
    for (const auto& v : variables) {
      const char* old = std::getenv(v.name.c_str());
      saved_.push_back({v.name, old ? std::optional<std::string>(old) : std::nullopt});
      ::setenv(v.name.c_str(), v.value.c_str(), 1);
    }
  }
  ~ScopedEnvironment() {
    // In reverse, so that a name set twice gets its first old value back.
    for (auto it = saved_.rbegin(); it != saved_.rend(); ++it) {
      if (it->second) {
        ::setenv(it->first.c_str(), it->second->c_str(), 1);
      } else {
        ::unsetenv(it->first.c_str());
      }
    }
  }
  ScopedEnvironment(const ScopedEnvironment&) = delete;
  ScopedEnvironment& operator=(const ScopedEnvironment&) = delete;

private:
  std::vector<std::pair<std::string, std::optional<std::string>>> saved_;
};

/// What a step's command was answered.
struct Answer {
  bool accepted = false;
  std::string message;
  std::size_t event = 0;  ///< index of the feedback in the events
};

class Session {
public:
  Session(const TestFile& test, const StateRegistry& registry, const RunOptions& options)
      : test_(test), registry_(registry), options_(options), tracker_(result_.events) {
    result_.name = test.name;
    result_.file = test.file;
  }

  TestResult run() {
    const ScopedEnvironment environment(test_.environment);
    if (prepare()) {
      execute();
      evaluate();
      result_.verdict = result_.differences.empty() ? Verdict::passed : Verdict::failed;
    } else {
      result_.verdict = Verdict::error;
    }
    // What the behaviors say when they are destroyed (on_stop of a run stopped at its limit) is
    // not part of the run.
    if (behavior_) behavior_->remove_observer(tracker_);
    for (const auto& b : retired_) b->remove_observer(tracker_);
    return std::move(result_);
  }

private:
  // ---- preparing ----

  void error(std::string code, std::string message, Location where, std::string file = {}) {
    result_.diagnostics.push_back(
        {Severity::error, std::move(code), std::move(message), {}, file.empty() ? test_.file : file, where});
  }

  [[nodiscard]] bool failed() const { return model::has_errors(result_.diagnostics); }

  bool prepare() {
    switch (test_.target.kind) {
      case TargetKind::state: behavior_ = build_state(); break;
      case TargetKind::behavior: {
        document_ = load(test_.target.file, test_.target.where);
        if (!document_) return false;
        load_library(document_.get());
        if (failed()) return false;
        behavior_ = build_document(*document_, test_.parameters, true);
        break;
      }
      case TargetKind::compiled: {
        compiled_ = find_compiled();
        if (!compiled_) return false;
        // Its model is the document: parameters, inputs and expectations are checked against it,
        // and versions switched to run with the states of its manual sections, as on the robot.
        document_ = compiled_->document_ptr();
        compiled_states_ = compiled_->states_with(registry_);
        load_library(nullptr);
        if (failed()) return false;
        behavior_ = build_document(*document_, test_.parameters, true);
        break;
      }
    }
    if (failed() || !behavior_) return false;
    // Documents to switch to are read and checked before anything runs.
    for (const auto& step : test_.script) {
      if (step.action != ActionKind::switch_to) continue;
      if (auto d = load(step.file, step.where)) switch_documents_.emplace(step.file.string(), std::move(d));
    }
    check_expectations();
    return !failed();
  }

  std::shared_ptr<const model::Document> load(const std::filesystem::path& file, Location where) {
    model::ParseResult parsed = model::load_document(file);
    if (!parsed.ok()) {
      for (auto& d : parsed.diagnostics) {
        if (d.code == "file-unreadable") {
          error("file-unreadable", "the behavior document " + file.string() + " cannot be read: " + d.message, where);
        } else {
          result_.diagnostics.push_back(std::move(d));
        }
      }
      return nullptr;
    }
    return std::make_shared<const model::Document>(std::move(parsed.document));
  }

  /// The documents of embedded behaviors: those beside `document` (when it is a file), then `library:`.
  void load_library(const model::Document* document) {
    if (document) {
      const auto dir = std::filesystem::path(document->file).parent_path();
      (void)library_.load_directory(dir.empty() ? "." : dir);
    }
    for (const auto& d : test_.library) {
      std::error_code ec;
      if (!std::filesystem::is_directory(d, ec)) {
        error("file-unreadable", "the library directory " + d.string() + " does not exist", test_.where);
        continue;
      }
      (void)library_.load_directory(d);
    }
  }

  /// The state library documents are checked and built with: with the states of the compiled
  /// behavior's manual sections when the test runs one.
  [[nodiscard]] const StateRegistry& states() const { return compiled_states_ ? *compiled_states_ : registry_; }

  /// The compiled behavior `run: compiled:` names; nullptr (and the error) when there is none.
  std::shared_ptr<const codegen::CompiledBehavior> find_compiled() {
    const Target& t = test_.target;
    const auto& compiled = options_.compiled;
    if (compiled) {
      if (auto b = compiled->find(t.name)) return b;
    }
    const auto names = compiled ? compiled->names() : std::vector<std::string>{};
    if (names.empty()) {
      error("behavior-unknown",
            "there is no compiled behavior '" + t.name +
                "': no behavior plugin is loaded. Build it with tandem_add_behavior() and give its file or "
                "directory with 'tandem test --behavior-path' (or " +
                codegen::behavior_path_variable + ")",
            t.where);
      return nullptr;
    }
    const std::string best = closest(t.name, names);
    error("behavior-unknown",
          "there is no compiled behavior '" + t.name + "'" + (best.empty() ? "" : ": did you mean '" + best + "'?") +
              " (compiled behaviors on the behavior path: " + clip(list(names), 300) + ")",
          t.where);
    return nullptr;
  }

  [[nodiscard]] bool checked(const model::Document& document) {
    const auto diagnostics = model::check(document, states(), library_.resolver(), {.warnings = false});
    for (const auto& d : diagnostics) result_.diagnostics.push_back(d);
    return !model::has_errors(diagnostics);
  }

  static Location where_of(const std::vector<Assignment>& values, Location otherwise) {
    return values.empty() ? otherwise : values.front().where;
  }

  /// The parameter values the test gives `who`, against what it declares: each mistake where it is
  /// written, with the checker's codes. Returns false when there is one.
  bool check_parameters(const std::vector<ParameterSpec>& declared, const std::string& who,
                        const std::vector<Assignment>& given, Location where) {
    bool ok = true;
    std::vector<std::string> names;
    for (const auto& p : declared) names.push_back(p.name);
    for (const auto& g : given) {
      const auto it =
          std::find_if(declared.begin(), declared.end(), [&](const ParameterSpec& p) { return p.name == g.name; });
      if (it == declared.end()) {
        const std::string best = closest(g.name, names);
        error("parameter-unknown",
              who + " has no parameter '" + g.name + "'" +
                  (!best.empty()   ? ": did you mean '" + best + "'?"
                   : names.empty() ? ": it takes no parameters"
                                   : " (its parameters: " + list(names) + ")"),
              g.where);
        ok = false;
      } else if (auto why = parameter_mismatch(*it, g.value)) {
        error("parameter-mismatch", who + ": parameter '" + g.name + "' " + *why, g.where);
        ok = false;
      }
    }
    for (const auto& p : declared) {
      const bool given_here =
          std::any_of(given.begin(), given.end(), [&](const Assignment& g) { return g.name == p.name; });
      if (!given_here && !p.default_value) {
        error("parameter-missing",
              who + ": parameter '" + p.name + "' has no value and no default: give it one under 'parameters:'", where);
        ok = false;
      }
    }
    return ok;
  }

  std::unique_ptr<Behavior> build_state() {
    const Target& t = test_.target;
    const auto implementation = registry_.find(t.name);
    if (!implementation) {
      const auto names = registry_.names();
      const std::string best = closest(t.name, names);
      error("implementation-unknown",
            "the state library has no implementation '" + t.name + "'" +
                (best.empty() ? " (see 'tandem states')" : ": did you mean '" + best + "'?"),
            t.where);
      return nullptr;
    }
    if (!check_parameters(implementation->spec.parameters, "state '" + t.name + "'", test_.parameters, t.where)) {
      return nullptr;
    }
    Parameters given;
    for (const auto& p : test_.parameters) given.set(p.name, p.value);
    StateSpec spec;
    Parameters resolved;
    try {
      resolved = Parameters::resolve("state '" + t.name + "'", implementation->spec, given);
      spec = implementation->instance_spec(resolved);
    } catch (const std::exception& e) {
      // The values fit their declarations, but the state does not take them together.
      error("instance-rejected", e.what(), where_of(test_.parameters, t.where));
      return nullptr;
    }
    std::vector<std::string> outcomes = spec.outcomes, inputs, outputs;
    for (const auto& k : spec.input_keys) inputs.push_back(k.name);
    for (const auto& k : spec.output_keys) outputs.push_back(k.name);
    Options options;
    for (const auto& o : outcomes) options.transitions.emplace_back(o, o);
    for (const auto& g : t.guards) {
      if (std::find(outcomes.begin(), outcomes.end(), g.outcome) == outcomes.end()) {
        error("bad-value",
              "'" + g.outcome + "' is not an outcome of " + t.name + " (its outcomes: " + list(outcomes) + ")",
              g.where);
      }
      options.autonomy.emplace_back(g.outcome, g.level);
    }
    if (t.rate_hz) options.rate_hz = *t.rate_hz;
    std::vector<std::pair<std::string, Value>> values;
    for (const auto& in : test_.inputs) {
      if (std::find(inputs.begin(), inputs.end(), in.name) == inputs.end()) {
        error("input-unknown",
              "'" + in.name + "' is not an input key of " + t.name + " (its input keys: " + list(inputs) + ")",
              in.where);
      }
      values.emplace_back(in.name, in.value);
    }
    if (failed()) return nullptr;
    try {
      auto root = StateMachineBuilder()
                      .outcomes(outcomes)
                      .input_keys(inputs)
                      .output_keys(outputs)
                      .add(t.name, implementation, resolved, std::move(options))
                      .build();
      if (!substitute(*root, true, nullptr)) return nullptr;
      return std::make_unique<Behavior>(
          std::move(root), BehaviorOptions{.name = t.name, .autonomy = test_.autonomy, .inputs = std::move(values)});
    } catch (const std::exception& e) {
      error("build-failed", e.what(), t.where);
      return nullptr;
    }
  }

  /// Builds `document` with its substitutes. `first`: the behavior the test starts (its inputs,
  /// its diagnostics); else a version to switch to, whose problems are returned in `why`.
  std::unique_ptr<Behavior> build_document(const model::Document& document, const std::vector<Assignment>& parameters,
                                           bool first, std::string* why = nullptr) {
    const Location where = first ? test_.target.where : Location{};
    std::vector<std::pair<std::string, Value>> values;
    for (const auto& p : parameters) values.emplace_back(p.name, p.value);
    if (first) {
      std::vector<ParameterSpec> declared;
      for (const auto& p : document.parameters) declared.push_back(p.spec());
      if (!check_parameters(declared, "behavior '" + document.name + "'", parameters, where)) return nullptr;
    }
    try {
      (void)model::resolve_behavior_parameters(document, values);
    } catch (const std::exception& e) {
      if (why) *why = e.what();
      if (first) error("parameter-mismatch", e.what(), where_of(parameters, where));
      return nullptr;
    }
    std::vector<std::pair<std::string, Value>> inputs;
    const bool compiled = first && compiled_;
    if (first) {
      // A compiled behavior's model is checked where it is built, with the states of its plugin.
      if (!compiled && !checked(document)) return nullptr;
      for (const auto& in : test_.inputs) {
        const bool declared = std::any_of(document.interface.input_keys.begin(), document.interface.input_keys.end(),
                                          [&](const model::Name& n) { return n.text == in.name; }) ||
                              std::any_of(document.userdata.begin(), document.userdata.end(),
                                          [&](const model::UserdataEntry& u) { return u.key == in.name; });
        if (!declared) {
          error("input-unknown",
                "behavior '" + document.name + "' has no input key '" + in.name +
                    "': inputs are its input keys and the keys of its default userdata",
                in.where);
        }
        inputs.emplace_back(in.name, in.value);
      }
      if (failed()) return nullptr;
    }
    try {
      if (compiled) return build_compiled(std::move(values), std::move(inputs));
      auto root = model::build_container(document, states(), library_.resolver(), values);
      if (!substitute(*root, first, why)) return nullptr;
      return std::make_unique<Behavior>(std::move(root),
                                        BehaviorOptions{.name = document.name,
                                                        .autonomy = first ? test_.autonomy : behavior_->autonomy(),
                                                        .inputs = std::move(inputs)});
    } catch (const std::exception& e) {
      if (why) *why = e.what();
      if (first) error("build-failed", e.what(), where);
      return nullptr;
    }
  }

  /// The compiled behavior the test starts, its substitutes put in before it is assembled. Throws
  /// what the build throws (its manual creation section refusing the parameters, a failed check).
  std::unique_ptr<Behavior> build_compiled(std::vector<std::pair<std::string, Value>> parameters,
                                           std::vector<std::pair<std::string, Value>> inputs) {
    bool substituted = false;
    auto built = codegen::build_behavior(
        *compiled_, registry_,
        {.build = {.parameters = std::move(parameters), .inputs = std::move(inputs), .autonomy = test_.autonomy},
         .compiled = options_.compiled,
         .documents = library_.resolver(),
         .built = [&](Container& root) { substituted = substitute(root, true, nullptr); }});
    return substituted ? std::move(built) : nullptr;
  }

  /// Puts the substitutes in. For the behavior the test starts (`first`), what does not fit and a
  /// substitute that replaces nothing are errors of the test; for a version to switch to, what
  /// does not fit is said in `why` (a substitute may well replace nothing in it).
  bool substitute(Container& root, bool first, std::string* why) {
    std::vector<bool> used;
    auto diagnostics = detail::apply_substitutes(root, test_.substitutes, test_.file, used, waiting_);
    const bool ok = diagnostics.empty();
    if (!first) {
      if (!ok && why) *why = diagnostics.front().message;
      return ok;
    }
    for (auto& d : diagnostics) result_.diagnostics.push_back(std::move(d));
    const auto paths = detail::state_paths(root);
    for (std::size_t i = 0; i < used.size(); ++i) {
      if (used[i]) continue;
      const Substitute& s = test_.substitutes[i];
      if (!s.path.empty()) {
        const std::string best = closest(s.path, paths);
        error("substitute-unused",
              "there is no state at " + s.path + " to substitute" +
                  (best.empty() ? " (the states: " + clip(list(paths), 300) + ")" : ": did you mean " + best + "?"),
              s.where);
      } else {
        error("substitute-unused", "no state uses implementation '" + s.implementation + "', so nothing is substituted",
              s.where);
      }
    }
    return ok && !failed();
  }

  void check_expectations() {
    const Container& root = behavior_->root();
    const Expectation& x = test_.expect;
    const std::string what =
        test_.target.kind == TargetKind::state ? test_.target.name : "behavior '" + behavior_->name() + "'";
    if (!x.outcome.empty() && !root.outcome_index(x.outcome)) {
      error("bad-value",
            quoted(x.outcome) + " is not an outcome of " + what + " (its outcomes: " + list(root.outcomes()) + ")",
            x.status_where);
    }
    for (const auto& o : x.outputs) {
      const auto& keys = root.output_keys();
      if (std::find(keys.begin(), keys.end(), o.key) == keys.end()) {
        error("bad-value",
              quoted(o.key) + " is not an output key of " + what + " (its output keys: " + list(keys) + ")", o.where);
      }
    }
  }

  // ---- running ----

  void execute() {
    behavior_->add_observer(tracker_);
    behavior_->start(clock_.now());
    const Time limit = test_.time_limit;
    std::size_t same_instant = 0;
    Time last = clock_.now();
    while (behavior_->running()) {
      const Time now = clock_.now();
      while (next_step_ < test_.script.size()) {
        const auto due = step_due();
        if (!due || *due > now) break;
        apply_step(now);
      }
      if (!behavior_->running()) break;
      (void)behavior_->tick(now);
      ++result_.ticks;
      if (!behavior_->running()) break;
      Time wake = behavior_->next_due();
      if (next_step_ < test_.script.size()) {
        if (const auto due = step_due()) wake = std::min(wake, std::max(*due, now));
      }
      if (wake == Time::max() || waits_for_operator()) {
        stop_ = Stop::rest;
        break;
      }
      if (wake > limit) {
        clock_.sleep_until(limit);
        stop_ = Stop::limit;
        break;
      }
      same_instant = wake <= last ? same_instant + 1 : 0;
      if (same_instant > options_.max_ticks_per_instant) {
        stop_ = Stop::spin;
        break;
      }
      last = std::max(last, wake);
      clock_.sleep_until(wake);
    }
    result_.status = behavior_->status();
    result_.outcome = behavior_->outcome();
    result_.ended = clock_.now();
  }

  /// Whether only an operator who will not come could move the behavior on: no step is left that
  /// could run (the next one waits for an event that no tick will bring), and every active state
  /// waits for an answer or is a substitute that returns nothing. Such a state still ticks at its
  /// rate, so the schedule alone does not say.
  [[nodiscard]] bool waits_for_operator() {
    if (next_step_ < test_.script.size() && step_due()) return false;
    const auto active = behavior_->active_states();
    return !active.empty() && std::all_of(active.begin(), active.end(), [&](const Node* n) {
      return !n->is_container() &&
             (static_cast<const Leaf*>(n)->input_request().has_value() || waiting_->count(n->path()) > 0);
    });
  }

  /// When the next step runs, or nullopt while its event has not happened.
  std::optional<Time> step_due() {
    const OperatorStep& s = test_.script[next_step_];
    if (s.on) {
      if (!fire_at_) {
        const auto& events = result_.events;
        for (; scanned_ < events.size(); ++scanned_) {
          if (matches(*s.on, events[scanned_])) {
            fire_at_ = events[scanned_].time + s.after.value_or(Duration::zero());
            ++scanned_;
            break;
          }
        }
      }
      return fire_at_;
    }
    if (s.at) return std::max(*s.at, armed_at_);
    return armed_at_ + s.after.value_or(Duration::zero());
  }

  void note(Time now, std::string line) {
    EventRecord r;
    r.time = now;
    r.message = line;
    r.line = std::move(line);
    result_.events.push_back(std::move(r));
  }

  void apply_step(Time now) {
    const std::size_t index = next_step_++;
    const OperatorStep& s = test_.script[index];
    note(now, "operator: " + describe_step(s) + " (step " + std::to_string(index + 1) + ")");
    applied_.push_back(index);
    const CommandId id = index + 1;
    const auto submit = [&](auto action) { behavior_->submit(Command{id, std::move(action)}); };
    switch (s.action) {
      case ActionKind::confirm: submit(command::Confirm{s.path, s.outcome}); break;
      case ActionKind::force: submit(command::Force{s.outcome, s.path}); break;
      case ActionKind::autonomy: submit(command::SetAutonomy{s.level}); break;
      case ActionKind::lock: submit(command::Lock{s.path}); break;
      case ActionKind::unlock: submit(command::Unlock{s.path}); break;
      case ActionKind::pause: submit(command::Pause{}); break;
      case ActionKind::resume: submit(command::Resume{}); break;
      case ActionKind::preempt: submit(command::Preempt{}); break;
      case ActionKind::repeat: submit(command::Repeat{s.path}); break;
      case ActionKind::answer: submit(command::AnswerInput{s.path, s.value}); break;
      case ActionKind::breakpoint: submit(command::SetBreakpoint{s.path, s.enabled}); break;
      case ActionKind::switch_to: switch_to(index, now); break;
    }
    armed_at_ = now;
    fire_at_.reset();
    scanned_ = result_.events.size();
  }

  void switch_to(std::size_t index, Time now) {
    const OperatorStep& s = test_.script[index];
    // Commands given before the switch at this boundary apply first.
    if (behavior_->has_pending_commands()) {
      (void)behavior_->tick(now);
      ++result_.ticks;
    }
    const auto refuse = [&](const std::string& why) {
      note(now, "switch refused: " + why);
      answers_[index] = {false, why, result_.events.size() - 1};
    };
    if (!behavior_->running())
      return refuse("the behavior has ended (" + std::string(to_string(behavior_->status())) + ")");
    const auto it = switch_documents_.find(s.file.string());
    if (it == switch_documents_.end()) return refuse("the document " + s.file.string() + " does not read");
    std::string why;
    auto next = build_document(*it->second, s.parameters, false, &why);
    if (!next) return refuse("the new version cannot be built: " + why);
    next->add_observer(tracker_);
    if (const auto refusal = switch_behavior(*behavior_, *next)) {
      return refuse(refusal->condition + (refusal->path.empty() ? "" : " " + refusal->path) + ": " + refusal->message);
    }
    note(now, "switched to '" + next->name() + "' (" + s.file.string() + ")");
    answers_[index] = {true, {}, result_.events.size() - 1};
    retired_.push_back(std::move(behavior_));
    behavior_ = std::move(next);
  }

  // ---- comparing ----

  /// event_line() of the events from `first` to `last` (exclusive), at most 2 * context of them.
  /// The line of event `focus` is marked with '>'.
  [[nodiscard]] std::vector<std::string> lines(std::size_t first, std::size_t last,
                                               std::size_t focus = static_cast<std::size_t>(-1)) const {
    std::vector<std::string> out;
    last = std::min(last, result_.events.size());
    for (std::size_t i = first; i < last; ++i)
      out.push_back((i == focus ? "> " : "  ") + event_line(result_.events[i]));
    return out;
  }
  [[nodiscard]] std::vector<std::string> around(std::size_t i) const {
    const std::size_t n = options_.context_events;
    return lines(i > n ? i - n : 0, i + n + 1, i);
  }
  [[nodiscard]] std::vector<std::string> last_events() const {
    const std::size_t size = result_.events.size(), n = 2 * options_.context_events;
    return lines(size > n ? size - n : 0, size);
  }

  void differ(std::string what, std::string expected, std::string actual, Location where,
              std::vector<std::string> context) {
    result_.differences.push_back({std::move(what), std::move(expected), std::move(actual), where, std::move(context)});
  }

  /// What the run came to, in words: "finished with 'done'", "failed: ...", "waiting ...".
  [[nodiscard]] std::string how_it_ended() const {
    switch (behavior_->status()) {
      case BehaviorStatus::finished:
        return "finished with " + quoted(behavior_->outcome()) + " at " + seconds(result_.ended);
      case BehaviorStatus::failed: return "failed at " + seconds(result_.ended) + ": " + behavior_->failure();
      case BehaviorStatus::preempted: return "preempted at " + seconds(result_.ended);
      default: break;
    }
    std::string state;
    for (const Node* n : behavior_->active_states()) {
      std::string s = n->path();
      if (n->requested()) s += " requests " + quoted(n->outcomes()[n->requested().index()]);
      if (n->held()) s += " holds " + quoted(n->outcomes()[n->held().index()]);
      if (n->locked()) s += " (locked)";
      if (!n->is_container() && static_cast<const Leaf*>(n)->input_request()) s += " waits for input";
      if (waiting_->count(n->path())) s += " (a substitute that returns nothing)";
      state += (state.empty() ? "" : ", ") + s;
    }
    if (behavior_->paused()) state += (state.empty() ? "" : ", ") + std::string("paused");
    switch (stop_) {
      case Stop::limit:
        return "still running at the time limit of " + seconds(test_.time_limit) + " (active: " + state + ")";
      case Stop::spin:
        return "ticked more than " + std::to_string(options_.max_ticks_per_instant) + " times at " +
               seconds(result_.ended) +
               " without letting time pass (a tick rate above 1e9 per second?); active: " + state;
      case Stop::rest:
      case Stop::none: break;
    }
    return "waiting at " + seconds(result_.ended) +
           " with nothing scheduled and no operator step left to move it on (active: " + state + ")";
  }

  void evaluate() {
    // The operator's steps first: a refused step is often why the rest went another way.
    evaluate_script();
    const Expectation& x = test_.expect;
    const BehaviorStatus status = behavior_->status();
    const bool running = status == BehaviorStatus::running;
    const bool status_ok = (x.status == ExpectedStatus::finished && status == BehaviorStatus::finished) ||
                           (x.status == ExpectedStatus::failed && status == BehaviorStatus::failed) ||
                           (x.status == ExpectedStatus::preempted && status == BehaviorStatus::preempted) ||
                           (x.status == ExpectedStatus::running && running && stop_ != Stop::spin);
    if (!status_ok) {
      std::string expected(to_string(x.status));
      if (x.status == ExpectedStatus::finished && !x.outcome.empty()) expected += " with " + quoted(x.outcome);
      differ("status", expected, how_it_ended(), x.status_where, last_events());
    } else if (x.status == ExpectedStatus::finished && !x.outcome.empty() && behavior_->outcome() != x.outcome) {
      differ("outcome", quoted(x.outcome), quoted(behavior_->outcome()) + " at " + seconds(result_.ended),
             x.status_where, last_events());
    } else if (x.status == ExpectedStatus::failed && behavior_->failure().find(x.failure) == std::string::npos) {
      differ("failure", "a failure saying " + quoted(x.failure), quoted(behavior_->failure()), x.status_where,
             last_events());
    }

    const Userdata& userdata = behavior_->root().userdata();
    for (const auto& o : x.outputs) {
      const Value* actual = userdata.get(o.key);
      const bool ok = actual ? close_enough(o.value, *actual, o.tolerance) : o.value.is_null();
      if (ok) continue;
      std::string expected = o.value.dump();
      if (o.tolerance > 0) expected += " (within " + Value(o.tolerance).dump() + ")";
      differ("output " + quoted(o.key), expected, actual ? actual->dump() : "no value", o.where, last_events());
    }

    evaluate_events();
  }

  void evaluate_events() {
    const auto& patterns = test_.expect.events;
    const auto& events = result_.events;
    std::size_t at = 0;
    std::optional<std::size_t> last_match;
    for (std::size_t p = 0; p < patterns.size(); ++p) {
      while (at < events.size() && !matches(patterns[p], events[at])) ++at;
      if (at < events.size()) {
        last_match = at++;
        continue;
      }
      const std::size_t from = last_match ? *last_match : 0;
      std::string expected = quoted(patterns[p].text);
      if (last_match) {
        expected += " after '" + events[*last_match].line + "' (" + seconds(events[*last_match].time) + ")";
      }
      std::string actual = "no such event";
      const auto earlier = std::find_if(events.begin(), events.begin() + static_cast<std::ptrdiff_t>(from),
                                        [&](const EventRecord& r) { return matches(patterns[p], r); });
      if (earlier != events.begin() + static_cast<std::ptrdiff_t>(from)) {
        actual += " after it (one came before it, at " + seconds(earlier->time) + ": '" + earlier->line + "')";
      }
      std::vector<std::string> context =
          lines(from, from + 2 * options_.context_events + 1, last_match ? from : static_cast<std::size_t>(-1));
      differ("event " + std::to_string(p + 1) + " of " + std::to_string(patterns.size()), expected, actual,
             patterns[p].where, std::move(context));
      return;  // the ones after it are measured against a sequence that already went another way
    }
  }

  void evaluate_script() {
    // Feedback of the commands, by id.
    for (std::size_t i = 0; i < result_.events.size(); ++i) {
      const EventRecord& e = result_.events[i];
      if (e.kind == EventKind::feedback && e.command > 0 && e.command <= test_.script.size()) {
        answers_.try_emplace(static_cast<std::size_t>(e.command - 1), Answer{e.accepted, e.message, i});
      }
    }
    for (const std::size_t index : applied_) {
      const OperatorStep& s = test_.script[index];
      const std::string what = "operator step " + std::to_string(index + 1) + " (" + describe_step(s) + ")";
      const auto it = answers_.find(index);
      if (it == answers_.end()) {
        differ(what, "an answer", "none: the behavior ended before it applied", s.where, last_events());
        continue;
      }
      const Answer& a = it->second;
      if (s.refused) {
        if (a.accepted) {
          differ(what, s.refused->empty() ? "refused" : "refused saying " + quoted(*s.refused), "accepted", s.where,
                 around(a.event));
        } else if (a.message.find(*s.refused) == std::string::npos) {
          differ(what, "refused saying " + quoted(*s.refused), "refused saying " + quoted(a.message), s.where,
                 around(a.event));
        }
      } else if (!a.accepted) {
        differ(what, "accepted", "refused: " + a.message, s.where, around(a.event));
      }
    }
    if (next_step_ < test_.script.size()) {
      const OperatorStep& s = test_.script[next_step_];
      differ("operator step " + std::to_string(next_step_ + 1) + " (" + describe_step(s) + ")",
             "to run (" + describe_trigger(s) + ")", "it never ran: the run " + how_it_ended(), s.where, last_events());
    }
  }

  enum class Stop : std::uint8_t { none, rest, limit, spin };

  const TestFile& test_;
  const StateRegistry& registry_;
  const RunOptions& options_;
  TestResult result_;
  Tracker tracker_;  // before the behaviors: it outlives them
  SimulatedClock clock_;
  model::BehaviorSet library_;
  std::shared_ptr<const codegen::CompiledBehavior> compiled_;  // keeps its plugin loaded
  std::optional<StateRegistry> compiled_states_;
  std::shared_ptr<const model::Document> document_;
  std::map<std::string, std::shared_ptr<const model::Document>> switch_documents_;
  std::shared_ptr<detail::Waiting> waiting_ = std::make_shared<detail::Waiting>();  // shared with the substitutes
  std::vector<std::unique_ptr<Behavior>> retired_;                                  // versions switched away from
  std::unique_ptr<Behavior> behavior_;
  std::size_t next_step_ = 0;
  Time armed_at_{};
  std::optional<Time> fire_at_;
  std::size_t scanned_ = 0;
  std::vector<std::size_t> applied_;
  std::map<std::size_t, Answer> answers_;
  Stop stop_ = Stop::none;
};

std::string escape_xml(std::string_view text, bool attribute) {
  std::string out;
  out.reserve(text.size());
  for (const char c : text) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += attribute ? "&quot;" : "\""; break;
      case '\n': out += attribute ? "&#10;" : "\n"; break;
      case '\t':
      case '\r': out += c; break;
      default:
        // Control characters are not allowed in XML 1.0, not even escaped.
        if (static_cast<unsigned char>(c) >= 0x20) out += c;
        break;
    }
  }
  return out;
}

std::string first_line(const std::string& text) {
  return text.substr(0, text.find('\n'));
}

std::string difference_line(const TestResult& r, const Difference& d) {
  std::string out;
  if (!r.file.empty()) out += r.file + ":";
  if (d.where.known()) out += std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ":";
  if (!out.empty()) out += " ";
  return out + d.what + ": expected " + d.expected + ", got " + d.actual;
}

}  // namespace

std::string_view to_string(Verdict verdict) noexcept {
  switch (verdict) {
    case Verdict::passed: return "passed";
    case Verdict::failed: return "failed";
    case Verdict::error: return "error";
  }
  return "error";
}

EventRecord record_event(const Event& e) {
  EventRecord r;
  r.kind = e.kind;
  r.time = e.time;
  r.path = std::string(e.path);
  r.outcome = std::string(e.outcome_name);
  r.message = std::string(e.message);
  r.level = e.autonomy;
  r.severity = e.severity;
  r.accepted = e.accepted;
  r.command = e.command;
  if (e.data) r.data = *e.data;
  const std::string outcome = r.outcome.empty() ? "" : " " + r.outcome;
  switch (e.kind) {
    case EventKind::behavior_started: r.line = "started " + r.message; break;
    case EventKind::behavior_finished: r.line = "finished" + outcome; break;
    case EventKind::behavior_failed: r.line = "failed " + r.path + ": " + r.message; break;
    case EventKind::behavior_preempted: r.line = "preempted"; break;
    case EventKind::entered: r.line = "entered " + r.path; break;
    case EventKind::exited: r.line = "exited " + r.path + outcome; break;
    case EventKind::outcome_requested:
      r.line = "requested " + r.path + outcome + " (requires " + std::string(to_string(e.autonomy)) + ")";
      break;
    case EventKind::request_withdrawn: r.line = "withdrawn " + r.path; break;
    case EventKind::outcome_held: r.line = "held " + r.path + outcome; break;
    case EventKind::paused: r.line = "paused"; break;
    case EventKind::resumed: r.line = "resumed"; break;
    case EventKind::locked: r.line = "locked " + r.path; break;
    case EventKind::unlocked: r.line = "unlocked " + r.path; break;
    case EventKind::autonomy_changed: r.line = "autonomy " + std::string(to_string(e.autonomy)); break;
    case EventKind::feedback:
      r.line = "feedback " + r.outcome + " #" + std::to_string(e.command) + (e.accepted ? " accepted" : " refused") +
               (e.accepted || r.message.empty() ? "" : ": " + r.message);
      break;
    case EventKind::log: r.line = "log " + std::string(to_string(e.severity)) + " " + r.path + ": " + r.message; break;
    case EventKind::input_requested:
      r.line = "input " + r.path + (r.data ? " " + clip(r.data->dump(), 120) : "");
      break;
    case EventKind::telemetry:
      r.line = "telemetry " + r.message + (r.data ? " " + clip(r.data->dump(), 120) : "");
      break;
  }
  return r;
}

bool matches(const EventPattern& p, const EventRecord& r) {
  if (!r.kind || *r.kind != p.kind) return false;
  if (!p.path.empty() && p.path != r.path) return false;
  if (!p.outcome.empty() && p.outcome != r.outcome) return false;
  if (!p.message.empty() && r.message.find(p.message) == std::string::npos) return false;
  if (p.level && *p.level != r.level) return false;
  if (p.severity && *p.severity != r.severity) return false;
  if (p.accepted && *p.accepted != r.accepted) return false;
  if (p.at && *p.at != r.time) return false;
  if (p.data && (!r.data || !contains(*r.data, *p.data))) return false;
  return true;
}

std::string event_line(const EventRecord& r) {
  char time[32];
  std::snprintf(time, sizeof time, "%10.3f s  ", std::chrono::duration<double>(r.time).count());
  return time + r.line;
}

TestResult run_test(const TestFile& test, const StateRegistry& registry, const RunOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  TestResult result;
  try {
    result = Session(test, registry, options).run();
  } catch (const std::exception& e) {
    // Nothing a test does takes the runner down: what escaped is reported as the test's error.
    result.name = test.name;
    result.file = test.file;
    result.verdict = Verdict::error;
    result.diagnostics.push_back(
        {Severity::error, "internal", std::string("the test could not run: ") + e.what(), {}, test.file, test.where});
  }
  result.wall = std::chrono::steady_clock::now() - start;
  return result;
}

TestResult invalid_test(const TestParse& parse) {
  TestResult r;
  r.name = parse.test.name;
  r.file = parse.test.file;
  r.verdict = Verdict::error;
  r.diagnostics = parse.diagnostics;
  return r;
}

std::string format_result(const TestResult& r) {
  std::string out;
  switch (r.verdict) {
    case Verdict::passed: out = "PASS  "; break;
    case Verdict::failed: out = "FAIL  "; break;
    case Verdict::error: out = "ERROR "; break;
  }
  out += r.name + "  (" + r.file;
  if (r.verdict != Verdict::error) out += ", " + seconds(r.ended) + " simulated";
  out += ")\n";
  for (const auto& d : r.differences) {
    out += "  " + difference_line(r, d) + "\n";
    if (d.context.empty()) continue;
    out += "    events around it:\n";
    for (const auto& line : d.context) out += "    " + line + "\n";
  }
  for (const auto& d : r.diagnostics) out += "  " + model::format(d) + "\n";
  return out;
}

std::string junit_xml(const std::vector<TestResult>& results, const std::string& suite) {
  std::size_t failures = 0, errors = 0;
  double total = 0;
  for (const auto& r : results) {
    failures += r.verdict == Verdict::failed ? 1 : 0;
    errors += r.verdict == Verdict::error ? 1 : 0;
    total += std::chrono::duration<double>(r.wall).count();
  }
  const auto number = [](double seconds) {
    char buffer[32];
    std::snprintf(buffer, sizeof buffer, "%.6f", seconds);
    return std::string(buffer);
  };
  std::string out = "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  const std::string counts = " tests=\"" + std::to_string(results.size()) + "\" failures=\"" +
                             std::to_string(failures) + "\" errors=\"" + std::to_string(errors) + "\" time=\"" +
                             number(total) + "\"";
  out += "<testsuites" + counts + ">\n";
  out += "  <testsuite name=\"" + escape_xml(suite, true) + "\"" + counts + ">\n";
  for (const auto& r : results) {
    std::string classname = std::filesystem::path(r.file).parent_path().string();
    std::replace(classname.begin(), classname.end(), '/', '.');
    classname.erase(0, classname.find_first_not_of('.'));
    out += "    <testcase name=\"" + escape_xml(r.name, true) + "\" classname=\"" + escape_xml(classname, true) +
           "\" file=\"" + escape_xml(r.file, true) + "\" time=\"" +
           number(std::chrono::duration<double>(r.wall).count()) + "\">\n";
    if (r.verdict != Verdict::passed) {
      const std::string report = format_result(r);
      const std::string body = report.substr(report.find('\n') + 1);
      const char* tag = r.verdict == Verdict::failed ? "failure" : "error";
      std::string message = first_line(body.empty() ? report : body);
      message.erase(0, message.find_first_not_of(' '));
      out += "      <" + std::string(tag) + " message=\"" + escape_xml(message, true) + "\" type=\"" +
             std::string(to_string(r.verdict)) + "\">" + escape_xml(body, false) + "</" + tag + ">\n";
    }
    if (r.verdict == Verdict::failed) {
      std::string events;
      for (const auto& e : r.events) events += event_line(e) + "\n";
      out += "      <system-out>" + escape_xml(events, false) + "</system-out>\n";
    }
    out += "    </testcase>\n";
  }
  out += "  </testsuite>\n</testsuites>\n";
  return out;
}

}  // namespace tandem::testing
