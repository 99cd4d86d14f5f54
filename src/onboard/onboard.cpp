#include "tandem/onboard/onboard.hpp"

#include <condition_variable>
#include <iostream>
#include <thread>

#include "tandem/codegen/compiled.hpp"
#include "tandem/link/telemetry.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/json.hpp"

namespace tandem::onboard {

namespace {

std::string first_errors(const std::vector<model::Diagnostic>& diagnostics, std::size_t max = 3) {
  std::string out;
  std::size_t n = 0;
  for (const auto& d : diagnostics) {
    if (d.severity != Severity::error) continue;
    if (n++ == max) {
      out += "; ...";
      break;
    }
    out += (out.empty() ? "" : "; ") + model::format(d);
  }
  return out;
}

link::StatusKind kind_of(engine::Status s) noexcept {
  switch (s) {
    case engine::Status::ready: return link::StatusKind::ready;
    case engine::Status::started: return link::StatusKind::started;
    case engine::Status::running: return link::StatusKind::running;
    case engine::Status::finished: return link::StatusKind::finished;
    case engine::Status::failed: return link::StatusKind::failed;
    case engine::Status::switching: return link::StatusKind::switching;
    case engine::Status::switched: return link::StatusKind::switched;
    case engine::Status::error: return link::StatusKind::error;
  }
  return link::StatusKind::error;
}

/// The refusal code of a start or switch the executive refused.
link::FeedbackCode code_of(engine::Refusal refusal) noexcept {
  switch (refusal) {
    case engine::Refusal::preparation: return link::FeedbackCode::invalid;
    case engine::Refusal::busy: return link::FeedbackCode::busy;
    case engine::Refusal::not_running: return link::FeedbackCode::not_running;
    case engine::Refusal::switch_condition: return link::FeedbackCode::switch_condition;
    case engine::Refusal::none: break;
  }
  return link::FeedbackCode::rejected;  // a report of an error without a cause: never made
}

std::vector<std::pair<std::string, Value>> pairs_of(const Value& object) {
  std::vector<std::pair<std::string, Value>> out;
  if (object.is_object()) {
    for (const auto& [k, v] : object.items()) out.emplace_back(k, v);
  }
  return out;
}

/// Every behavior plugin file of `path` with its modification time (see CompiledLibrary::load).
std::map<std::filesystem::path, std::filesystem::file_time_type> plugin_files(
    const std::vector<std::filesystem::path>& path) {
  std::map<std::filesystem::path, std::filesystem::file_time_type> out;
  std::error_code ec;
  for (const auto& entry : path) {
    if (std::filesystem::is_regular_file(entry, ec)) {
      out.emplace(entry, std::filesystem::last_write_time(entry, ec));
    } else if (std::filesystem::is_directory(entry, ec)) {
      for (const auto& f : std::filesystem::directory_iterator(entry, ec)) {
        if (f.is_regular_file(ec) && f.path().extension().string() == model::plugin_suffix()) {
          out.emplace(f.path(), f.last_write_time(ec));
        }
      }
    }
  }
  return out;
}

}  // namespace

/// The robot's compiled behaviors. Looked up on the worker thread when a version is prepared, and
/// loaded again there when a plugin file appeared or changed: a recompiled B' deployed while B runs
/// is found by its model's hash, and the B still running keeps its own library loaded.
class Onboard::Compiled {
public:
  Compiled(std::vector<std::filesystem::path> path, std::function<void(Severity, const std::string&)> log)
      : path_(std::move(path)), log_(std::move(log)) {
    reload();
  }

  [[nodiscard]] std::shared_ptr<const codegen::CompiledLibrary> library() const {
    const std::lock_guard lock(mutex_);
    return library_;
  }

  /// The compiled behavior whose model is exactly `hash`, or nullptr (the version runs interpreted).
  [[nodiscard]] std::shared_ptr<const codegen::CompiledBehavior> find(const std::string& name,
                                                                      const std::string& hash) {
    auto behavior = library()->find(name);
    if ((!behavior || behavior->hash() != hash) && plugin_files(path_) != seen_files()) {
      reload();
      behavior = library()->find(name);
    }
    return behavior && behavior->hash() == hash ? behavior : nullptr;
  }

private:
  [[nodiscard]] std::map<std::filesystem::path, std::filesystem::file_time_type> seen_files() const {
    const std::lock_guard lock(mutex_);
    return seen_;
  }

