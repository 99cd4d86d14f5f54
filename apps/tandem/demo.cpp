// tandem demo : the paper's example scenario (docs/sim.md). Starts the onboard on the simulated
// site and the operator station as child processes of this program, talking over the real link.
// Interactive: the station serves the browser UI until Ctrl-C. Headless (--headless --operator
// FILE): a scripted operator connects to the station like the UI does, plays its steps, prints the
// timeline of what happened (Fig. 5) and checks the outcome against what the script expects.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <cstring>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <random>
#include <sstream>
#include <thread>

#include "app.hpp"
#include "tandem/link/websocket.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"
#include "tandem/ocs/structure.hpp"
#include "tandem/sim/operator_script.hpp"

extern char** environ;

namespace tandem::app {

namespace {

namespace fs = std::filesystem;
using Seconds = std::chrono::duration<double>;

struct DemoArgs {
  bool headless = false;
  std::string operator_script;
  std::string site = "examples/sim/earthquake_site.yaml";
  std::string timeline = "examples/sim/fig5_timeline.yaml";
  bool no_timeline = false;
  std::string library = "examples/behaviors";
  std::string ui = "ui/dist";
  std::string address = "127.0.0.1";
  int port = 7460;
  double time_scale = 0;  // 0: the script's, else 1 (interactive) or 20 (headless)
  double timeout = 300;
  std::string summary;
  bool keep = false;
};

// ---------------------------------------------------------------------------------------------
// Child processes

fs::path self_path() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? fs::path("tandem") : p;
}

std::string random_token() {
  std::random_device rd;
  std::ostringstream s;
  for (int i = 0; i < 4; ++i) s << std::hex << std::setw(8) << std::setfill('0') << rd();
  return s.str();
}

void write_private(const fs::path& file, const std::string& text) {
  const mode_t old = ::umask(077);
  model::write_file_atomically(file, text);
  ::umask(old);
}

/// A child process of this program, its output in a log file; stopped (SIGTERM, then SIGKILL)
/// when it goes out of scope.
class Child {
public:
  Child(std::string what, const std::vector<std::string>& argv, const std::map<std::string, std::string>& env,
        const fs::path& log)
      : what_(std::move(what)) {
    std::vector<std::string> vars;
    for (char** e = environ; *e; ++e) {
      const std::string v(*e);
      const auto eq = v.find('=');
      if (eq != std::string::npos && env.count(v.substr(0, eq))) continue;
      vars.push_back(v);
    }
    for (const auto& [k, v] : env) {
      if (!v.empty()) vars.push_back(k + "=" + v);
    }
    std::vector<char*> args, envp;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    for (const auto& v : vars) envp.push_back(const_cast<char*>(v.c_str()));
    envp.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0600);
    posix_spawn_file_actions_adddup2(&actions, 1, 2);
    // The child must not inherit the blocked signals of this process (it waits for them itself).
    posix_spawnattr_t attr;
    posix_spawnattr_init(&attr);
    sigset_t none;
    sigemptyset(&none);
    posix_spawnattr_setsigmask(&attr, &none);
    posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK);
    const int rc = posix_spawn(&pid_, argv[0].c_str(), &actions, &attr, args.data(), envp.data());
    posix_spawn_file_actions_destroy(&actions);
    posix_spawnattr_destroy(&attr);
    if (rc != 0) throw Error("cannot start the " + what_ + ": " + std::strerror(rc));
  }
  Child(const Child&) = delete;
  Child& operator=(const Child&) = delete;
  ~Child() { stop(); }

  [[nodiscard]] pid_t pid() const noexcept { return pid_; }
  /// Whether it still runs (false once it exited; `status()` then says how).
  [[nodiscard]] bool alive() {
    if (exited_) return false;
    int st = 0;
    if (::waitpid(pid_, &st, WNOHANG) == pid_) {
      exited_ = true;
      status_ = st;
      return false;
    }
    return true;
  }
  [[nodiscard]] std::string status() const {
    if (!exited_) return "running";
    if (WIFEXITED(status_)) return "exited with " + std::to_string(WEXITSTATUS(status_));
    if (WIFSIGNALED(status_)) return "killed by signal " + std::to_string(WTERMSIG(status_));
    return "ended";
  }
  void stop() {
    if (!alive()) return;
    ::kill(pid_, SIGTERM);
    for (int i = 0; i < 100 && alive(); ++i) std::this_thread::sleep_for(std::chrono::milliseconds(50));
    if (alive()) {
      ::kill(pid_, SIGKILL);
      int st = 0;
      ::waitpid(pid_, &st, 0);
      exited_ = true;
      status_ = st;
    }
  }

