// tandem op : the operator's command line. Speaks the link protocol to an onboard (or a station),
// prints the feedback, and exits non-zero when the command was refused.

#include <signal.h>

#include <future>
#include <iostream>
#include <map>

#include "app.hpp"
#include "tandem/link/auth.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/link/websocket.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::app {

namespace {

struct OpArgs {
  std::string url = "ws://127.0.0.1:7450/";
  std::string token_file;
  double timeout = 10;
  bool json = false;
  // verb arguments
  std::string name, file, path, outcome, key, level;
  std::vector<std::string> parameters, inputs;
  std::string autonomy;
};

/// Exit codes: 0 accepted, 1 refused, 3 cannot connect or not welcome, 4 no answer in time.
constexpr int refused = 1, unreachable = 3, silent = 4;

class Session {
public:
  explicit Session(const OpArgs& args) : args_(args) {}
  Session(const Session&) = delete;
  Session& operator=(const Session&) = delete;
  /// The client's callbacks use the members below: no callback may run once they are gone.
  ~Session() { stop(); }

  /// Connects and waits for the welcome; prints why not and returns false on failure.
  bool connect() {
    const auto url = link::parse_websocket_url(args_.url);
    if (!url) {
      std::cerr << "tandem op: '" << args_.url << "' is not a WebSocket address (ws://HOST:PORT/PATH)\n";
      return false;
    }
    link::ClientOptions options;
    options.host = url->host;
    options.port = url->port;
    options.target = url->target;
    options.name = "tandem op";
    try {
      if (!args_.token_file.empty()) {
        options.token = link::load_client_token(args_.token_file);
      } else if (auto t = link::client_token_from_environment()) {
        options.token = *t;
      } else {
        std::cerr << "tandem op: no token: give --token-file FILE or set " << link::token_variable << "\n";
        return false;
      }
    } catch (const std::exception& e) {
      std::cerr << "tandem op: " << e.what() << "\n";
      return false;
    }
    options.reconnect = true;
    link::ClientCallbacks callbacks;
    callbacks.on_connected = [this](const link::Welcome& w) {
      std::call_once(welcomed_, [&] { welcome_.set_value(w); });
    };
    callbacks.on_refused = [this](const link::Refusal& r) {
      std::cerr << "tandem op: refused by the robot: " << r.reason << "\n";
      std::call_once(welcomed_, [&] { welcome_.set_value(std::nullopt); });
    };
    callbacks.on_message = [this](link::Message m) { on_message(std::move(m)); };
    callbacks.on_log = [](Severity s, const std::string& text) {
      if (s >= Severity::warning) std::cerr << "tandem op: " << text << "\n";
    };
    client_ = std::make_unique<link::WebSocketClient>(std::move(options), std::move(callbacks));
    client_->start();
    auto welcome = welcome_.get_future();
    if (welcome.wait_for(timeout()) != std::future_status::ready) {
      std::cerr << "tandem op: no answer from " << args_.url << " within " << args_.timeout << " s\n";
      return false;
    }
    const auto w = welcome.get();
    if (!w) return false;
    role_ = w->role;
    return true;
  }

  /// Sends a command and waits for its feedback; prints it; returns the exit code.
  int command(link::Message message, const std::string& what) {
    // Shared with the handler: the feedback may still come after this gave up waiting.
    auto done = std::make_shared<std::promise<link::CommandFeedback>>();
    auto answer = done->get_future();
    client_->send(std::move(message), [done](const link::CommandFeedback& f) { done->set_value(f); });
    if (answer.wait_for(timeout()) != std::future_status::ready) {
      std::cerr << what << ": no feedback within " << args_.timeout << " s (the command may still apply)\n";
      return silent;
    }
    const auto f = answer.get();
    if (f.accepted) {
      std::cout << what << ": accepted" << (f.reason.empty() ? "" : " (" + f.reason + ")") << "\n";
      return 0;
    }
    const std::string_view reason = std::string_view(f.reason).starts_with("refused: ")
                                        ? std::string_view(f.reason).substr(9)
                                        : std::string_view(f.reason);
    std::cout << what << ": refused: " << reason << " [" << link::to_string(f.code) << "]\n";
    return refused;
  }