  void reload() {
    auto files = plugin_files(path_);
    auto library = std::make_shared<codegen::CompiledLibrary>();
    const codegen::BehaviorReport report = library->load(path_);
    for (const auto& f : report.failed) log_(Severity::error, f.error);
    for (const auto& w : report.warnings) log_(Severity::warning, w);
    for (const auto& l : report.loaded) {
      std::string names;
      for (const auto& n : l.behaviors) names += (names.empty() ? "" : ", ") + n;
      log_(Severity::info, "compiled behaviors from " + l.file.string() + ": " + names);
    }
    const std::lock_guard lock(mutex_);
    library_ = std::move(library);
    seen_ = std::move(files);
  }

  const std::vector<std::filesystem::path> path_;
  const std::function<void(Severity, const std::string&)> log_;
  mutable std::mutex mutex_;
  std::shared_ptr<const codegen::CompiledLibrary> library_;
  std::map<std::filesystem::path, std::filesystem::file_time_type> seen_;
};

/// Telemetry from the tick thread to the link, each topic at most once per period and always its
/// latest value (link::TelemetryCoalescer), on a thread of its own so that a value that has to wait
/// goes out when its period is over even if nothing else happens. New sessions get the latest value
/// of every topic at once.
class Onboard::TelemetrySender {
public:
  explicit TelemetrySender(std::chrono::milliseconds period) : coalescer_(period), thread_([this] { loop(); }) {}
  TelemetrySender(const TelemetrySender&) = delete;
  TelemetrySender& operator=(const TelemetrySender&) = delete;
  ~TelemetrySender() {
    {
      const std::lock_guard lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }

  /// Where telemetry goes from now on (nullptr: nowhere, before the server stops).
  void attach(link::WebSocketServer* server) {
    const std::lock_guard lock(mutex_);
    server_ = server;
  }

  void offer(link::Telemetry t) {
    const std::lock_guard lock(mutex_);
    latest_[t.topic] = t.data;
    if (auto now = coalescer_.offer(std::move(t), link::TelemetryCoalescer::Clock::now())) {
      if (server_) server_->broadcast(std::move(*now));
    } else {
      wake_.notify_all();
    }
  }

  void replay(SessionId session) {
    const std::lock_guard lock(mutex_);
    if (!server_) return;
    for (const auto& [topic, data] : latest_) server_->send(session, link::Telemetry{topic, data});
  }

private:
  void loop() {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      for (auto& t : coalescer_.due(link::TelemetryCoalescer::Clock::now())) {
        if (server_) server_->broadcast(std::move(t));
      }
      if (const auto next = coalescer_.next_due()) {
        wake_.wait_until(lock, *next);
      } else {
        wake_.wait(lock);
      }
    }
  }

  link::WebSocketServer* server_ = nullptr;
  std::mutex mutex_;
  std::condition_variable wake_;
  link::TelemetryCoalescer coalescer_;
  std::map<std::string, Value> latest_;
  bool stopping_ = false;
  std::thread thread_;
};

/// Everything the executive reports, turned into link messages (on the tick thread).
class Onboard::Relay final : public engine::Listener {
public:
  explicit Relay(Onboard& o) : o_(o) {}

  void on_event(const Event& e) override {
    switch (e.kind) {
      // The status reports below say these with the command that caused them.
      case EventKind::behavior_started:
      case EventKind::behavior_finished:
      case EventKind::behavior_failed:
      case EventKind::behavior_preempted: return;
      case EventKind::telemetry:
        if (o_.telemetry_ && e.data) o_.telemetry_->offer({std::string(e.message), *e.data});
        return;
      default: break;
    }
    auto message = link::message_of(e);
    if (!message || !o_.server_) return;
    if (e.kind == EventKind::feedback) {
      if (e.command == 0) return;  // the executive's own commands (link-loss policy)
      std::optional<SessionId> to;
      {
        const std::lock_guard lock(o_.mutex_);
        if (auto it = o_.senders_.find(e.command); it != o_.senders_.end()) {
          to = it->second;
          o_.senders_.erase(it);
        }
      }
      if (to) return o_.server_->send(*to, std::move(*message));
    }
    o_.server_->broadcast(std::move(*message));
  }