private:
  std::string what_;
  pid_t pid_ = -1;
  bool exited_ = false;
  int status_ = 0;
};

/// The port a child wrote to its port file; throws when it ends or takes too long.
std::uint16_t wait_for_port(const fs::path& file, Child& child, const std::string& what, const fs::path& log) {
  for (int i = 0; i < 600; ++i) {
    std::ifstream in(file);
    int port = 0;
    if (in >> port && port > 0) return static_cast<std::uint16_t>(port);
    if (!child.alive()) {
      std::ifstream l(log);
      std::stringstream s;
      s << l.rdbuf();
      throw Error("the " + what + " did not start (" + child.status() + "):\n" + s.str());
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  throw Error("the " + what + " did not say its port within 30 s (log: " + log.string() + ")");
}

// ---------------------------------------------------------------------------------------------
// The scripted operator

/// One row of the timeline (the paper's Fig. 5), and what was seen and done for it.
struct Row {
  double time = 0;
  std::string label, event, robot, operator_;
  std::string seen;              ///< what the robot did, as the operator saw it
  std::string said;              ///< the robot's last warning before it
  std::vector<std::string> did;  ///< the operator's actions and their answers
};

class ScriptedOperator {
public:
  ScriptedOperator(const sim::OperatorScript& script, const StateRegistry& registry, link::ClientOptions station,
                   double timeout)
      : script_(script),
        registry_(registry),
        deadline_(std::chrono::steady_clock::now() +
                  std::chrono::duration_cast<std::chrono::steady_clock::duration>(Seconds(timeout))) {
    mission_ = know(script_.mission);
    for (const auto& step : script_.steps) {
      for (const auto& a : step.actions) {
        if (a.kind == sim::Action::Kind::switch_) (void)know(a.file);
      }
    }
    link::ClientCallbacks cb;
    cb.on_message = [this](link::Message m) { push(Item{std::move(m), {}}); };
    cb.on_refused = [this](const link::Refusal& r) {
      push(Item{link::LogLine{Severity::error, 0, "refused: " + r.reason}, {}});
    };
    station.name = "scripted operator";
    client_ = std::make_unique<link::WebSocketClient>(std::move(station), std::move(cb));
    client_->start();
  }
  ~ScriptedOperator() { client_->stop(); }

  /// Plays the script; returns the problems found (none: the run went as the script expects).
  std::vector<std::string> play() {
    std::vector<std::string> problems;
    try {
      while (!client_->connected()) {
        if (std::chrono::steady_clock::now() > deadline_) throw Error("cannot connect to the station");
        std::this_thread::sleep_for(std::chrono::milliseconds(20));
      }
      const auto& doc = *documents_.at(mission_);
      link::Start start;
      start.behavior = doc.name;
      start.hash = model::document_hash(doc);
      start.revision = link::Document{model::to_json(doc)};
      start.autonomy = script_.autonomy;
      command(std::move(start), "start " + doc.name);
      wait_until([&] { return starts_ > 0 || ended_; }, "the mission to start");
      for (const auto& step : script_.steps) {
        wait_until([&] { return fired(step.when); }, "step " + step.label + " (" + describe(step.when) + ")");
        Row row{site_time_, step.label, step.event, step.robot, step.operator_, seen_, said_, {}};
        for (const auto& a : step.actions) row.did.push_back(act(a));
        rows_.push_back(std::move(row));
      }
      wait_until([&] { return ended_; }, "the mission to end");
      // The last telemetry may still be on its way (it is rate-limited): wait until none came for a
      // second (at most five).
      const auto latest = std::chrono::steady_clock::now() + std::chrono::seconds(5);
      for (auto now = std::chrono::steady_clock::now(); now < latest; now = std::chrono::steady_clock::now()) {
        if (now - last_telemetry_ > std::chrono::seconds(1)) break;
        (void)next(std::min(latest, now + std::chrono::milliseconds(100)));
      }
    } catch (const std::exception& e) {
      problems.push_back(e.what());
    }
    return problems;
  }

  [[nodiscard]] const std::vector<Row>& rows() const { return rows_; }
  [[nodiscard]] const std::optional<std::string>& outcome() const { return outcome_; }
  [[nodiscard]] const std::string& failure() const { return failure_; }
  [[nodiscard]] int starts() const { return starts_; }
  [[nodiscard]] int switches() const { return switches_; }
  [[nodiscard]] const Value& site() const { return site_; }
  [[nodiscard]] const Value& robot() const { return robot_; }
  [[nodiscard]] const std::vector<std::string>& transcript() const { return transcript_; }

private:
  struct Item {
    link::Message message;
    std::optional<link::CommandFeedback> feedback;
  };

  fs::path know(const fs::path& file) {
    const fs::path key = fs::weakly_canonical(file);
    if (documents_.count(key)) return key;
    model::ParseResult parsed = model::load_document(file);
    if (!parsed.ok()) {
      throw Error(parsed.diagnostics.empty() ? file.string() + ": cannot read it"
                                             : model::format(parsed.diagnostics[0]));
    }
    auto doc = std::make_shared<const model::Document>(std::move(parsed.document));
    auto structure = std::make_shared<const ocs::Structure>(ocs::Structure::of(doc, &registry_, model::no_behaviors()));
    structures_[structure->behavior_id()] = structure;
    documents_[key] = doc;
    return key;
  }

  void push(Item item) {
    {
      const std::lock_guard lock(mutex_);
      inbox_.push_back(std::move(item));
    }
    wake_.notify_one();
  }

  /// Takes and follows the next message; false when none came before `until`.
  bool next(std::chrono::steady_clock::time_point until) {
    std::unique_lock lock(mutex_);
    if (!wake_.wait_until(lock, until, [&] { return !inbox_.empty(); })) return false;
    Item item = std::move(inbox_.front());
    inbox_.pop_front();
    lock.unlock();
    if (item.feedback) {
      feedback_[item.feedback->command] = *item.feedback;
    } else {
      follow(item.message);
    }
    return true;
  }

  template <class Pred>
  void wait_until(Pred done, const std::string& what) {
    while (!done()) {
      if (std::chrono::steady_clock::now() > deadline_) throw Error("timed out waiting for " + what);
      if (ended_ && !done()) {
        throw Error("the mission ended (" + (outcome_ ? "outcome " + *outcome_ : "failed: " + failure_) +
                    ") while waiting for " + what);
      }
      (void)next(std::min(deadline_, std::chrono::steady_clock::now() + std::chrono::milliseconds(100)));
    }
  }

  /// Sends a command through the station and waits for its feedback; throws when refused.
  std::string command(link::Message message, const std::string& what) {
    const CommandId id = client_->next_command_id();
    link::set_command_id(message, id);
    client_->send(std::move(message), [this](const link::CommandFeedback& f) { push(Item{link::Paused{}, f}); });
    wait_until([&] { return feedback_.count(id) > 0; }, "the answer to " + what);
    const auto f = feedback_.at(id);
    if (!f.accepted) throw Error(what + ": refused: " + f.reason);
    return what + ": accepted";
  }

  std::string act(const sim::Action& a) {
    using K = sim::Action::Kind;
    switch (a.kind) {
      case K::autonomy: return command(link::SetAutonomy{0, {a.level}}, "autonomy " + std::string(to_string(a.level)));
      case K::confirm: return command(link::Confirm{0, {a.path, a.outcome}}, "confirm " + a.path + " " + a.outcome);
      case K::force: return command(link::Force{0, {a.outcome, a.path}}, "force " + a.path + " " + a.outcome);
      case K::lock: return command(link::Lock{0, {a.path}}, "lock " + a.path);
      case K::unlock: return command(link::Unlock{0, {a.path}}, "unlock " + a.path);
      case K::pause: return command(link::Pause{}, "pause");
      case K::resume: return command(link::Resume{}, "resume");
      case K::preempt: return command(link::Preempt{}, "preempt");
      case K::wait: {
        const auto until = std::chrono::steady_clock::now() +
                           std::chrono::duration_cast<std::chrono::steady_clock::duration>(Seconds(a.seconds));
        while (std::chrono::steady_clock::now() < until) (void)next(until);
        return "waited " + std::to_string(a.seconds) + " s";
      }
      case K::switch_: {
        const auto& doc = *documents_.at(fs::weakly_canonical(a.file));
        link::Switch sw;
        sw.base = running_;
        sw.revision = link::Document{model::to_json(doc)};
        sw.hash = model::document_hash(doc);
        const int before = switches_;
        const std::string what = "switch to " + a.file.filename().string();
        std::string answer = command(std::move(sw), what);
        wait_until([&] { return switches_ > before || !switch_error_.empty(); }, "the switch to " + a.file.string());
        if (!switch_error_.empty()) throw Error(what + ": " + std::exchange(switch_error_, {}));
        return what + ": switched";
      }
    }
    return "?";
  }

  [[nodiscard]] std::string path_of(StateId id) const {
    const auto it = structures_.find(running_);
    return it == structures_.end() ? "#" + std::to_string(id) : it->second->path_of(id);
  }
  [[nodiscard]] std::string outcome_of(StateId id, std::size_t index) const {
    const auto it = structures_.find(running_);
    return it == structures_.end() ? "#" + std::to_string(index) : it->second->outcome_name(id, index);
  }

  void note(const std::string& line) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << std::setw(7) << site_time_ << " s  " << line;
    transcript_.push_back(s.str());
  }

  /// Follows a message from the station: what runs, what it did, the site.
  void follow(const link::Message& m) {
    last_ = {};
    if (const auto* s = std::get_if<link::Status>(&m)) {
      switch (s->kind) {
        case link::StatusKind::started:
          ++starts_;
          running_ = s->behavior;
          note("started '" + s->name + "'");
          break;
        case link::StatusKind::switched:
          ++switches_;
          running_ = s->behavior;
          note("switched to a new version of '" + s->name + "'");
          break;
        case link::StatusKind::finished:
          ended_ = true;
          outcome_ = s->detail;
          last_.finished = s->detail;
          note("finished: " + s->detail);
          break;
        case link::StatusKind::failed:
          ended_ = true;
          failure_ = s->detail;
          note("failed: " + s->detail);
          break;
        case link::StatusKind::error:
          switch_error_ = s->detail;
          note("error: " + s->detail);
          break;
        default: break;
      }
    } else if (const auto* t = std::get_if<link::Transition>(&m)) {
      last_.transition = {path_of(t->state), outcome_of(t->state, t->outcome)};
      note("transition " + last_.transition->first + " -> " + last_.transition->second);
    } else if (const auto* e = std::get_if<link::Entered>(&m)) {
      last_.entered = path_of(e->state);
    } else if (const auto* r = std::get_if<link::OutcomeRequest>(&m)) {
      last_.request = {path_of(r->state), outcome_of(r->state, r->outcome)};
      note("request " + last_.request->first + " -> " + last_.request->second + " (needs " +
           std::string(to_string(r->required)) + ")");
    } else if (const auto* l = std::get_if<link::LogLine>(&m)) {
      last_.log = l->text;
      if (l->severity >= Severity::warning) said_ = l->text;
      note("[" + std::string(to_string(l->severity)) + "] " + (l->state ? path_of(l->state) + ": " : "") + l->text);
    } else if (const auto* a = std::get_if<link::AutonomyChanged>(&m)) {
      note("autonomy " + std::string(to_string(a->level)));
    } else if (const auto* h = std::get_if<link::OutcomeHeld>(&m)) {
      note("held " + path_of(h->state) + " -> " + outcome_of(h->state, h->outcome));
    } else if (const auto* tel = std::get_if<link::Telemetry>(&m)) {
      last_telemetry_ = std::chrono::steady_clock::now();
      if (tel->topic == "sim/site") site_ = tel->data;
      if (tel->topic == "sim/robot") robot_ = tel->data;
      if (tel->data.contains("time") && tel->data["time"].is_number()) {
        site_time_ = std::max(site_time_, tel->data["time"].get<double>());
      }
    }
  }

  [[nodiscard]] bool fired(const sim::Trigger& t) {
    using K = sim::Trigger::Kind;
    const auto match = [&](const std::optional<std::pair<std::string, std::string>>& what) {
      return what && what->first == t.state && (t.outcome.empty() || what->second == t.outcome);
    };
    bool hit = false;
    switch (t.kind) {
      case K::entered: hit = last_.entered == t.state; break;
      case K::request: hit = match(last_.request); break;
      case K::transition: hit = match(last_.transition); break;
      case K::log: hit = last_.log && last_.log->find(t.text) != std::string::npos; break;
      case K::time: hit = site_time_ >= t.time; break;
      case K::finished: hit = ended_ && (t.outcome.empty() || outcome_ == t.outcome); break;
    }
    if (hit) {
      seen_ = describe(t);
      last_ = {};  // a message fires one step at most
    }
    return hit;
  }

  [[nodiscard]] static std::string describe(const sim::Trigger& t) {
    using K = sim::Trigger::Kind;
    const std::string outcome = t.outcome.empty() ? "" : " -> " + t.outcome;
    switch (t.kind) {
      case K::entered: return "entered " + t.state;
      case K::request: return "request " + t.state + outcome;
      case K::transition: return "transition " + t.state + outcome;
      case K::log: return "log \"" + t.text + "\"";
      case K::time: return "time " + std::to_string(t.time) + " s";
      case K::finished: return "finished" + (t.outcome.empty() ? "" : ": " + t.outcome);
    }
    return "?";
  }

  /// What the message last followed said, for the triggers.
  struct Last {
    std::optional<std::string> entered;
    std::optional<std::pair<std::string, std::string>> request, transition;
    std::optional<std::string> log, finished;
  };

  const sim::OperatorScript& script_;
  const StateRegistry& registry_;
  const std::chrono::steady_clock::time_point deadline_;
  std::map<fs::path, std::shared_ptr<const model::Document>> documents_;
  std::map<std::uint32_t, std::shared_ptr<const ocs::Structure>> structures_;
  fs::path mission_;
  std::unique_ptr<link::WebSocketClient> client_;

  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<Item> inbox_;

  std::map<CommandId, link::CommandFeedback> feedback_;
  Last last_;
  std::uint32_t running_ = 0;
  int starts_ = 0, switches_ = 0;
  bool ended_ = false;
  std::optional<std::string> outcome_;
  std::string failure_, switch_error_, seen_, said_;
  double site_time_ = 0;
  std::chrono::steady_clock::time_point last_telemetry_{};
  Value site_, robot_;
  std::vector<Row> rows_;
  std::vector<std::string> transcript_;
};

// ---------------------------------------------------------------------------------------------

std::string fit(const std::string& text, std::size_t width) {
  if (text.size() <= width) return text + std::string(width - text.size(), ' ');
  return text.substr(0, width - 1) + "~";
}

void print_timeline(const std::vector<Row>& rows) {
  constexpr std::size_t w_event = 44, w_robot = 44;
  std::cout << "\n    time  | event" << std::string(w_event - 5, ' ') << " | robot" << std::string(w_robot - 5, ' ')
            << " | operator\n";
  std::cout << std::string(12 + w_event + 3 + w_robot + 3 + 40, '-') << "\n";
  for (const Row& r : rows) {
    std::ostringstream t;
    t << std::fixed << std::setprecision(1) << std::setw(6) << r.time << " s";
    std::cout << fit(r.label, 2) << t.str() << " | " << fit(r.event, w_event) << " | " << fit(r.robot, w_robot) << " | "
              << r.operator_ << "\n";
    const std::string seen = "seen: " + r.seen;
    std::cout << std::string(10, ' ') << " | " << fit(r.said.empty() ? "" : "robot: " + r.said, w_event) << " | "
              << fit(seen, w_robot) << " | ";
    for (std::size_t i = 0; i < r.did.size(); ++i) std::cout << (i ? "; " : "") << r.did[i];
    std::cout << "\n";
  }
}

struct Launch {
  fs::path dir;
  std::unique_ptr<Child> onboard, station;
  std::uint16_t onboard_port = 0, station_port = 0;
  std::string client_token;
};

/// Starts the onboard on the site and the station connected to it, both children of this program.
Launch launch(const DemoArgs& args, const Shared& shared, const std::string& site, const std::string& timeline,
              double time_scale, bool serve_ui) {
  Launch l;
  char pattern[] = "/tmp/tandem-demo-XXXXXX";
  if (!::mkdtemp(pattern)) throw Error("cannot make a directory for the demo in /tmp");
  l.dir = pattern;
  const std::string robot_token = random_token();
  l.client_token = random_token();
  write_private(l.dir / "robot.tokens", robot_token + " supervisor station\n");
  write_private(l.dir / "station.token", robot_token + "\n");
  write_private(l.dir / "clients.tokens", l.client_token + " supervisor operator\n");
  fs::create_directories(l.dir / "library");
  for (const auto& e : fs::directory_iterator(args.library)) {
    if (e.path().extension() == ".yaml") fs::copy_file(e.path(), l.dir / "library" / e.path().filename());
  }
  std::vector<std::string> base{self_path().string()};
  for (const auto& p : shared.plugin_paths) {
    base.push_back("--plugin-path");
    base.push_back(p);
  }
  std::vector<std::string> onboard = base;
  for (const std::string& a :
       {std::string("onboard"), std::string("--robot"), std::string("rescue-sim"), std::string("--port"),
        std::string("0"), std::string("--port-file"), (l.dir / "onboard.port").string(), std::string("--library"),
        args.library, std::string("--tokens"), (l.dir / "robot.tokens").string(), std::string("--time-scale"),
        std::to_string(time_scale)}) {
    onboard.push_back(a);
  }
  const std::map<std::string, std::string> env{
      {sim::site_variable, fs::absolute(site).string()},
      {sim::timeline_variable, timeline.empty() ? std::string() : fs::absolute(timeline).string()}};
  l.onboard = std::make_unique<Child>("onboard", onboard, env, l.dir / "onboard.log");
  l.onboard_port = wait_for_port(l.dir / "onboard.port", *l.onboard, "onboard", l.dir / "onboard.log");
  std::vector<std::string> station = base;
  for (const std::string& a :
       {std::string("ocs"), std::string("--connect"), "ws://127.0.0.1:" + std::to_string(l.onboard_port) + "/",
        std::string("--token-file"), (l.dir / "station.token").string(), std::string("--tokens"),
        (l.dir / "clients.tokens").string(), std::string("--address"), args.address, std::string("--port"),
        std::to_string(serve_ui ? args.port : 0), std::string("--port-file"), (l.dir / "station.port").string(),
        std::string("--library"), (l.dir / "library").string(), std::string("--robot-library"), args.library}) {
    station.push_back(a);
  }
  if (serve_ui) {
    station.push_back("--ui");
    station.push_back(args.ui);
  }
  l.station = std::make_unique<Child>("station", station, std::map<std::string, std::string>{}, l.dir / "station.log");
  l.station_port = wait_for_port(l.dir / "station.port", *l.station, "station", l.dir / "station.log");
  return l;
}

int run_headless(const DemoArgs& args, const Shared& shared) {
  sim::OperatorScript script;
  sim::Site site;
  std::string site_file, timeline_file;
  try {
    script = sim::load_operator_script(args.operator_script);
    site_file = (script.site.empty() ? fs::path(args.site) : script.site).string();
    // A script that names its site runs that site's own timeline unless it names another.
    timeline_file = args.no_timeline || script.no_timeline ? std::string()
                    : !script.timeline.empty()             ? script.timeline.string()
                    : !script.site.empty()                 ? std::string()
                                                           : args.timeline;
    site = sim::load_site(site_file);
    if (!timeline_file.empty()) site.timeline = sim::load_timeline(timeline_file, site);
  } catch (const std::exception& e) {
    std::cerr << "tandem demo: " << e.what() << "\n";
    return 2;
  }
  const double scale = args.time_scale > 0 ? args.time_scale : script.time_scale.value_or(20.0);
  const auto registry = load_library(shared, true);
  std::cout << "tandem demo: '" << script.name << "' on " << site.name << " (" << site_file << ")"
            << (timeline_file.empty() ? ", no timeline" : ", timeline " + timeline_file) << ", time x" << scale
            << std::endl;

  Launch l;
  try {
    l = launch(args, shared, site_file, timeline_file, scale, false);
  } catch (const std::exception& e) {
    std::cerr << "tandem demo: " << e.what() << "\n";
    return 2;
  }
  const pid_t onboard_pid = l.onboard->pid();
  link::ClientOptions station;
  station.port = l.station_port;
  station.token = l.client_token;
  std::vector<std::string> problems;
  std::unique_ptr<ScriptedOperator> op;
  try {
    op = std::make_unique<ScriptedOperator>(script, *registry, station, args.timeout);
    problems = op->play();
  } catch (const std::exception& e) {
    problems.push_back(e.what());
  }
  const bool onboard_alive = l.onboard->alive() && l.onboard->pid() == onboard_pid;
  if (!onboard_alive) problems.push_back("the onboard " + l.onboard->status() + " during the mission");

  Value checkpoints = Value::object();
  if (op) {
    std::cout << "\nwhat the operator saw (simulated time):\n";
    for (const auto& line : op->transcript()) std::cout << "  " << line << "\n";
    print_timeline(op->rows());
    const Value& s = op->site();
    for (const auto& cp : site.checkpoints) {
      Value entry = {{"status", "pending"}, {"reading", nullptr}, {"true_reading", cp.reading}};
      if (s.contains("checkpoints")) {
        for (const auto& c : s["checkpoints"]) {
          if (c.value("id", "") == cp.id) {
            entry["status"] = c.value("status", "pending");
            entry["reading"] = c.contains("reading") ? c["reading"] : Value();
          }
        }
      }
      entry["true"] = entry["reading"].is_number() && std::abs(entry["reading"].get<double>() - cp.reading) < 1e-9;
      checkpoints[cp.id] = entry;
    }
    std::cout << "\ncheckpoints:";
    for (const auto& [id, c] : checkpoints.items()) {
      std::cout << " " << id << " " << c["status"].get<std::string>();
      if (c["reading"].is_number())
        std::cout << " (" << c["reading"].dump() << (c["true"].get<bool>() ? ", true)" : ", WRONG)");
    }
    std::cout << "\nswitches: " << op->switches() << ", starts: " << op->starts()
              << ", outcome: " << (op->outcome() ? *op->outcome() : "none (" + op->failure() + ")") << "\n";
    // What the script expects.
    const auto& ex = script.expect;
    if (ex.outcome && op->outcome() != ex.outcome) {
      problems.push_back("the mission ended with " + (op->outcome() ? "'" + *op->outcome() + "'" : "no outcome") +
                         ", the script expects '" + *ex.outcome + "'");
    }
    if (ex.switches && op->switches() != *ex.switches) {
      problems.push_back(std::to_string(op->switches()) + " switch(es), the script expects " +
                         std::to_string(*ex.switches));
    }
    if (op->starts() != 1) problems.push_back("the mission started " + std::to_string(op->starts()) + " times");
    for (const auto& [id, status] : ex.checkpoints) {
      if (!checkpoints.contains(id)) {
        problems.push_back("the script expects checkpoint '" + id + "', which the site lacks");
        continue;
      }
      const Value& c = checkpoints[id];
      if (c["status"] != status) {
        problems.push_back(id + " is " + c["status"].get<std::string>() + ", the script expects " + status);
      } else if (status == "measured" && !c["true"].get<bool>()) {
        problems.push_back(id + " was measured as " + c["reading"].dump() + ", but it truly reads " +
                           c["true_reading"].dump());
      }
    }
  }
  if (!args.summary.empty()) {
    Value summary = {{"script", script.name},
                     {"outcome", op && op->outcome() ? Value(*op->outcome()) : Value()},
                     {"failure", op ? op->failure() : std::string()},
                     {"starts", op ? op->starts() : 0},
                     {"switches", op ? op->switches() : 0},
                     {"steps", op ? op->rows().size() : 0},
                     {"checkpoints", checkpoints},
                     {"shut_down", op && op->site().contains("shut_down") ? op->site()["shut_down"] : Value::array()},
                     {"onboard_pid", onboard_pid},
                     {"onboard_alive", onboard_alive},
                     {"problems", problems},
                     {"ok", problems.empty()}};
    model::write_file_atomically(args.summary, summary.dump(2) + "\n");
  }
  op.reset();
  l.station->stop();
  l.onboard->stop();
  if (!args.keep) {
    std::error_code ec;
    fs::remove_all(l.dir, ec);
  } else {
    std::cout << "logs and tokens kept in " << l.dir << "\n";
  }
  if (!problems.empty()) {
    for (const auto& p : problems) std::cout << "PROBLEM: " << p << "\n";
    return 1;
  }
  std::cout << "as expected: " << script.name << "\n";
  return 0;
}

int run_interactive(const DemoArgs& args, const Shared& shared) {
  const std::string timeline = args.no_timeline ? std::string() : args.timeline;
  try {
    sim::Site site = sim::load_site(args.site);
    if (!timeline.empty()) (void)sim::load_timeline(timeline, site);
  } catch (const std::exception& e) {
    std::cerr << "tandem demo: " << e.what() << "\n";
    return 2;
  }
  if (!fs::exists(fs::path(args.ui) / "index.html")) {
    std::cerr << "tandem demo: no built UI in " << args.ui
              << " (build it with scripts/ui.sh build, or give --ui DIR)\n";
    return 2;
  }
  const sigset_t set = block_stop_signals();
  Launch l;
  try {
    l = launch(args, shared, args.site, timeline, args.time_scale > 0 ? args.time_scale : 1.0, true);
  } catch (const std::exception& e) {
    std::cerr << "tandem demo: " << e.what() << "\n";
    return 2;
  }
  std::cout << "tandem demo: the robot runs on " << args.site << (timeline.empty() ? "" : " with " + timeline)
            << "\n\n  open   http://" << args.address << ":" << l.station_port << "/\n  token  " << l.client_token
            << "   (supervisor; also in " << (l.dir / "clients.tokens").string() << ")\n\n"
            << "Start 'Site Patrol' from the dashboard. Logs: " << l.dir.string() << "/{onboard,station}.log\n"
            << "Ctrl-C stops the demo." << std::endl;
  int sig = 0;
  sigwait(&set, &sig);
  std::cout << "tandem demo: stopping" << std::endl;
  l.station->stop();
  l.onboard->stop();
  std::error_code ec;
  fs::remove_all(l.dir, ec);
  return 0;
}

}  // namespace