  /// The running version's document (for paths and for patches); nullopt when none runs.
  std::optional<link::Structure> structure() {
    {
      const std::lock_guard lock(mutex_);
      structure_.reset();
    }
    if (command(link::StructureRequest{}, "structure") != 0) return std::nullopt;
    const std::lock_guard lock(mutex_);
    return structure_;
  }

  void print_events(bool on) { printing_ = on; }
  [[nodiscard]] link::Role role() const noexcept { return role_; }
  [[nodiscard]] std::chrono::milliseconds timeout() const {
    return std::chrono::milliseconds(static_cast<long>(args_.timeout * 1000));
  }
  [[nodiscard]] std::string path_of(StateId id) const {
    const std::lock_guard lock(mutex_);
    const auto it = paths_.find(id);
    return it == paths_.end() ? "#" + std::to_string(id) : it->second;
  }
  void stop() {
    if (client_) client_->stop();
  }

private:
  void index_paths(const Value& container, const std::string& path) {
    paths_[state_id_of(path)] = path;
    if (!container.contains("states")) return;
    for (const auto& s : container["states"]) {
      const std::string child = (path == "/" ? "/" : path + "/") + s.value("name", std::string());
      paths_[state_id_of(child)] = child;
      if (s.contains("container")) index_paths(s, child);
    }
  }

  void on_message(link::Message m) {
    if (auto* s = std::get_if<link::Structure>(&m)) {
      std::vector<link::Message> held;
      {
        const std::lock_guard lock(mutex_);
        structure_ = *s;
        index_paths(structure_->document["root"], "/");
        held.swap(held_);
        awaiting_structure_ = false;
      }
      for (const auto& h : held) print(h);
      return;
    }
    if (!printing_) {
      if (auto* v = std::get_if<link::UserdataValue>(&m)) {
        std::cout << v->path << " " << v->key << " = " << (v->found ? v->value.dump() : "(no value)") << "\n";
      }
      if (auto* s = std::get_if<link::Snapshot>(&m)) print_snapshot(*s);
      return;
    }
    if (std::holds_alternative<link::CommandFeedback>(m)) return;
    {
      // A new version's paths come with its structure: hold the events until it is here.
      const std::lock_guard lock(mutex_);
      if (awaiting_structure_) {
        held_.push_back(std::move(m));
        return;
      }
    }
    print(m);
    if (const auto* s = std::get_if<link::Status>(&m);
        s && (s->kind == link::StatusKind::started || s->kind == link::StatusKind::switched)) {
      {
        const std::lock_guard lock(mutex_);
        awaiting_structure_ = true;
      }
      client_->send(link::StructureRequest{}, [this](const link::CommandFeedback& f) {
        if (f.accepted) return;
        std::vector<link::Message> held;
        {
          const std::lock_guard lock(mutex_);
          held.swap(held_);
          awaiting_structure_ = false;
        }
        for (const auto& h : held) print(h);
      });
    }
  }

  /// One line per message, with state paths.
  void print(const link::Message& m) {
    if (args_.json) {
      std::cout << link::to_json(m).dump() << std::endl;
      return;
    }
    std::string line = std::string(link::name_of(m));
    std::visit(
        [&](const auto& x) {
          using M = std::decay_t<decltype(x)>;
          if constexpr (requires { x.state; }) line += " " + path_of(x.state);
          if constexpr (requires { x.outcome; }) line += " outcome #" + std::to_string(x.outcome);
          if constexpr (std::is_same_v<M, link::Status>) {
            line +=
                " " + std::string(link::to_string(x.kind)) + " " + x.name + (x.detail.empty() ? "" : ": " + x.detail);
          }
          if constexpr (std::is_same_v<M, link::LogLine>)
            line += " [" + std::string(to_string(x.severity)) + "] " + x.text;
          if constexpr (std::is_same_v<M, link::Heartbeat>) {
            line += " behavior " + std::to_string(x.behavior) + " autonomy " + std::string(to_string(x.autonomy));
          }
          if constexpr (std::is_same_v<M, link::AutonomyChanged>) line += " " + std::string(to_string(x.level));
          if constexpr (std::is_same_v<M, link::InputRequest>) line += " " + x.request.dump();
        },
        m);
    std::cout << line << std::endl;
  }

