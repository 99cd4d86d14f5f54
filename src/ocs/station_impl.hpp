#pragma once
// The station's insides, shared by station.cpp (the link to the robot, the mirror, the protocol
// clients) and api.cpp (the HTTP routes). Everything below `mutex_` is guarded by it; the link's
// and the server's callbacks each run on their own io thread and take it.

#include <condition_variable>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "tandem/codegen/compiled.hpp"
#include "tandem/link/dedup.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/ocs/library.hpp"
#include "tandem/ocs/mirror.hpp"
#include "tandem/ocs/station.hpp"

namespace tandem::ocs {

/// What a station started without a robot says to anything meant for the robot.
inline constexpr const char* kNoRobot = "this station has no robot: it edits behaviors only";

class Station::Impl {
public:
  Impl(std::shared_ptr<const StateRegistry> registry, StationOptions options);
  Impl(const Impl&) = delete;
  Impl& operator=(const Impl&) = delete;
  ~Impl();

  void stop();
  [[nodiscard]] std::uint16_t port() const noexcept { return port_; }
  [[nodiscard]] Value status() const;
  [[nodiscard]] Value mirror_json() const;
  [[nodiscard]] Value telemetry_json() const;
  [[nodiscard]] bool connected() const;
  [[nodiscard]] bool in_sync() const;

private:
  using Clock = std::chrono::steady_clock;

  /// A client's command sent on to the robot under a command id of the station's.
  struct Forward {
    link::SessionId session = 0;
    CommandId client_command = 0;
  };
  /// A client's attach, sync or get_structure waiting for the mirror to attach.
  struct Parked {
    link::SessionId session = 0;
    CommandId command = 0;
    link::MessageType type = link::MessageType::attach;
    Clock::time_point deadline;
  };
  /// What answers an HTTP request once the robot's feedback (and the reply, for a command that
  /// has one) came: it responds, or sends another command with the same Respond. Lock held.
  using HttpAnswer =
      std::function<void(const link::CommandFeedback&, const std::optional<link::Message>& reply, Respond respond)>;
  /// An HTTP request waiting for the robot's feedback.
  struct Waiting {
    Respond respond;
    Clock::time_point deadline;
    HttpAnswer answer;
    std::optional<link::Message> reply;
  };
  /// A version the station sent (start or switch): its structure needs no request.
  struct Sent {
    std::shared_ptr<const model::Document> document;  ///< nullptr: not known (a start by name)
    std::vector<std::pair<std::string, Value>> parameters;
  };

  // ---- station.cpp: the robot's side ----
  void on_connected(const link::Welcome& welcome);
  void on_disconnected(const std::string& reason);
  void on_refused(const link::Refusal& refusal);
  void on_robot_message(link::Message message);
  /// Acts on what the mirror asks for after a message (resync, structure). Lock held.
  void follow_up(const Mirror::Effect& effect);
  void adopt_structure(const std::shared_ptr<const model::Document>& document,
                       const std::vector<std::pair<std::string, Value>>& parameters);
  /// A structure for the running version from what the station has, without asking. Lock held.
  [[nodiscard]] bool find_structure(link::BehaviorId id);
  /// Sends one of the station's own commands (attach, sync, get_structure). Lock held.
  CommandId send_own(link::Message message);
  /// Broadcasts a message of the station's own to every client ("origin": "station" in JSON).
  void announce(const link::Message& message, const std::string& event);
  void answer_parked();
  void refuse_parked(const std::string& reason);
  void housekeeping();
  [[nodiscard]] model::BehaviorSet behaviors() const;

  // ---- station.cpp: the clients' side ----
  void on_client_message(const link::SessionInfo& session, link::Message message);
  /// Answers attach, sync or get_structure from the mirror. Lock held.
  void answer_locally(link::SessionId session, CommandId command, link::MessageType type);
  void forward(const link::SessionInfo& session, CommandId command, link::Message message);
  void reply(link::SessionId session, const link::Message& message);
  void feedback(link::SessionId session, const link::CommandFeedback& feedback);
  /// Sends a command to the robot and answers an HTTP request with its feedback. Lock held.
  CommandId send_for_http(link::Message message, Respond respond, HttpAnswer answer);
  [[nodiscard]] Outgoing annotated(const link::Message& message) const;

  // ---- api.cpp: HTTP ----
  void on_http(HttpRequest request, Respond respond);
  [[nodiscard]] HttpResponse library_route(const HttpRequest& request, link::Role role);
  [[nodiscard]] HttpResponse check_route(const HttpRequest& request);
  [[nodiscard]] HttpResponse format_route(const HttpRequest& request);
  void start_route(const HttpRequest& request, Respond respond);
  /// A protocol client's start by name of a behavior the station's library has: the same procedure
  /// as POST /api/start, answered with a feedback.
  void start_for_client(const link::SessionInfo& session, CommandId command, const link::Start& start);
  void switch_route(const HttpRequest& request, Respond respond);
  void command_route(const HttpRequest& request, link::Role role, Respond respond);
  [[nodiscard]] Value structure_json() const;

  void log(Severity severity, const std::string& text) const;

  std::shared_ptr<const StateRegistry> registry_;  ///< with the manual states of compiled_
  const StationOptions options_;
  Library library_;
  model::BehaviorSet robot_library_;  ///< with the models of compiled_
  std::shared_ptr<const codegen::CompiledLibrary> compiled_;

  mutable std::mutex mutex_;
  Mirror mirror_;
  std::map<link::BehaviorId, std::shared_ptr<const Structure>> structures_;
  std::map<CommandId, Sent> sent_;
  std::map<CommandId, Forward> forwarded_;
  std::set<CommandId> own_;
  std::map<CommandId, Waiting> waiting_;
  std::vector<Parked> parked_;
  CommandId structure_request_ = 0;  ///< the station's own get_structure in flight
  link::Deduplicator dedup_;
  bool connected_ = false;
  std::optional<link::Welcome> welcome_;
  link::SessionId last_session_ = 0;
  link::BehaviorId followed_ = 0;  ///< what ran when the link went down
  std::string followed_name_;
  bool reattaching_ = false;
  bool restarted_ = false;
  int connections_ = 0;
  int restarts_ = 0;
  std::string last_link_event_;
  std::string refused_;                     ///< why the robot refused the station's token, for good
  std::map<std::string, Value> telemetry_;  ///< the latest value of every telemetry topic
  std::uint64_t dropped_ = 0;               ///< test hook: messages dropped

  std::uint16_t port_ = 0;
  std::unique_ptr<StationServer> server_;
  std::unique_ptr<link::WebSocketClient> client_;

  std::mutex keeper_mutex_;
  std::condition_variable keeper_wake_;
  bool stopping_ = false;
  std::thread keeper_;
};

}  // namespace tandem::ocs