  void on_status(const engine::StatusReport& r) override {
    std::optional<SessionId> sender;
    std::shared_ptr<const Version> replaced;  // its document and JSON: freed on the worker thread, not here
    {
      const std::lock_guard lock(o_.mutex_);
      if (r.command != 0) {
        if (auto it = o_.pending_.find(r.command); it != o_.pending_.end()) {
          if (r.status == engine::Status::started || r.status == engine::Status::switched) {
            if (o_.running_) replaced = std::make_shared<const Version>(std::move(*o_.running_));
            o_.running_ = it->second;
            o_.library_.add(it->second.document);  // a later start of the same version costs nothing
            o_.hashes_.emplace(it->second.document->name, it->second.hash);
          }
          if (r.status != engine::Status::switching) o_.pending_.erase(it);
        }
        if (r.status != engine::Status::switching) {
          if (auto it = o_.senders_.find(r.command); it != o_.senders_.end()) {
            sender = it->second;
            o_.senders_.erase(it);
          }
        }
      }
    }
    o_.executive_.release(std::move(replaced));
    if (!o_.server_) return;
    // started: with the level it starts with, so that every mirror has it before the next heartbeat.
    o_.server_->broadcast(link::Status{kind_of(r.status), r.behavior_id, r.behavior, r.detail, r.command, r.autonomy});
    if (sender) {
      const bool ok = r.status == engine::Status::started || r.status == engine::Status::switched;
      o_.server_->send(*sender, ok ? link::CommandFeedback::accept(r.command)
                                   : link::CommandFeedback::refuse(r.command, code_of(r.refusal), r.detail));
    }
    if (r.status == engine::Status::error || r.status == engine::Status::failed) o_.log(Severity::warning, r.detail);
  }

