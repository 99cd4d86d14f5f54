#include "tandem/sim/operator_script.hpp"

#include "tandem/sim/yaml.hpp"

namespace tandem::sim {

using namespace yaml;

std::string_view to_string(Action::Kind kind) noexcept {
  switch (kind) {
    case Action::Kind::autonomy: return "autonomy";
    case Action::Kind::confirm: return "confirm";
    case Action::Kind::force: return "force";
    case Action::Kind::lock: return "lock";
    case Action::Kind::unlock: return "unlock";
    case Action::Kind::switch_: return "switch";
    case Action::Kind::pause: return "pause";
    case Action::Kind::resume: return "resume";
    case Action::Kind::preempt: return "preempt";
    case Action::Kind::wait: return "wait";
  }
  return "?";
}

namespace {

std::string state_path(const Yaml& y, const std::string& what) {
  std::string p = text_of(y, what);
  if (p.empty() || p[0] != '/')
    fail(y.place, what + " is a state's path, starting with '/' (/cp3/go), not '" + p + "'");
  return p;
}

Trigger read_trigger(const Yaml& when) {
  mapping(when, "'when'");
  only(when, {"entered", "request", "transition", "outcome", "log", "time", "finished"}, "'when'");
  Trigger t;
  int kinds = 0;
  if (const Yaml* v = field(when, "entered")) {
    t.kind = Trigger::Kind::entered;
    t.state = state_path(*v, "'entered'");
    ++kinds;
  }
  if (const Yaml* v = field(when, "request")) {
    t.kind = Trigger::Kind::request;
    t.state = state_path(*v, "'request'");
    ++kinds;
  }
  if (const Yaml* v = field(when, "transition")) {
    t.kind = Trigger::Kind::transition;
    t.state = state_path(*v, "'transition'");
    ++kinds;
  }
  if (const Yaml* v = field(when, "log")) {
    t.kind = Trigger::Kind::log;
    t.text = text_of(*v, "'log'");
    ++kinds;
  }
  if (const Yaml* v = field(when, "time")) {
    t.kind = Trigger::Kind::time;
    t.time = number(*v, "'time'");
    ++kinds;
  }
  if (const Yaml* v = field(when, "finished")) {
    t.kind = Trigger::Kind::finished;
    t.outcome = v->kind == Yaml::Kind::null ? std::string() : name(*v, "'finished'");
    ++kinds;
  }
  if (kinds != 1) {
    fail(when.place,
         "'when' waits for one thing: entered: PATH, request: PATH, transition: PATH (each with an optional "
         "outcome: NAME), log: TEXT, time: SECONDS or finished: OUTCOME");
  }
  if (const Yaml* v = field(when, "outcome")) {
    if (t.kind != Trigger::Kind::request && t.kind != Trigger::Kind::transition) {
      fail(v->place, "'outcome' goes with 'request' or 'transition'");
    }
    t.outcome = name(*v, "'outcome'");
  }
  return t;
}

Action read_action(const Yaml& item, const std::filesystem::path& dir) {
  Action a;
  a.place = item.place;
  if (item.kind == Yaml::Kind::scalar) {  // the actions without arguments
    const std::string word = item.text;
    if (word == "pause")
      a.kind = Action::Kind::pause;
    else if (word == "resume")
      a.kind = Action::Kind::resume;
    else if (word == "preempt")
      a.kind = Action::Kind::preempt;
    else if (word == "confirm")
      a.kind = Action::Kind::confirm;
    else
      fail(item.place, "unknown action '" + word + "' (pause, resume, preempt, confirm, or one of KEY: VALUE)");
    return a;
  }
  const Yaml& m = mapping(item, "an action");
  if (m.fields.size() != 1 && !(field(m, "force") || field(m, "confirm"))) {
    fail(m.place, "an action is one KEY: VALUE (autonomy, confirm, force, lock, unlock, switch, wait)");
  }
  const auto& [key, value] = m.fields.front();
  const std::string& k = key.text;
  if (k == "autonomy") {
    a.kind = Action::Kind::autonomy;
    const auto level = parse_autonomy(text_of(value, "'autonomy'"));
    if (!level) fail(value.place, "'autonomy' is off, low, high or full, not '" + value.text + "'");
    a.level = *level;
  } else if (k == "lock" || k == "unlock") {
    a.kind = k == "lock" ? Action::Kind::lock : Action::Kind::unlock;
    a.path = value.kind == Yaml::Kind::null ? std::string() : state_path(value, "'" + k + "'");
  } else if (k == "confirm" || k == "force") {
    a.kind = k == "confirm" ? Action::Kind::confirm : Action::Kind::force;
    only(m, {"confirm", "force", "outcome"}, "'" + k + "'");
    a.path = value.kind == Yaml::Kind::null ? std::string() : state_path(value, "'" + k + "'");
    if (const Yaml* o = field(m, "outcome")) a.outcome = name(*o, "'outcome'");
    if (a.kind == Action::Kind::force && a.outcome.empty()) fail(m.place, "'force' needs 'outcome: NAME'");
  } else if (k == "switch") {
    a.kind = Action::Kind::switch_;
    a.file = dir / text_of(value, "'switch'");
  } else if (k == "wait") {
    a.kind = Action::Kind::wait;
    a.seconds = number(value, "'wait'");
  } else {
    fail(key.place, "unknown action '" + k +
                        "' (autonomy, confirm, force, lock, unlock, switch, wait, pause, "
                        "resume, preempt)");
  }
  return a;
}

}  // namespace

OperatorScript parse_operator_script(std::string_view text, const std::filesystem::path& file) {
  const Yaml root = read_yaml(text, file.string());
  mapping(root, "an operator script");
  only(root, {"format", "name", "mission", "site", "timeline", "autonomy", "time_scale", "steps", "expect"},
       "an operator script");
  check_format(root, "an operator script");
  const std::filesystem::path dir = file.parent_path();
  OperatorScript s;
  s.file = file.string();
  s.name = field(root, "name") ? text_of(*field(root, "name"), "'name'") : file.filename().string();
  s.mission = dir / text_of(required(root, "mission", "an operator script"), "'mission'");
  if (const Yaml* v = field(root, "site")) s.site = dir / text_of(*v, "'site'");
  if (const Yaml* v = field(root, "timeline")) {
    if (v->kind == Yaml::Kind::null) {
      s.no_timeline = true;
    } else {
      s.timeline = dir / text_of(*v, "'timeline'");
    }
  }
  if (const Yaml* v = field(root, "autonomy")) {
    const auto level = parse_autonomy(text_of(*v, "'autonomy'"));
    if (!level) fail(v->place, "'autonomy' is off, low, high or full, not '" + v->text + "'");
    s.autonomy = *level;
  }
  if (const Yaml* v = field(root, "time_scale")) s.time_scale = positive(*v, "'time_scale'");
  if (const Yaml* steps = field(root, "steps")) {
    for (const Yaml& item : sequence(*steps, "'steps'").items) {
      const Yaml& m = mapping(item, "a step");
      only(m, {"label", "event", "robot", "operator", "when", "do"}, "a step");
      Step step;
      step.place = m.place;
      step.label = field(m, "label") ? text_of(*field(m, "label"), "'label'") : std::to_string(s.steps.size() + 1);
      if (const Yaml* v = field(m, "event")) step.event = text_of(*v, "'event'");
      if (const Yaml* v = field(m, "robot")) step.robot = text_of(*v, "'robot'");
      if (const Yaml* v = field(m, "operator")) step.operator_ = text_of(*v, "'operator'");
      step.when = read_trigger(required(m, "when", "a step"));
      if (const Yaml* d = field(m, "do")) {
        for (const Yaml& a : sequence(*d, "'do'").items) step.actions.push_back(read_action(a, dir));
      }
      s.steps.push_back(std::move(step));
    }
  }
  if (const Yaml* e = field(root, "expect")) {
    only(mapping(*e, "'expect'"), {"outcome", "checkpoints", "switches"}, "'expect'");
    if (const Yaml* v = field(*e, "outcome")) s.expect.outcome = name(*v, "'outcome'");
    if (const Yaml* v = field(*e, "switches")) s.expect.switches = static_cast<int>(number(*v, "'switches'"));
    if (const Yaml* v = field(*e, "checkpoints")) {
      for (const auto& [k, status] : mapping(*v, "'checkpoints'").fields) {
        const std::string st = name(status, "a checkpoint's status");
        if (st != "pending" && st != "measured" && st != "skipped" && st != "failed") {
          fail(status.place, "a checkpoint's status is pending, measured, skipped or failed, not '" + st + "'");
        }
        s.expect.checkpoints[k.text] = st;
      }
    }
  }
  return s;
}

OperatorScript load_operator_script(const std::filesystem::path& file) {
  return parse_operator_script(read_text_file(file), file);
}

}  // namespace tandem::sim