  void print_snapshot(const link::Snapshot& s) {
    if (s.behavior == 0) {
      std::cout << "no behavior runs\n";
      return;
    }
    std::cout << "behavior '" << s.name << "' (id " << s.behavior << ", version " << s.hash << "), autonomy "
              << to_string(s.autonomy) << (s.paused ? ", paused" : "") << "\n";
    for (const StateId id : s.active) {
      const bool locked = std::find(s.locked.begin(), s.locked.end(), id) != s.locked.end();
      std::cout << "  active " << path_of(id) << (locked ? " (locked)" : "") << "\n";
    }
  }

  const OpArgs& args_;
  std::unique_ptr<link::WebSocketClient> client_;
  std::promise<std::optional<link::Welcome>> welcome_;
  std::once_flag welcomed_;
  link::Role role_ = link::Role::observer;
  mutable std::mutex mutex_;
  std::optional<link::Structure> structure_;
  std::map<StateId, std::string> paths_;
  bool awaiting_structure_ = false;  ///< watch: a structure was asked for; events wait for it
  std::vector<link::Message> held_;
  std::atomic<bool> printing_{false};
};

Value object_of(const std::vector<std::string>& assignments) {
  Value out = Value::object();
  for (const auto& a : assignments) {
    auto [k, v] = parse_assignment(a);
    out[k] = v;
  }
  return out;
}

std::optional<model::Document> load(const std::string& file) {
  model::ParseResult parsed = model::load_document(file);
  for (const auto& d : parsed.diagnostics) std::cerr << model::format(d) << "\n";
  if (!parsed.ok()) return std::nullopt;
  return std::move(parsed.document);
}

int run_op(const std::string& verb, const OpArgs& args) {
  // watch ends on SIGINT or SIGTERM: blocked before the client's thread starts, so that it
  // inherits the mask and the signal reaches sigwait below.
  const sigset_t set = verb == "watch" ? block_stop_signals() : sigset_t{};
  Session session(args);
  if (!session.connect()) return unreachable;
  int code = 0;
  const auto level = [&]() -> std::optional<Autonomy> {
    if (args.autonomy.empty()) return std::nullopt;
    return parse_autonomy(args.autonomy);
  };
  if (verb == "status") {
    (void)session.structure();
    code = session.command(link::Attach{}, "attach");
  } else if (verb == "watch") {
    (void)session.structure();
    session.print_events(true);
    code = session.command(link::Attach{}, "attach");
    int sig = 0;
    sigwait(&set, &sig);
  } else if (verb == "start") {
    link::Start start;
    start.behavior = args.name;
    start.parameters = object_of(args.parameters);
    start.inputs = object_of(args.inputs);
    start.autonomy = level();
    if (!args.file.empty()) {
      auto doc = load(args.file);
      if (!doc) return 2;
      start.behavior = doc->name;
      start.hash = model::document_hash(*doc);
      start.revision = link::Document{model::to_json(*doc)};
    }
    code = session.command(std::move(start), "start " + args.name);
  } else if (verb == "autonomy") {
    const auto l = parse_autonomy(args.level);
    if (!l) {
      std::cerr << "tandem op autonomy: takes off, low, high or full\n";
      return 2;
    }
    code = session.command(link::SetAutonomy{0, {*l}}, "autonomy " + args.level);
  } else if (verb == "confirm") {
    code = session.command(link::Confirm{0, {args.path, args.outcome}}, "confirm");
  } else if (verb == "force") {
    code = session.command(link::Force{0, {args.outcome, args.path}}, "force " + args.outcome);
  } else if (verb == "lock") {
    code = session.command(link::Lock{0, {args.path}}, "lock " + args.path);
  } else if (verb == "unlock") {
    code = session.command(link::Unlock{0, {args.path}}, "unlock " + args.path);
  } else if (verb == "pause") {
    code = session.command(link::Pause{}, "pause");
  } else if (verb == "resume") {
    code = session.command(link::Resume{}, "resume");
  } else if (verb == "repeat") {
    code = session.command(link::Repeat{0, {args.path}}, "repeat " + args.path);
  } else if (verb == "preempt") {
    code = session.command(link::Preempt{}, "preempt");
  } else if (verb == "userdata") {
    code = session.command(link::UserdataRequest{0, args.path, args.key}, "userdata " + args.key);
  } else if (verb == "switch") {
    auto doc = load(args.file);
    if (!doc) return 2;
    link::Switch request;
    const Value next = model::to_json(*doc);
    request.hash = model::document_hash(*doc);
    // A patch against the running version is what the thin link should carry; the whole document
    // only when the running version cannot be read.
    if (auto running = session.structure()) {
      request.base = running->behavior;
      const Value patch = Value::diff(running->document, next);
      request.revision = link::Patch{patch};
      std::cerr << "switch: sending a patch of " << patch.size() << " operation(s) against behavior "
                << running->behavior << "\n";
    } else {
      request.revision = link::Document{next};
    }
    code = session.command(std::move(request), "switch to " + args.file);
  }
  session.stop();
  return code;
}

}  // namespace