  void on_heartbeat(const engine::Heartbeat& h) override {
    if (!o_.server_) return;
    o_.server_->broadcast(link::Heartbeat{h.running ? h.behavior_id : 0, link::checksum_of(h.active), h.autonomy});
  }

private:
  Onboard& o_;
};

Onboard::Onboard(Clock& clock, std::shared_ptr<const StateRegistry> registry, Options options)
    : options_(std::move(options)),
      registry_(std::move(registry)),
      executive_(clock, options_.engine),
      relay_(std::make_unique<Relay>(*this)),
      telemetry_(std::make_unique<TelemetrySender>(options_.telemetry_period)) {
  for (const auto& dir : options_.library) {
    for (const auto& d : library_.load_directory(dir)) log(d.severity, model::format(d));
  }
  if (!options_.behavior_path.empty()) {
    compiled_ = std::make_shared<Compiled>(options_.behavior_path,
                                           [this](Severity severity, const std::string& text) { log(severity, text); });
    // A compiled behavior's model is a library version like a document; a document of the same
    // name deployed beside it stays the library's version (the compiled one runs when asked by hash).
    const auto compiled = compiled_->library();
    for (const auto& name : compiled->names()) library_.add(compiled->find(name)->document_ptr());
  }
  for (const auto& name : library_.names()) hashes_[name] = model::document_hash(*library_.find(name));
  executive_.add_listener(*relay_);
  link::ServerCallbacks callbacks;
  // The server logs sessions opening and closing itself (on_log). While an operator's session is
  // open the link is alive, however quiet the operator; observers command nothing and do not count.
  // The callbacks run on the server's one io thread, in order.
  callbacks.on_open = [this](const link::SessionInfo& s) {
    telemetry_->replay(s.id);
    if (s.role >= link::Role::operator_ && operators_++ == 0) executive_.set_operator_connected(true);
  };
  callbacks.on_close = [this](const link::SessionInfo& s, const std::string&) {
    if (s.role >= link::Role::operator_ && --operators_ == 0) executive_.set_operator_connected(false);
  };
  callbacks.on_message = [this](const link::SessionInfo& s, link::Message m) { on_message(s, std::move(m)); };
  callbacks.on_log = [this](Severity severity, const std::string& text) { log(severity, text); };
  server_ = std::make_unique<link::WebSocketServer>(options_.server, std::move(callbacks));
  telemetry_->attach(server_.get());
}

Onboard::~Onboard() {
  // The tick thread sends through the server: it ends before the server does.
  executive_.stop();
  executive_.join();
  telemetry_->attach(nullptr);
  if (server_) server_->stop();
}

std::uint16_t Onboard::port() const noexcept {
  return server_->port();
}

std::vector<std::pair<std::string, std::string>> Onboard::library() const {
  const std::lock_guard lock(mutex_);
  return {hashes_.begin(), hashes_.end()};
}

void Onboard::run() {
  executive_.run();
}
void Onboard::run_in_thread() {
  executive_.run_in_thread();
}
void Onboard::stop() {
  executive_.stop();
}

void Onboard::log(Severity severity, const std::string& message) const {
  if (options_.log) return options_.log(severity, message);
  std::cerr << "[" << to_string(severity) << "] " << message << "\n";
}

void Onboard::refuse(const link::SessionInfo& session, CommandId command, link::FeedbackCode code, std::string reason) {
  server_->send(session.id, link::CommandFeedback::refuse(command, code, std::move(reason)));
}

void Onboard::accept(SessionId session, CommandId command) {
  server_->send(session, link::CommandFeedback::accept(command));
}

void Onboard::on_message(const link::SessionInfo& session, link::Message message) {
  if (session.role >= link::Role::operator_) executive_.heard_operator();
  const auto id = link::command_id_of(message).value_or(0);
  if (auto command = link::command_of(message)) {
    {
      const std::lock_guard lock(mutex_);
      senders_[id] = session.id;
    }
    return executive_.submit(std::move(*command));
  }
  std::visit(
      [&](const auto& m) {
        using M = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<M, link::Start>) {
          on_start(session, m);
        } else if constexpr (std::is_same_v<M, link::Switch>) {
          on_switch(session, m);
        } else if constexpr (std::is_same_v<M, link::Attach> || std::is_same_v<M, link::Sync>) {
          executive_.post([this, s = session.id, id](const Behavior* b) {
            link::Snapshot snap;
            snap.command = id;
            std::vector<link::Message> extra;
            if (b && b->running()) {
              const std::lock_guard lock(mutex_);
              snap.behavior = running_ ? running_->id : 0;
              snap.name = b->name();
              snap.hash = running_ ? running_->hash : std::string();  // with the id, on the tick thread
              snap.autonomy = b->autonomy();
              snap.paused = b->paused();
              for (const Node* n : b->active_nodes()) {
                snap.active.push_back(n->id());
                if (n->locked()) snap.locked.push_back(n->id());
                if (n->requested()) {
                  const auto o = n->requested().index();
                  extra.emplace_back(link::OutcomeRequest{n->id(), static_cast<std::uint16_t>(o),
                                                          n->required_autonomy(o).value_or(Autonomy::off)});
                }
                if (n->held()) {
                  extra.emplace_back(link::OutcomeHeld{n->id(), static_cast<std::uint16_t>(n->held().index())});
                }
              }
            }
            server_->send(s, std::move(snap));
            for (auto& x : extra) server_->send(s, std::move(x));
            accept(s, id);
          });
        } else if constexpr (std::is_same_v<M, link::StructureRequest>) {
          const std::lock_guard lock(mutex_);
          if (!running_)
            return refuse(session, id, link::FeedbackCode::not_running,
                          "no behavior has run yet: there is no structure to send");
          server_->send(session.id, link::Structure{id, running_->id, model::to_json(*running_->document)});
          accept(session.id, id);
        } else if constexpr (std::is_same_v<M, link::UserdataRequest>) {
          executive_.post([this, s = session.id, request = m](const Behavior* b) {
            if (!b || !b->running()) {
              return server_->send(s, link::CommandFeedback::refuse(request.id, link::FeedbackCode::not_running,
                                                                    "no behavior is running"));
            }
            std::string path = request.path;
            if (path.empty()) {
              const auto states = b->active_states();
              if (states.size() != 1) {
                return server_->send(s,
                                     link::CommandFeedback::refuse(request.id, link::FeedbackCode::rejected,
                                                                   "several states are active: name the one to read"));
              }
              path = states.front()->path();
            }
            try {
              const Value* v = b->userdata_of(path, request.key);
              server_->send(s, link::UserdataValue{request.id, path, request.key, v != nullptr, v ? *v : Value()});
              accept(s, request.id);
            } catch (const std::exception& e) {
              server_->send(s, link::CommandFeedback::refuse(request.id, link::FeedbackCode::rejected, e.what()));
            }
          });
        } else {
          refuse(session, id, link::FeedbackCode::unexpected,
                 "the robot does not take '" + std::string(link::name_of(message)) + "' messages");
        }
      },
      message);
}