void add_demo(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd =
      app.add_subcommand("demo", "The paper's scenario: onboard on the simulated site, station and UI (docs/sim.md)");
  cmd->add_flag("--headless", args->headless, "No browser: a scripted operator (--operator FILE) plays the mission");
  cmd->add_option("--operator", args->operator_script, "The operator script (examples/sim/fig5_operator.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--site", args->site, "The site file (when the operator script names none)");
  cmd->add_option("--timeline", args->timeline, "The timeline file (when the operator script names none)");
  cmd->add_flag("--no-timeline", args->no_timeline, "Nothing goes wrong on the site");
  cmd->add_option("--library", args->library, "The behaviors deployed with the robot");
  cmd->add_option("--ui", args->ui, "The built browser UI the station serves");
  cmd->add_option("--address", args->address, "Where the station serves (0.0.0.0 for other machines)");
  cmd->add_option("--port", args->port, "The station's port")->check(CLI::Range(0, 65535));
  cmd->add_option("--time-scale", args->time_scale, "Simulated seconds per real second (default: 1, headless 20)");
  cmd->add_option("--timeout", args->timeout, "Headless: real seconds before the run is given up");
  cmd->add_option("--summary", args->summary, "Headless: write the result as JSON to this file");
  cmd->add_flag("--keep", args->keep, "Headless: keep the logs of the onboard and the station");
  cmd->callback([args, &shared] {
    // The sim plugin sits next to the program (build/bin/../plugins) unless a path says otherwise.
    Shared with_plugin = shared;
    const fs::path beside = self_path().parent_path().parent_path() / "plugins";
    if (fs::exists(beside)) with_plugin.plugin_paths.push_back(beside.string());
    if (args->headless && args->operator_script.empty()) {
      std::cerr << "tandem demo: --headless needs --operator FILE (examples/sim/fig5_operator.yaml)\n";
      shared.exit_code = 2;
      return;
    }
    shared.exit_code = args->headless ? run_headless(*args, with_plugin) : run_interactive(*args, with_plugin);
  });
}

}  // namespace tandem::app