void add_op(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<OpArgs>();
  auto* op = app.add_subcommand("op", "Operate a robot over the link: status, watch, start, confirm, force, ...");
  op->add_option("--connect", args->url, "The robot's (or station's) address, ws://HOST:PORT/");
  op->add_option("--token-file", args->token_file, "File holding this operator's token; else TANDEM_TOKEN")
      ->check(CLI::ExistingFile);
  op->add_option("--timeout", args->timeout, "Seconds to wait for the robot's answer");
  op->add_flag("--json", args->json, "watch: print every message as JSON");
  op->require_subcommand(1);
  const auto verb = [&](const std::string& name, const std::string& help) {
    auto* v = op->add_subcommand(name, help);
    v->callback([args, name, &shared] { shared.exit_code = run_op(name, *args); });
    return v;
  };
  verb("status", "Show what the robot runs: behavior, active states, locks, autonomy");
  verb("watch", "Print events as they come, with state paths (Ctrl-C ends)");
  auto* start = verb("start", "Start a behavior of the robot's library, or of a local file with --file");
  start->add_option("name", args->name, "Behavior name in the robot's library");
  start->add_option("--file", args->file, "Send this document (the robot verifies its hash)");
  start->add_option("-p,--parameter", args->parameters, "Behavior parameter NAME=VALUE");
  start->add_option("-i,--input", args->inputs, "Input key KEY=VALUE");
  start->add_option("--autonomy", args->autonomy, "Initial autonomy level");
  verb("autonomy", "Set the autonomy level")->add_option("level", args->level, "off, low, high or full")->required();
  auto* confirm = verb("confirm", "Confirm the pending outcome request");
  confirm->add_option("path", args->path, "The state whose request to confirm (default: the only one)");
  confirm->add_option("--outcome", args->outcome, "Confirm only if this is still the requested outcome");
  auto* force = verb("force", "Force an outcome of an active state");
  force->add_option("outcome", args->outcome, "The outcome")->required();
  force->add_option("--state", args->path, "The state (default: the active one)");
  verb("lock", "Lock the active state, or a container on the active path")->add_option("path", args->path);
  verb("unlock", "Unlock")->add_option("path", args->path);
  verb("pause", "Pause the behavior");
  verb("resume", "Resume the behavior");
  verb("repeat", "Repeat the active state (on_exit, then on_enter)")->add_option("path", args->path);
  verb("preempt", "Preempt the behavior");
  verb("switch", "Switch the running behavior to a modified version (a lock must be held)")
      ->add_option("file", args->file, "The modified document")
      ->required();
  auto* userdata = verb("userdata", "Read a userdata key in the active state's context");
  userdata->add_option("key", args->key)->required();
  userdata->add_option("--state", args->path, "The state or container (default: the active state)");
}

}  // namespace tandem::app