engine::Preparation Onboard::prepare(Version version, const BehaviorOptions& options, bool for_switch) const {
  version.json.reset();  // the running version's only holder patches it in place
  model::BehaviorSet behaviors;
  {
    const std::lock_guard lock(mutex_);
    behaviors = library_;
  }
  return [version = std::move(version), behaviors = std::move(behaviors), registry = registry_, options, for_switch,
          compiled = compiled_]() {
    // On the worker thread: check and build while the running behavior keeps ticking.
    model::BuildOptions build{
        .parameters = version.parameters, .inputs = options.inputs, .autonomy = options.autonomy, .breakpoints = {}};
    const StateRegistry* states = registry.get();
    StateRegistry with_manual_states;
    if (compiled) {
      if (auto behavior = compiled->find(version.document->name, version.hash)) {
        return codegen::prepare(std::move(behavior), registry,
                                {.build = std::move(build),
                                 .compiled = compiled->library(),
                                 .documents = behaviors.resolver(),
                                 .check = true})();
      }
      // An edited version of a compiled behavior runs interpreted, with the state classes of the
      // compiled one's manual sections.
      if (const auto base = compiled->library()->find(version.document->name)) {
        with_manual_states = base->states_with(*registry);
        states = &with_manual_states;
      }
    }
    const auto diagnostics = model::check(*version.document, *states, behaviors.resolver(), {.warnings = false});
    if (model::has_errors(diagnostics)) {
      throw LogicError(std::string(for_switch ? "" : "'" + version.document->name + "' ") +
                       "fails the consistency check: " + first_errors(diagnostics));
    }
    return engine::Prepared{model::build_behavior(*version.document, *states, behaviors.resolver(), std::move(build)),
                            version.document->name, version.id};
  };
}

void Onboard::on_start(const link::SessionInfo& session, const link::Start& start) {
  auto json = std::make_shared<Value>();
  std::string own_hash;
  {
    const std::lock_guard lock(mutex_);
    const auto base = library_.find(start.behavior);
    if (base) {
      *json = model::to_json(*base);
      own_hash = hashes_[start.behavior];
    }
    if (std::holds_alternative<std::monostate>(start.revision) || std::holds_alternative<link::Patch>(start.revision)) {
      if (!base) {
        return refuse(session, start.id, link::FeedbackCode::unknown_behavior,
                      "the robot has no behavior '" + start.behavior + "' in its library: send the whole document");
      }
    }
  }
  if (const auto* patch = std::get_if<link::Patch>(&start.revision)) {
    try {
      json->patch_inplace(patch->operations);
    } catch (const std::exception& e) {
      return refuse(session, start.id, link::FeedbackCode::patch,
                    "the patch does not apply to the robot's version " + own_hash + " of '" + start.behavior +
                        "': " + e.what() + "; send the whole document");
    }
  } else if (const auto* whole = std::get_if<link::Document>(&start.revision)) {
    *json = whole->content;
  }
  model::ParseResult parsed = model::document_from_json(*json, "start of '" + start.behavior + "'");
  if (!parsed.ok())
    return refuse(session, start.id, link::FeedbackCode::invalid,
                  "the document is not valid: " + first_errors(parsed.diagnostics));
  Version v;
  v.hash = model::document_hash(parsed.document);
  if (!start.hash.empty() && v.hash != start.hash) {
    return refuse(session, start.id, link::FeedbackCode::version,
                  "version mismatch: the document the robot has (or built from the patch) is " + v.hash + ", not " +
                      start.hash + "; send a patch against " + own_hash + " or the whole document");
  }
  v.id = model::behavior_id_of(v.hash);
  try {
    v.parameters = model::resolve_behavior_parameters(parsed.document, pairs_of(start.parameters));
  } catch (const std::exception& e) {
    return refuse(session, start.id, link::FeedbackCode::parameters, e.what());
  }
  v.document = std::make_shared<const model::Document>(std::move(parsed.document));
  keep_json(*json, *v.document);
  v.json = std::move(json);
  BehaviorOptions options;
  options.inputs = pairs_of(start.inputs);
  options.autonomy = start.autonomy.value_or(Autonomy::high);
  auto preparation = prepare(v, options, false);
  {
    const std::lock_guard lock(mutex_);
    pending_[start.id] = std::move(v);
    senders_[start.id] = session.id;
  }
  executive_.start(std::move(preparation), start.id, start.autonomy);
}

