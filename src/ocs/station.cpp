// The station between the robot and its clients: the link to the robot, the mirror, and the
// protocol clients on the station's own endpoint. The HTTP routes are in api.cpp.

#include <iostream>

#include "station_impl.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/model/json.hpp"

namespace tandem::ocs {

namespace {

/// Structures kept for versions that ran (a switch back, a restart of the same version).
constexpr std::size_t kStructureCache = 32;

[[nodiscard]] std::string url_of(const link::ClientOptions& o) {
  return "ws://" + o.host + ":" + std::to_string(o.port) + o.target;
}

}  // namespace

Station::Impl::Impl(std::shared_ptr<const StateRegistry> registry, StationOptions options)
    : registry_(std::move(registry)),
      options_(std::move(options)),
      library_(options_.library.empty() ? std::filesystem::path(".") : options_.library),
      mirror_(options_.resync_after) {
  for (const auto& dir : options_.robot_library) {
    for (const auto& d : robot_library_.load_directory(dir)) log(d.severity, "robot library: " + model::format(d));
  }
  if (!options_.behavior_path.empty()) {
    auto compiled = std::make_shared<codegen::CompiledLibrary>();
    const codegen::BehaviorReport report = compiled->load(options_.behavior_path);
    for (const auto& f : report.failed) log(Severity::error, f.error);
    for (const auto& w : report.warnings) log(Severity::warning, w);
    auto states = std::make_shared<StateRegistry>(*registry_);
    for (const auto& name : compiled->register_states(*states)) {
      log(Severity::warning,
          "state '" + name + "' of a behavior plugin is in the state library already; that one is listed");
    }
    registry_ = std::move(states);
    // As on the robot: a document of the same name in the robot's library stays its version.
    for (const auto& name : compiled->names()) (void)robot_library_.add(compiled->find(name)->document_ptr());
    compiled_ = std::move(compiled);
  }
  ServerOptions server = options_.server;
  server.robot_name = [this] {
    const std::lock_guard lock(mutex_);
    return welcome_ ? welcome_->robot : options_.name;
  };
  ServerCallbacks callbacks;
  callbacks.on_message = [this](const link::SessionInfo& s, link::Message m) { on_client_message(s, std::move(m)); };
  // A client that connects sees the site at once: the latest value of every telemetry topic.
  callbacks.on_open = [this](const link::SessionInfo& s) {
    const std::lock_guard lock(mutex_);
    for (const auto& [topic, data] : telemetry_)
      server_->send(s.id, Outgoing{link::Telemetry{topic, data}, std::nullopt});
  };
  callbacks.on_http = [this](HttpRequest request, Respond respond) { on_http(std::move(request), std::move(respond)); };
  callbacks.on_log = [this](Severity s, const std::string& text) { log(s, text); };
  server_ = std::make_unique<StationServer>(std::move(server), std::move(callbacks));
  port_ = server_->port();
  if (options_.robot) {
    link::ClientOptions client = *options_.robot;
    client.name = options_.name;
    link::ClientCallbacks cb;
    cb.on_connected = [this](const link::Welcome& w) { on_connected(w); };
    cb.on_disconnected = [this](const std::string& reason) { on_disconnected(reason); };
    cb.on_refused = [this](const link::Refusal& r) { on_refused(r); };
    cb.on_message = [this](link::Message m) { on_robot_message(std::move(m)); };
    cb.on_log = [this](Severity s, const std::string& text) {
      if (s >= Severity::warning) log(s, text);
    };
    client_ = std::make_unique<link::WebSocketClient>(std::move(client), std::move(cb));
  }
  keeper_ = std::thread([this] { housekeeping(); });
  // Last: the robot's callbacks use client_ and everything above.
  if (client_) client_->start();
}

Station::Impl::~Impl() {
  stop();
}

void Station::Impl::stop() {
  {
    const std::lock_guard lock(keeper_mutex_);
    if (stopping_) return;
    stopping_ = true;
  }
  keeper_wake_.notify_all();
  if (keeper_.joinable()) keeper_.join();
  // Neither side's callbacks may run once stop() returns; neither is stopped with the lock held.
  if (client_) client_->stop();
  server_->stop();
  const std::lock_guard lock(mutex_);
  for (auto& [id, w] : waiting_) w.respond(HttpResponse::error(503, "the station is stopping"));
  waiting_.clear();
}

void Station::Impl::log(Severity severity, const std::string& text) const {
  if (options_.log) return options_.log(severity, text);
  std::cerr << "[" << to_string(severity) << "] " << text << "\n";
}

bool Station::Impl::connected() const {
  const std::lock_guard lock(mutex_);
  return connected_;
}

bool Station::Impl::in_sync() const {
  const std::lock_guard lock(mutex_);
  return connected_ && mirror_.attached() && mirror_.in_sync();
}

model::BehaviorSet Station::Impl::behaviors() const {
  model::BehaviorSet set = library_.behaviors();
  for (const auto& name : robot_library_.names()) (void)set.add(robot_library_.find(name));
  return set;
}

// ---------------------------------------------------------------------------------------------
// The robot's side

CommandId Station::Impl::send_own(link::Message message) {
  const CommandId id = client_->next_command_id();
  link::set_command_id(message, id);
  own_.insert(id);
  const link::MessageType type = link::type_of(message);
  client_->send(std::move(message), [this, id, type](const link::CommandFeedback& f) {
    const std::lock_guard lock(mutex_);
    own_.erase(id);
    if (type == link::MessageType::sync || type == link::MessageType::attach) mirror_.sync_done();
    if (type == link::MessageType::structure_request && structure_request_ == id) structure_request_ = 0;
    if (!f.accepted) {
      log(Severity::warning,
          "station: the robot refused the station's " + std::string(link::name_of(type)) + ": " + f.reason);
    }
  });
  return id;
}

void Station::Impl::on_connected(const link::Welcome& welcome) {
  const std::lock_guard lock(mutex_);
  connected_ = true;
  ++connections_;
  refused_.clear();
  // A robot numbers its sessions from 1: a number that does not grow means another robot process.
  restarted_ = last_session_ != 0 && welcome.session <= last_session_;
  if (restarted_) ++restarts_;
  reattaching_ = connections_ > 1;
  last_session_ = welcome.session;
  welcome_ = welcome;
  mirror_.link_lost();
  last_link_event_ = "connected to '" + welcome.robot + "' as " + std::string(link::to_string(welcome.role)) +
                     ", session " + std::to_string(welcome.session);
  log(Severity::info, "station: " + last_link_event_);
  send_own(link::Attach{});
  announce(link::LogLine{Severity::info, 0, "station: " + last_link_event_}, "link_up");
  if (restarted_) {
    announce(link::LogLine{Severity::warning, 0,
                           "station: robot '" + welcome.robot + "' restarted (its session numbers started again)"},
             "robot_restarted");
  }
}

void Station::Impl::on_disconnected(const std::string& reason) {
  const std::lock_guard lock(mutex_);
  connected_ = false;
  followed_ = mirror_.behavior();
  followed_name_ = mirror_.name();
  mirror_.link_lost();
  structure_request_ = 0;
  last_link_event_ = "lost the link to the robot: " + reason;
  log(Severity::warning, "station: " + last_link_event_ + "; reconnecting");
  refuse_parked("the station lost the link to the robot (" + reason + "); it is reconnecting");
  announce(link::LogLine{Severity::warning, 0, "station: " + last_link_event_ + "; reconnecting"}, "link_down");
}

void Station::Impl::on_refused(const link::Refusal& refusal) {
  const std::lock_guard lock(mutex_);
  refused_ = std::string(link::to_string(refusal.code)) + ": " + refusal.reason;
  last_link_event_ = "the robot refused the station: " + refused_;
  log(link::is_permanent(refusal.code) ? Severity::error : Severity::warning, "station: " + last_link_event_);
}

void Station::Impl::announce(const link::Message& message, const std::string& event) {
  Value j = mirror_.annotate(message);
  j["origin"] = "station";
  j["event"] = event;
  server_->broadcast(Outgoing{message, std::move(j)});
}

Outgoing Station::Impl::annotated(const link::Message& message) const {
  if (std::holds_alternative<link::CommandFeedback>(message)) return Outgoing{message, std::nullopt};
  return Outgoing{message, mirror_.annotate(message)};
}

void Station::Impl::adopt_structure(const std::shared_ptr<const model::Document>& document,
                                    const std::vector<std::pair<std::string, Value>>& parameters) {
  const model::BehaviorSet set = behaviors();
  auto structure =
      std::make_shared<const Structure>(Structure::of(document, registry_.get(), set.resolver(), parameters));
  for (const auto& missing : structure->missing()) {
    log(Severity::warning, "station: behavior '" + document->name + "' embeds '" + missing +
                               "', which the station's library lacks: the mirror cannot follow inside it");
  }
  if (structures_.size() >= kStructureCache && structures_.count(structure->behavior_id()) == 0) {
    structures_.erase(structures_.begin());
  }
  structures_[structure->behavior_id()] = structure;
  mirror_.set_structure(structure);
}

bool Station::Impl::find_structure(link::BehaviorId id) {
  if (const auto it = structures_.find(id); it != structures_.end()) {
    mirror_.set_structure(it->second);
    return true;
  }
  const auto matches = [id](const model::Document& d) { return model::behavior_id_of(model::document_hash(d)) == id; };
  const model::BehaviorSet set = behaviors();
  for (const auto& name : set.names()) {
    const auto d = set.find(name);
    if (matches(*d)) {
      adopt_structure(d, {});
      return true;
    }
  }
  return false;
}

void Station::Impl::follow_up(const Mirror::Effect& effect) {
  if (!client_ || !connected_) return;
  if (effect.resync) {
    log(Severity::info, "station: the mirror resynchronises (sync -> snapshot)");
    send_own(link::Sync{});
  }
  if (mirror_.running() && !mirror_.knows_structure() && !find_structure(mirror_.behavior()) &&
      structure_request_ == 0) {
    structure_request_ = send_own(link::StructureRequest{});
  }
}

void Station::Impl::on_robot_message(link::Message message) {
  if (options_.drop_from_robot && options_.drop_from_robot(message)) {
    const std::lock_guard lock(mutex_);
    ++dropped_;
    return;
  }
  const std::lock_guard lock(mutex_);
  // Replies carry the command id they answer: the station's own, a client's, or an HTTP request's.
  const auto relay = [&](CommandId command, auto reply) {
    if (const auto w = waiting_.find(command); w != waiting_.end()) {
      w->second.reply = reply;
      return true;
    }
    const auto f = forwarded_.find(command);
    if (f == forwarded_.end()) return false;
    reply.command = f->second.client_command;
    this->reply(f->second.session, reply);
    return true;
  };
  if (std::holds_alternative<link::CommandFeedback>(message)) return;  // the commands' handlers take them
  if (auto* t = std::get_if<link::Telemetry>(&message)) {
    telemetry_[t->topic] = t->data;
    server_->broadcast(Outgoing{std::move(message), std::nullopt});
    return;
  }
  if (auto* s = std::get_if<link::Structure>(&message)) {
    const bool own = own_.count(s->command) > 0;
    if (own || (mirror_.running() && s->behavior == mirror_.behavior() && !mirror_.knows_structure())) {
      model::ParseResult parsed =
          model::document_from_json(s->document, "structure of behavior " + std::to_string(s->behavior));
      if (parsed.ok()) {
        adopt_structure(std::make_shared<const model::Document>(std::move(parsed.document)), {});
        answer_parked();
      } else {
        log(Severity::warning, "station: the robot's structure does not read: " +
                                   (parsed.diagnostics.empty() ? std::string() : model::format(parsed.diagnostics[0])));
      }
    }
    if (!own) relay(s->command, *s);
    return;
  }
  if (auto* u = std::get_if<link::UserdataValue>(&message)) {
    relay(u->command, *u);
    return;
  }
  if (auto* snap = std::get_if<link::Snapshot>(&message)) {
    if (own_.count(snap->command) == 0) {
      relay(snap->command, *snap);
      return;
    }
    const Mirror::Effect effect = mirror_.apply(message);
    link::Snapshot shown = mirror_.snapshot(0);
    const bool first = !reattaching_ && connections_ == 1 && mirror_.resyncs() == 0;
    announce(shown, reattaching_ || first ? "attached" : "resynced");
    if (reattaching_) {
      reattaching_ = false;
      if (followed_ != 0 && snap->behavior != followed_) {
        const std::string what = "behavior '" + followed_name_ + "' (" + std::to_string(followed_) + ")";
        const std::string text =
            snap->behavior == 0
                ? what + " is gone: the robot " + (restarted_ ? "restarted" : "ended it while the link was down")
                : what + " no longer runs: the robot runs '" + snap->name + "' (" + std::to_string(snap->behavior) +
                      ") now";
        log(Severity::warning, "station: " + text);
        announce(link::LogLine{Severity::warning, 0, "station: " + text}, "behavior_gone");
        if (snap->behavior == 0) announce(link::Status{link::StatusKind::ready, 0, "", text, 0}, "behavior_gone");
      }
      followed_ = 0;
    }
    follow_up(effect);
    answer_parked();
    return;
  }
  // Events, status, heartbeats, log lines: the mirror follows them and every client sees them.
  link::Message shown = message;
  if (auto* st = std::get_if<link::Status>(&shown); st && st->command != 0) {
    if (const auto f = forwarded_.find(st->command); f != forwarded_.end()) st->command = f->second.client_command;
  }
  const Mirror::Effect effect = mirror_.apply(message);
  if (const auto* st = std::get_if<link::Status>(&message);
      st && (st->kind == link::StatusKind::started || st->kind == link::StatusKind::switched)) {
    if (const auto it = sent_.find(st->command); it != sent_.end()) {
      if (it->second.document && model::behavior_id_of(model::document_hash(*it->second.document)) == st->behavior) {
        adopt_structure(it->second.document, it->second.parameters);
      }
    }
  }
  server_->broadcast(annotated(shown));
  follow_up(effect);
}

void Station::Impl::answer_parked() {
  std::vector<Parked> keep;
  for (const Parked& p : parked_) {
    const bool structure = p.type == link::MessageType::structure_request;
    if ((!structure && mirror_.attached()) || (structure && mirror_.structure())) {
      answer_locally(p.session, p.command, p.type);
    } else {
      keep.push_back(p);
    }
  }
  parked_.swap(keep);
}

void Station::Impl::refuse_parked(const std::string& reason) {
  for (const Parked& p : parked_) {
    feedback(p.session, link::CommandFeedback::refuse(p.command, link::FeedbackCode::unavailable, reason));
  }
  parked_.clear();
}

void Station::Impl::housekeeping() {
  std::unique_lock wait_lock(keeper_mutex_);
  while (!stopping_) {
    keeper_wake_.wait_for(wait_lock, std::chrono::milliseconds(250));
    if (stopping_) break;
    const auto now = Clock::now();
    const std::lock_guard lock(mutex_);
    std::vector<Parked> keep;
    for (const Parked& p : parked_) {
      if (p.deadline > now) {
        keep.push_back(p);
        continue;
      }
      feedback(p.session,
               link::CommandFeedback::refuse(
                   p.command, link::FeedbackCode::unavailable,
                   connected_ ? "the station has not attached to the robot yet: try again"
                              : "the station is not connected to the robot" +
                                    (last_link_event_.empty() ? std::string() : " (" + last_link_event_ + ")")));
    }
    parked_.swap(keep);
    for (auto it = waiting_.begin(); it != waiting_.end();) {
      if (it->second.deadline > now) {
        ++it;
        continue;
      }
      it->second.respond(HttpResponse::error(504,
                                             "no feedback from the robot within " +
                                                 std::to_string(options_.command_timeout.count() / 1000) +
                                                 " s; the command may still apply",
                                             {{"command", it->first}}));
      it = waiting_.erase(it);
    }
  }
}

// ---------------------------------------------------------------------------------------------
// The clients' side

void Station::Impl::reply(link::SessionId session, const link::Message& message) {
  server_->send(session, annotated(message));
}

void Station::Impl::feedback(link::SessionId session, const link::CommandFeedback& f) {
  dedup_.complete(f);
  server_->send(session, Outgoing{f, std::nullopt});
}

void Station::Impl::answer_locally(link::SessionId session, CommandId command, link::MessageType type) {
  if (type == link::MessageType::structure_request) {
    const auto& s = mirror_.structure();
    if (!s) {
      return feedback(session, link::CommandFeedback::refuse(command, link::FeedbackCode::not_running,
                                                             "no behavior has run yet: there is no structure to send"));
    }
    reply(session, link::Structure{command, s->behavior_id(), model::to_json(*s->document())});
    return feedback(session, link::CommandFeedback::accept(command));
  }
  reply(session, mirror_.snapshot(command));
  if (mirror_.running()) {
    for (const auto& p : mirror_.pending()) reply(session, p);
  }
  feedback(session, link::CommandFeedback::accept(command));
}

void Station::Impl::on_client_message(const link::SessionInfo& session, link::Message message) {
  const CommandId id = link::command_id_of(message).value_or(0);
  // The client's own role, never the station's: a command beyond it goes nowhere.
  if (const link::Permission permission = link::authorize(session.role, message); !permission) {
    log(Severity::info, "station: client " + session.user + " (" + std::string(link::to_string(session.role)) +
                            "): command " + std::to_string(id) + " " + permission.reason);
    server_->send(session.id, Outgoing{link::CommandFeedback::refuse(id, link::FeedbackCode::role, permission.reason),
                                       std::nullopt});
    return;
  }
  const auto admission = dedup_.admit(id);
  if (admission.verdict == link::Deduplicator::Verdict::pending) return;
  if (admission.verdict == link::Deduplicator::Verdict::answered) {
    server_->send(session.id, Outgoing{*admission.feedback, std::nullopt});
    return;
  }
  // A start by name starts the station's version, the one operators edit (as POST /api/start).
  if (const auto* start = std::get_if<link::Start>(&message);
      client_ && start && std::holds_alternative<std::monostate>(start->revision) && start->hash.empty() &&
      library_.find_by_name(start->behavior)) {
    return start_for_client(session, id, *start);
  }
  const std::lock_guard lock(mutex_);
  const link::MessageType type = link::type_of(message);
  const bool local = type == link::MessageType::attach || type == link::MessageType::sync ||
                     type == link::MessageType::structure_request;
  if (local) {
    const bool structure = type == link::MessageType::structure_request;
    if ((!structure && mirror_.attached()) || (structure && mirror_.structure())) {
      return answer_locally(session.id, id, type);
    }
    if (!client_) {
      return feedback(session.id, link::CommandFeedback::refuse(id, link::FeedbackCode::unavailable, kNoRobot));
    }
    if (structure && connected_) return forward(session, id, std::move(message));
    parked_.push_back({session.id, id, type, Clock::now() + options_.command_timeout});
    return;
  }
  if (!client_) {
    return feedback(session.id, link::CommandFeedback::refuse(id, link::FeedbackCode::unavailable, kNoRobot));
  }
  forward(session, id, std::move(message));
}

void Station::Impl::forward(const link::SessionInfo& session, CommandId command, link::Message message) {
  const CommandId sid = client_->next_command_id();
  link::set_command_id(message, sid);
  forwarded_[sid] = {session.id, command};
  // A version sent whole is known at once: the mirror needs no structure request for it.
  const auto remember = [&](const Value& json) {
    model::ParseResult parsed = model::document_from_json(json);
    if (parsed.ok()) sent_[sid].document = std::make_shared<const model::Document>(std::move(parsed.document));
  };
  if (const auto* start = std::get_if<link::Start>(&message)) {
    if (const auto* d = std::get_if<link::Document>(&start->revision)) remember(d->content);
  } else if (const auto* sw = std::get_if<link::Switch>(&message)) {
    if (const auto* d = std::get_if<link::Document>(&sw->revision)) {
      remember(d->content);
    } else if (const auto* p = std::get_if<link::Patch>(&sw->revision); p && mirror_.knows_structure()) {
      try {
        remember(model::to_json(*mirror_.structure()->document()).patch(p->operations));
      } catch (const std::exception&) {  // NOLINT(bugprone-empty-catch): the robot will say why
      }
    }
  }
  client_->send(std::move(message), [this, sid](const link::CommandFeedback& f) {
    const std::lock_guard lock(mutex_);
    sent_.erase(sid);
    const auto it = forwarded_.find(sid);
    if (it == forwarded_.end()) return;
    const Forward to = it->second;
    forwarded_.erase(it);
    feedback(to.session, {to.client_command, f.accepted, f.reason, f.code});
  });
}

CommandId Station::Impl::send_for_http(link::Message message, Respond respond, HttpAnswer answer) {
  const CommandId sid = client_->next_command_id();
  link::set_command_id(message, sid);
  waiting_[sid] = {std::move(respond), Clock::now() + options_.command_timeout, std::move(answer), std::nullopt};
  client_->send(std::move(message), [this, sid](const link::CommandFeedback& f) {
    const std::lock_guard lock(mutex_);
    const auto it = waiting_.find(sid);
    sent_.erase(sid);
    if (it == waiting_.end()) return;  // answered already: it timed out
    Waiting w = std::move(it->second);
    waiting_.erase(it);
    w.answer(f, w.reply, std::move(w.respond));
  });
  return sid;
}

// ---------------------------------------------------------------------------------------------
// Queries

Value Station::Impl::status() const {
  const std::lock_guard lock(mutex_);
  Value robot = Value::object();
  robot["configured"] = options_.robot.has_value();
  if (options_.robot) robot["url"] = url_of(*options_.robot);
  robot["connected"] = connected_;
  robot["name"] = welcome_ ? welcome_->robot : std::string();
  robot["session"] = welcome_ ? welcome_->session : 0;
  robot["role"] = welcome_ ? std::string(link::to_string(welcome_->role)) : std::string();
  robot["connections"] = connections_;
  robot["restarts"] = restarts_;
  robot["last_event"] = last_link_event_;
  if (!refused_.empty()) robot["refused"] = refused_;
  Value clients = Value::array();
  for (const auto& s : server_->sessions()) {
    clients.push_back({{"session", s.id},
                       {"user", s.user},
                       {"role", std::string(link::to_string(s.role))},
                       {"client", s.client},
                       {"encoding", std::string(link::to_string(s.encoding))},
                       {"peer", s.peer}});
  }
  Value mirror = {{"attached", mirror_.attached()},
                  {"running", mirror_.running()},
                  {"behavior", mirror_.behavior()},
                  {"name", mirror_.running() ? mirror_.name() : std::string()},
                  {"in_sync", mirror_.in_sync()},
                  {"resyncs", mirror_.resyncs()},
                  {"structure_known", mirror_.knows_structure()}};
  return {{"station", options_.name},
          {"protocol", link::protocol_version},
          {"robot", std::move(robot)},
          {"clients", std::move(clients)},
          {"library", {{"directory", library_.directory().string()}, {"robot_library", robot_library_.size()}}},
          {"states", registry_->size()},
          {"mirror", std::move(mirror)},
          {"dropped", dropped_}};
}

Value Station::Impl::telemetry_json() const {
  const std::lock_guard lock(mutex_);
  Value j = Value::object();
  for (const auto& [topic, data] : telemetry_) j[topic] = data;
  return j;
}

Value Station::Impl::mirror_json() const {
  const std::lock_guard lock(mutex_);
  Value j = mirror_.to_json();
  j["connected"] = connected_;
  return j;
}

// ---------------------------------------------------------------------------------------------

Station::Station(std::shared_ptr<const StateRegistry> registry, StationOptions options)
    : impl_(std::make_unique<Impl>(std::move(registry), std::move(options))) {}
Station::~Station() = default;
std::uint16_t Station::port() const noexcept {
  return impl_->port();
}
Value Station::status() const {
  return impl_->status();
}
Value Station::mirror() const {
  return impl_->mirror_json();
}
bool Station::connected() const {
  return impl_->connected();
}
bool Station::in_sync() const {
  return impl_->in_sync();
}
void Station::stop() {
  impl_->stop();
}

}  // namespace tandem::ocs
