// The station's HTTP API (docs/ocs.md): status and mirror, the behavior library, the state
// library, check and format, starts and switches from the library, and protocol commands.
// Every route needs "Authorization: Bearer TOKEN" with a token of the station's tokens file; the
// token's role decides what it may do, exactly as on the WebSocket endpoint.

#include "station_impl.hpp"
#include "tandem/link/auth.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/library.hpp"

namespace tandem::ocs {

namespace {

[[nodiscard]] Value entry_json(const LibraryEntry& e) {
  Value j = {{"file", e.file}, {"version", e.version}, {"ok", e.ok}};
  if (e.ok) {
    j["name"] = e.name;
    j["hash"] = e.hash;
    j["description"] = e.description;
    j["tags"] = e.tags;
  } else {
    j["diagnostics"] = model::to_json(e.diagnostics);
  }
  return j;
}

/// The version a request names: "If-Match" (quotes and W/ dropped), else ?base=, else nullopt.
[[nodiscard]] std::optional<std::string> base_of(const HttpRequest& request) {
  std::string tag = request.header("if-match");
  if (!tag.empty() && tag != "*") {
    if (tag.starts_with("W/")) tag.erase(0, 2);
    if (tag.size() >= 2 && tag.front() == '"' && tag.back() == '"') tag = tag.substr(1, tag.size() - 2);
    return tag;
  }
  if (const auto it = request.query.find("base"); it != request.query.end()) return it->second;
  return std::nullopt;
}

[[nodiscard]] bool is_json(const HttpRequest& request) {
  return request.header("content-type").find("json") != std::string::npos;
}

[[nodiscard]] std::string etag(const std::string& version) {
  return "\"" + version + "\"";
}

/// A document from a body: {"text": YAML} or {"document": JSON}, or the YAML text itself.
struct Source {
  model::ParseResult parsed;
  std::string text;   ///< the YAML as sent, or written from the document
  std::string error;  ///< why there is no document to speak of (a 400)
};

[[nodiscard]] Source source_of(const HttpRequest& request, const Value* body, const Library& library) {
  Source s;
  if (body == nullptr) {
    s.text = request.body;
    s.parsed = model::parse_document(s.text, "request");
    return s;
  }
  if (body->contains("file")) {
    if (!(*body)["file"].is_string()) {
      s.error = "\"file\" must be a file name of the library";
      return s;
    }
    const auto file = library.read((*body)["file"].get<std::string>());
    if (!file) {
      s.error = "the library has no file '" + (*body)["file"].get<std::string>() + "'";
      return s;
    }
    s.text = file->text;
    s.parsed = file->parsed;
    return s;
  }
  if (body->contains("text")) {
    if (!(*body)["text"].is_string()) {
      s.error = "\"text\" must be the document's YAML text";
      return s;
    }
    s.text = (*body)["text"].get<std::string>();
    s.parsed = model::parse_document(s.text, "request");
    return s;
  }
  if (body->contains("document")) {
    s.parsed = model::document_from_json((*body)["document"], "request");
    if (s.parsed.ok()) s.text = model::write_document(s.parsed.document);
    return s;
  }
  s.error = "give the document as \"file\" (of the library), \"text\" (YAML) or \"document\" (JSON)";
  return s;
}

[[nodiscard]] HttpResponse invalid(const std::string& message, const std::vector<model::Diagnostic>& diagnostics) {
  return HttpResponse::error(422, message, {{"diagnostics", model::to_json(diagnostics)}});
}

[[nodiscard]] std::vector<std::pair<std::string, Value>> pairs_of(const Value& object) {
  std::vector<std::pair<std::string, Value>> out;
  if (object.is_object()) {
    for (const auto& [k, v] : object.items()) out.emplace_back(k, v);
  }
  return out;
}

[[nodiscard]] Value feedback_json(const link::CommandFeedback& f) {
  return {{"command", f.command}, {"accepted", f.accepted}, {"reason", f.reason}, {"code", link::to_string(f.code)}};
}

/// The refusal code of an HTTP answer that carries no feedback of the robot's (the station refused).
[[nodiscard]] link::FeedbackCode code_of_status(int status) noexcept {
  switch (status) {
    case 400:
    case 422: return link::FeedbackCode::invalid;
    case 404: return link::FeedbackCode::unknown_behavior;
    default: return link::FeedbackCode::unavailable;
  }
}

}  // namespace

void Station::Impl::on_http(HttpRequest request, Respond respond) {
  const std::string token = request.bearer_token();
  const auto grant = token.empty() ? std::nullopt : options_.server.tokens.authenticate(token);
  if (!grant) {
    auto r =
        HttpResponse::error(401, token.empty() ? "give your token: \"Authorization: Bearer TOKEN\"" : "unknown token");
    r.headers.emplace_back("WWW-Authenticate", "Bearer realm=\"tandem-ocs\"");
    return respond(std::move(r));
  }
  const link::Role role = grant->role;
  const std::string& path = request.path;
  const std::string& method = request.method;
  const auto only = [&](std::initializer_list<const char*> methods) {
    for (const char* m : methods) {
      if (method == m) return true;
    }
    std::string allow;
    for (const char* m : methods) allow += (allow.empty() ? "" : ", ") + std::string(m);
    auto r = HttpResponse::error(405, method + " is not allowed on " + path);
    r.headers.emplace_back("Allow", allow);
    respond(std::move(r));
    return false;
  };
  const auto needs = [&](link::Role needed) {
    if (static_cast<int>(role) >= static_cast<int>(needed)) return true;
    respond(HttpResponse::error(403, "refused: " + method + " " + path + " needs the " +
                                         std::string(link::to_string(needed)) + " role, this token has " +
                                         std::string(link::to_string(role))));
    return false;
  };
  try {
    if (path == "/api/status") {
      if (only({"GET"})) respond(HttpResponse::json(200, status()));
    } else if (path == "/api/mirror") {
      if (only({"GET"})) respond(HttpResponse::json(200, mirror_json()));
    } else if (path == "/api/telemetry") {
      if (only({"GET"})) respond(HttpResponse::json(200, telemetry_json()));
    } else if (path == "/api/structure") {
      if (!only({"GET"})) return;
      Value s;
      {
        const std::lock_guard lock(mutex_);
        s = structure_json();
      }
      respond(s.is_null() ? HttpResponse::error(404, "the station knows no structure: no behavior has run yet")
                          : HttpResponse::json(200, s));
    } else if (path == "/api/states") {
      if (!only({"GET"})) return;
      Value j = model::library_to_json(*registry_);
      j["source"] = "station";
      respond(HttpResponse::json(200, j));
    } else if (path == "/api/library" || path.starts_with("/api/library/")) {
      const bool writes = method == "PUT" || method == "DELETE";
      if (writes && !needs(link::Role::supervisor)) return;
      respond(library_route(request, role));
    } else if (path == "/api/check") {
      if (only({"POST"})) respond(check_route(request));
    } else if (path == "/api/format") {
      if (only({"POST"})) respond(format_route(request));
    } else if (path == "/api/start") {
      if (only({"POST"}) && needs(link::Role::supervisor)) start_route(request, std::move(respond));
    } else if (path == "/api/switch") {
      if (only({"POST"}) && needs(link::Role::supervisor)) switch_route(request, std::move(respond));
    } else if (path == "/api/command") {
      if (only({"POST"})) command_route(request, role, std::move(respond));
    } else {
      respond(HttpResponse::error(
          404, "no route " + path,
          {{"routes",
            {"/api/status", "/api/mirror", "/api/structure", "/api/states", "/api/library", "/api/library/FILE",
             "/api/check", "/api/format", "/api/start", "/api/switch", "/api/command"}}}));
    }
  } catch (const std::exception& e) {
    log(Severity::error, "station: " + method + " " + path + ": " + e.what());
    respond(HttpResponse::error(500, e.what()));
  }
}

HttpResponse Station::Impl::library_route(const HttpRequest& request, link::Role /*role*/) {
  const std::string& method = request.method;
  if (request.path == "/api/library" || request.path == "/api/library/") {
    if (method != "GET") return HttpResponse::error(405, method + " is not allowed on /api/library");
    Value files = Value::array();
    for (const auto& e : library_.list()) files.push_back(entry_json(e));
    Value compiled = Value::array();
    if (compiled_) {
      for (const auto& name : compiled_->names()) {
        const auto b = compiled_->find(name);
        compiled.push_back({{"name", b->name()},
                            {"hash", b->hash()},
                            {"plugin", b->plugin().file().string()},
                            {"document", model::to_json(b->document())}});
      }
    }
    return HttpResponse::json(
        200,
        {{"directory", library_.directory().string()}, {"files", std::move(files)}, {"compiled", std::move(compiled)}});
  }
  const std::string file = request.path.substr(std::string_view("/api/library/").size());
  if (!is_library_file_name(file)) {
    return HttpResponse::error(400, "'" + file + "' is no library file name (letters, digits, '.', '_', '-'; .yaml)");
  }
  if (method == "GET" || method == "HEAD") {
    const auto f = library_.read(file);
    if (!f) return HttpResponse::error(404, "the library has no file '" + file + "'");
    HttpResponse r;
    if (request.query.count("raw") || request.header("accept").find("yaml") != std::string::npos) {
      r.content_type = "application/yaml";
      r.body = f->text;
    } else {
      Value j = {{"file", f->file},
                 {"version", f->version},
                 {"text", f->text},
                 {"ok", f->parsed.ok()},
                 {"diagnostics", model::to_json(f->parsed.diagnostics)}};
      if (f->parsed.ok()) {
        j["name"] = f->parsed.document.name;
        j["hash"] = f->hash;
        j["document"] = model::to_json(f->parsed.document);
      }
      r = HttpResponse::json(200, j);
    }
    r.headers.emplace_back("ETag", etag(f->version));
    return r;
  }
  if (method == "PUT") {
    std::optional<std::string> base = base_of(request);
    std::string text;
    if (is_json(request)) {
      const Value body = Value::parse(request.body, nullptr, false);
      if (body.is_discarded() || !body.is_object()) return HttpResponse::error(400, "the body is no JSON object");
      if (body.contains("base") && !body["base"].is_null()) {
        if (!body["base"].is_string()) return HttpResponse::error(400, "\"base\" must be the version read");
        base = body["base"].get<std::string>();
      }
      if (body.contains("text") && body["text"].is_string()) {
        text = body["text"].get<std::string>();
      } else if (body.contains("document")) {
        model::ParseResult parsed = model::document_from_json(body["document"], file);
        if (!parsed.ok()) return invalid("the document is not valid: nothing was written", parsed.diagnostics);
        text = model::write_document(parsed.document);
      } else {
        return HttpResponse::error(400, "give \"text\" (YAML) or \"document\" (JSON), and \"base\" (the version read)");
      }
    } else {
      text = request.body;
    }
    const WriteResult w = library_.write(file, text, base);
    switch (w.status) {
      case WriteStatus::written:
      case WriteStatus::created: {
        auto r = HttpResponse::json(
            w.status == WriteStatus::created ? 201 : 200,
            {{"file", file}, {"status", std::string(to_string(w.status))}, {"version", w.version}, {"hash", w.hash}});
        r.headers.emplace_back("ETag", etag(w.version));
        return r;
      }
      case WriteStatus::conflict:
        return HttpResponse::error(
            409, w.message,
            {{"file", file},
             {"current", {{"exists", w.current_exists}, {"version", w.current_version}, {"text", w.current_text}}},
             {"sent", {{"version", version_of(text)}, {"saved_as", w.saved_as}}}});
      default: return invalid(w.message, w.diagnostics);
    }
  }
  if (method == "DELETE") {
    const auto base = base_of(request);
    if (!base) {
      return HttpResponse::error(428, "say which version you remove: \"If-Match: VERSION\" (or ?base=VERSION)");
    }
    const WriteResult w = library_.remove(file, *base);
    switch (w.status) {
      case WriteStatus::removed: return HttpResponse::json(200, {{"file", file}, {"status", "removed"}});
      case WriteStatus::not_found: return HttpResponse::error(404, w.message);
      case WriteStatus::conflict:
        return HttpResponse::error(
            409, w.message,
            {{"file", file},
             {"current", {{"exists", true}, {"version", w.current_version}, {"text", w.current_text}}}});
      default: return HttpResponse::error(500, w.message);
    }
  }
  auto r = HttpResponse::error(405, method + " is not allowed on " + request.path);
  r.headers.emplace_back("Allow", "GET, HEAD, PUT, DELETE");
  return r;
}

HttpResponse Station::Impl::check_route(const HttpRequest& request) {
  Value body;
  if (is_json(request)) {
    body = Value::parse(request.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) return HttpResponse::error(400, "the body is no JSON object");
  }
  const Source s = source_of(request, is_json(request) ? &body : nullptr, library_);
  if (!s.error.empty()) return HttpResponse::error(400, s.error);
  const auto diagnostics = check_document(s.parsed, *registry_, &library_);
  Value j = {{"ok", !model::has_errors(diagnostics)},
             {"errors", model::count(diagnostics, Severity::error)},
             {"warnings", model::count(diagnostics, Severity::warning)},
             {"diagnostics", model::to_json(diagnostics)}};
  if (s.parsed.ok()) {
    j["name"] = s.parsed.document.name;
    j["hash"] = model::document_hash(s.parsed.document);
  }
  return HttpResponse::json(200, j);
}

HttpResponse Station::Impl::format_route(const HttpRequest& request) {
  Value body;
  if (is_json(request)) {
    body = Value::parse(request.body, nullptr, false);
    if (body.is_discarded() || !body.is_object()) return HttpResponse::error(400, "the body is no JSON object");
  }
  const Source s = source_of(request, is_json(request) ? &body : nullptr, library_);
  if (!s.error.empty()) return HttpResponse::error(400, s.error);
  if (!s.parsed.ok()) return invalid("the text is not a behavior document", s.parsed.diagnostics);
  const std::string formatted = model::write_document(s.parsed.document);
  if (request.query.count("raw")) {
    HttpResponse r;
    r.content_type = "application/yaml";
    r.body = formatted;
    return r;
  }
  return HttpResponse::json(200, {{"text", formatted},
                                  {"changed", formatted != s.text},
                                  {"hash", model::document_hash(s.parsed.document)},
                                  {"version", version_of(formatted)}});
}

void Station::Impl::start_route(const HttpRequest& request, Respond respond) {
  const Value body = Value::parse(request.body, nullptr, false);
  if (body.is_discarded() || !body.is_object()) {
    return respond(HttpResponse::error(400,
                                       "give {\"file\": ...} or {\"behavior\": ...}, with \"parameters\", "
                                       "\"inputs\" and \"autonomy\" if wanted"));
  }
  std::shared_ptr<const model::Document> document;
  std::vector<model::Diagnostic> diagnostics;
  if (body.contains("file") && body["file"].is_string()) {
    const auto file = library_.read(body["file"].get<std::string>());
    if (!file)
      return respond(HttpResponse::error(404, "the library has no file '" + body["file"].get<std::string>() + "'"));
    if (!file->parsed.ok()) return respond(invalid("'" + file->file + "' does not read", file->parsed.diagnostics));
    document = std::make_shared<const model::Document>(file->parsed.document);
  } else if (body.contains("behavior") && body["behavior"].is_string()) {
    document = library_.find_by_name(body["behavior"].get<std::string>());
    if (!document) {
      return respond(
          HttpResponse::error(404, "the library has no behavior '" + body["behavior"].get<std::string>() + "'"));
    }
  } else if (body.contains("compiled") && body["compiled"].is_string()) {
    const auto behavior = compiled_ ? compiled_->find(body["compiled"].get<std::string>()) : nullptr;
    if (!behavior) {
      return respond(HttpResponse::error(404, "the station knows no compiled behavior '" +
                                                  body["compiled"].get<std::string>() + "' (give --behavior-path)"));
    }
    document = behavior->document_ptr();
  } else {
    return respond(HttpResponse::error(400,
                                       "name what to start: \"file\" (of the library), \"behavior\" (its name) or "
                                       "\"compiled\" (a compiled behavior)"));
  }
  model::ParseResult parsed;
  parsed.document = *document;
  diagnostics = check_document(parsed, *registry_, &library_);
  if (model::has_errors(diagnostics)) {
    return respond(invalid("'" + document->name + "' fails the consistency check: nothing was sent", diagnostics));
  }
  link::Start start;
  start.behavior = document->name;
  start.hash = model::document_hash(*document);
  if (body.contains("parameters"))
    start.parameters = body["parameters"].is_null() ? Value::object() : body["parameters"];
  if (body.contains("inputs")) start.inputs = body["inputs"].is_null() ? Value::object() : body["inputs"];
  if (!start.parameters.is_object() || !start.inputs.is_object()) {
    return respond(HttpResponse::error(400, "\"parameters\" and \"inputs\" are objects: name -> value"));
  }
  if (body.contains("autonomy") && !body["autonomy"].is_null()) {
    const auto level =
        body["autonomy"].is_string() ? parse_autonomy(body["autonomy"].get<std::string>()) : std::nullopt;
    if (!level) return respond(HttpResponse::error(400, "\"autonomy\" is off, low, high or full"));
    start.autonomy = level;
  }
  const Value json = model::to_json(*document);
  // The robot's own version, when the station has a copy of its library: a patch against it (or
  // nothing at all when it is the same); else the whole document. The robot verifies the hash.
  std::string sent = "document";
  std::size_t operations = 0;
  if (const auto own = robot_library_.find(document->name)) {
    const Value base = model::to_json(*own);
    const Value patch = Value::diff(base, json);
    operations = patch.size();
    if (patch.empty()) {
      sent = "name";
    } else {
      sent = "patch";
      start.revision = link::Patch{patch};
    }
  } else {
    start.revision = link::Document{json};
  }
  const auto parameters = pairs_of(start.parameters);
  const std::lock_guard lock(mutex_);
  if (!client_) return respond(HttpResponse::error(503, kNoRobot));
  if (!connected_) {
    return respond(HttpResponse::error(503, "the station is not connected to the robot: " + last_link_event_));
  }
  const Sent record{document, parameters};
  const auto answer_with = [this](std::string sent, std::size_t operations, std::string hash, bool retried) {
    return [this, sent, operations, hash, retried](const link::CommandFeedback& f, const std::optional<link::Message>&,
                                                   Respond respond) {
      Value j = feedback_json(f);
      j["behavior"] = model::behavior_id_of(hash);
      j["hash"] = hash;
      j["sent"] = sent;
      j["operations"] = operations;
      j["retried"] = retried;
      respond(HttpResponse::json(f.accepted ? 200 : 409, j));
    };
  };
  const auto whole = [this, start, record, json, answer_with, sent, operations](
                         const link::CommandFeedback& f, const std::optional<link::Message>& reply, Respond respond) {
    // The robot's version was not the one the station thought: send the whole document once. Any
    // other refusal would only come again. The code decides, never the reason's words.
    if (!connected_ || !link::wants_whole_document(f.code)) {
      return answer_with(sent, operations, start.hash, false)(f, reply, std::move(respond));
    }
    log(Severity::info, "station: the robot refused the start of '" + start.behavior + "' against its version (" +
                            std::string(link::to_string(f.code)) + ": " + f.reason + "); sending the whole document");
    link::Start again = start;
    again.id = 0;
    again.revision = link::Document{json};
    const CommandId sid =
        send_for_http(std::move(again), std::move(respond), answer_with("document", 0, start.hash, true));
    sent_[sid] = record;
  };
  CommandId sid = 0;
  if (sent == "document") {
    sid = send_for_http(start, std::move(respond), answer_with(sent, operations, start.hash, false));
  } else {
    sid = send_for_http(start, std::move(respond),
                        [whole, answer_with, sent, operations, hash = start.hash](
                            const link::CommandFeedback& f, const std::optional<link::Message>& reply, Respond r) {
                          if (f.accepted) return answer_with(sent, operations, hash, false)(f, reply, std::move(r));
                          whole(f, reply, std::move(r));
                        });
  }
  sent_[sid] = record;
}

void Station::Impl::start_for_client(const link::SessionInfo& session, CommandId command, const link::Start& start) {
  HttpRequest request;
  request.method = "POST";
  request.path = "/api/start";
  Value body = {{"behavior", start.behavior}, {"parameters", start.parameters}, {"inputs", start.inputs}};
  if (start.autonomy) body["autonomy"] = std::string(to_string(*start.autonomy));
  request.body = body.dump();
  const link::SessionId to = session.id;
  start_route(request, [this, to, command](const HttpResponse& response) {
    const Value j = Value::parse(response.body, nullptr, false);
    const bool accepted = response.status == 200 && j.value("accepted", false);
    std::string reason = j.value("error", j.value("reason", std::string()));
    auto code = link::FeedbackCode::none;
    if (!accepted) {
      const auto given = link::parse_feedback_code(j.value("code", std::string()));
      code = given && *given != link::FeedbackCode::none ? *given : code_of_status(response.status);
    }
    if (accepted) {
      const std::string sent = j.value("sent", std::string());
      reason = "the station's version " + j.value("hash", std::string()) +
               (sent == "patch"  ? ", sent as a patch of " + std::to_string(j.value("operations", 0)) + " operation(s)"
                : sent == "name" ? ", the robot's own"
                                 : ", sent whole");
    }
    feedback(to, {command, accepted, reason, code});
  });
}

void Station::Impl::switch_route(const HttpRequest& request, Respond respond) {
  const Value body = Value::parse(request.body, nullptr, false);
  if (body.is_discarded() || !body.is_object()) {
    return respond(
        HttpResponse::error(400, "give the new version: {\"file\": ...}, {\"text\": ...} or {\"document\": ...}"));
  }
  const Source s = source_of(request, &body, library_);
  if (!s.error.empty()) return respond(HttpResponse::error(400, s.error));
  if (!s.parsed.ok()) return respond(invalid("the new version does not read", s.parsed.diagnostics));
  const auto diagnostics = check_document(s.parsed, *registry_, &library_);
  if (model::has_errors(diagnostics)) {
    return respond(invalid("the new version fails the consistency check: nothing was sent", diagnostics));
  }
  const std::lock_guard lock(mutex_);
  if (!client_) return respond(HttpResponse::error(503, kNoRobot));
  if (!connected_) {
    return respond(HttpResponse::error(503, "the station is not connected to the robot: " + last_link_event_));
  }
  if (!mirror_.running()) return respond(HttpResponse::error(409, "no behavior runs: there is nothing to switch"));
  if (!mirror_.knows_structure()) {
    follow_up({});
    return respond(HttpResponse::error(409, "the station does not know the running version's document yet: try again"));
  }
  const auto& running = mirror_.structure();
  const Value base_json = model::to_json(*running->document());
  const Value patch = Value::diff(base_json, model::to_json(s.parsed.document));
  if (patch.empty()) return respond(HttpResponse::error(422, "the new version is the running one: nothing to switch"));
  // B' is what the robot builds: the running version with the patch. JSON compares 1 and 1.0
  // equal, so the patch does not carry such a difference (a browser cannot even write 1.0): the
  // hash is of the patched version, never of the sender's document.
  model::ParseResult next = model::document_from_json(base_json.patch(patch), "switch");
  if (!next.ok()) return respond(invalid("the patched running version does not read", next.diagnostics));
  const std::string hash = model::document_hash(next.document);
  link::Switch request_switch;
  request_switch.base = mirror_.behavior();
  request_switch.revision = link::Patch{patch};
  request_switch.hash = hash;
  const link::BehaviorId base = mirror_.behavior();
  const CommandId sid = send_for_http(
      request_switch, std::move(respond),
      [base, hash, patch](const link::CommandFeedback& f, const std::optional<link::Message>&, Respond r) {
        Value j = feedback_json(f);
        j["base"] = base;
        j["behavior"] = model::behavior_id_of(hash);
        j["hash"] = hash;
        j["operations"] = patch.size();
        j["patch"] = patch;
        r(HttpResponse::json(f.accepted ? 200 : 409, j));
      });
  sent_[sid] = {std::make_shared<const model::Document>(std::move(next.document)), {}};
}

void Station::Impl::command_route(const HttpRequest& request, link::Role role, Respond respond) {
  Value body = Value::parse(request.body, nullptr, false);
  if (body.is_discarded() || !body.is_object() || !body.contains("type")) {
    return respond(HttpResponse::error(400,
                                       "give one protocol command as JSON: {\"type\": \"autonomy\", \"level\": "
                                       "\"high\"} (docs/protocol.md)"));
  }
  if (!body.contains("id")) body["id"] = 1;  // replaced below: the station numbers what it sends
  link::Decoded decoded = link::from_json(body);
  if (!decoded) return respond(HttpResponse::error(400, decoded.error().message()));
  link::Message message = std::move(decoded).message();
  if (!link::command_id_of(message)) {
    return respond(HttpResponse::error(400, "'" + std::string(link::name_of(message)) + "' is no command"));
  }
  if (const link::Permission p = link::authorize(role, message); !p) {
    return respond(HttpResponse::error(403, p.reason));
  }
  const link::MessageType type = link::type_of(message);
  const std::lock_guard lock(mutex_);
  if (type == link::MessageType::attach || type == link::MessageType::sync) {
    Value j = mirror_.annotate(mirror_.snapshot(0));
    Value pending = Value::array();
    for (const auto& p : mirror_.pending()) pending.push_back(mirror_.annotate(p));
    j["pending"] = std::move(pending);
    j["attached"] = mirror_.attached();
    return respond(HttpResponse::json(200, j));
  }
  if (type == link::MessageType::structure_request && mirror_.structure()) {
    return respond(HttpResponse::json(200, structure_json()));
  }
  if (!client_) return respond(HttpResponse::error(503, kNoRobot));
  if (!connected_) {
    return respond(HttpResponse::error(503, "the station is not connected to the robot: " + last_link_event_));
  }
  link::set_command_id(message, 0);
  send_for_http(std::move(message), std::move(respond),
                [this](const link::CommandFeedback& f, const std::optional<link::Message>& reply, Respond r) {
                  Value j = feedback_json(f);
                  if (reply) j["reply"] = mirror_.annotate(*reply);
                  r(HttpResponse::json(f.accepted ? 200 : 409, j));
                });
}

Value Station::Impl::structure_json() const {
  const auto& s = mirror_.structure();
  if (!s) return nullptr;
  Value nodes = Value::array();
  for (const auto& n : s->nodes()) {
    Value j = {{"id", n.id}, {"path", n.path}, {"kind", std::string(to_string(n.kind))}, {"outcomes", n.outcomes}};
    if (!n.implementation.empty()) j[n.embedded ? "behavior" : "implementation"] = n.implementation;
    if (!n.outcomes_known) j["outcomes_known"] = false;
    nodes.push_back(std::move(j));
  }
  return {{"behavior", s->behavior_id()},
          {"hash", s->hash()},
          {"name", s->document()->name},
          {"running", mirror_.knows_structure()},
          {"document", model::to_json(*s->document())},
          {"nodes", std::move(nodes)},
          {"missing", s->missing()}};
}

}  // namespace tandem::ocs