void Onboard::on_switch(const link::SessionInfo& session, const link::Switch& request) {
  Version running;
  {
    const std::lock_guard lock(mutex_);
    if (!running_)
      return refuse(session, request.id, link::FeedbackCode::not_running, "switch refused: no behavior runs");
    running = *running_;
    running_->json.reset();  // taken: patched below, it becomes the next version's JSON
  }
  if (request.base != 0 && request.base != running.id) {
    return refuse(session, request.id, link::FeedbackCode::version,
                  "switch refused: the new version was made against behavior " + std::to_string(request.base) +
                      ", but " + std::to_string(running.id) + " runs; attach and edit the running version");
  }
  std::shared_ptr<Value> json = std::move(running.json);
  if (const auto* patch = std::get_if<link::Patch>(&request.revision)) {
    // In place when nobody else holds it (the usual case): a large document is not copied.
    if (!json || json.use_count() > 1) {
      json = std::make_shared<Value>(json ? *json : model::to_json(*running.document));
    }
    try {
      json->patch_inplace(patch->operations);
    } catch (const std::exception& e) {
      return refuse(session, request.id, link::FeedbackCode::patch,
                    std::string("switch refused: the patch does not apply: ") + e.what());
    }
  } else {
    json = std::make_shared<Value>(std::get<link::Document>(request.revision).content);
  }
  model::ParseResult parsed = model::document_from_json(*json, "switch of '" + running.document->name + "'");
  if (!parsed.ok()) {
    return refuse(session, request.id, link::FeedbackCode::invalid,
                  "switch refused: the new version is not valid: " + first_errors(parsed.diagnostics));
  }
  Version next;
  next.hash = model::document_hash(parsed.document);
  if (!request.hash.empty() && next.hash != request.hash) {
    return refuse(session, request.id, link::FeedbackCode::version,
                  "switch refused: the robot built version " + next.hash + " from the patch, not " + request.hash);
  }
  next.id = model::behavior_id_of(next.hash);
  next.parameters = running.parameters;
  next.document = std::make_shared<const model::Document>(std::move(parsed.document));
  const auto document = next.document;
  auto preparation = prepare(next, {}, true);
  {
    const std::lock_guard lock(mutex_);
    pending_[request.id] = std::move(next);
    senders_[request.id] = session.id;
  }
  executive_.switch_to(std::move(preparation), request.id);
  // While the worker checks and builds B', off the way to B' ticking: the JSON the next patch applies
  // to. The version may be running already, or refused (then the JSON is not needed).
  keep_json(*json, *document);
  const std::lock_guard lock(mutex_);
  if (const auto it = pending_.find(request.id); it != pending_.end()) {
    it->second.json = std::move(json);
  } else if (running_ && running_->document == document) {
    running_->json = std::move(json);
  }
}

void Onboard::keep_json(Value& json, const model::Document& document) {
  // A patch made by diffing two versions' JSON (as stations do) gives exactly the new one's.
  if (!model::is_json_of(json, document)) json = model::to_json(document);
}

}  // namespace tandem::onboard
