#pragma once
// The robot's end of the operator link (paper, Sections V and VI): the executive served over the
// link. It keeps its own library of behavior documents (deployed with the robot), so that a start
// costs the link a name and a hash; when the operator's version differs it receives a JSON Patch
// against its own version (or the whole document) and verifies the resulting hash before running.
// Switches arrive the same way, against the running version. Nothing is trusted: every document is
// parsed, checked and built onboard, on the executive's worker thread, while the robot keeps running.
// Compiled behaviors (behavior plugins, docs/codegen.md) join the library with the models they
// embed: a version whose hash is a compiled behavior's model runs compiled, any other interpreted.

#include <chrono>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/engine/executive.hpp"
#include "tandem/link/websocket.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/resolver.hpp"

namespace tandem::onboard {

using link::SessionId;

struct Options {
  link::ServerOptions server{};
  /// Directories of behavior documents deployed with the robot (read at start-up).
  std::vector<std::filesystem::path> library{};
  /// Behavior plugins deployed with the robot: files, or directories of them (read at start-up,
  /// and again when a version is prepared and a plugin file appeared or changed since).
  std::vector<std::filesystem::path> behavior_path{};
  engine::Options engine{};
  /// The shortest time between two telemetry messages of one topic: states publish as often as they
  /// like, the link carries each topic's latest value at most this often (zero: every value).
  std::chrono::milliseconds telemetry_period{500};
  /// Where the onboard's own messages go (start-up, refused handshakes, link loss); stderr if empty.
  std::function<void(Severity, const std::string&)> log{};
};

class Onboard {
public:
  /// Loads the library and starts listening; throws tandem::Error when the address cannot be bound.
  Onboard(Clock& clock, std::shared_ptr<const StateRegistry> registry, Options options);
  Onboard(const Onboard&) = delete;
  Onboard& operator=(const Onboard&) = delete;
  ~Onboard();

  [[nodiscard]] std::uint16_t port() const noexcept;
  [[nodiscard]] engine::Executive& executive() noexcept { return executive_; }
  /// Names and hashes of the behaviors in the onboard library.
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> library() const;

  /// The executive's tick loop on this thread, until stop().
  void run();
  void run_in_thread();
  void stop();

private:
  struct Version {
    std::shared_ptr<const model::Document> document;
    std::string hash;
    std::uint32_t id = 0;
    std::vector<std::pair<std::string, Value>> parameters;
    /// to_json(*document), against which patches are made: the next switch patches it in place
    /// (taking it), so that a switch copies no document. Made again when missing.
    std::shared_ptr<Value> json;
  };
  class Relay;
  class Compiled;
  class TelemetrySender;

  void on_message(const link::SessionInfo& session, link::Message message);
  void on_start(const link::SessionInfo& session, const link::Start& start);
  void on_switch(const link::SessionInfo& session, const link::Switch& request);
  void refuse(const link::SessionInfo& session, CommandId command, link::FeedbackCode code, std::string reason);
  void accept(SessionId session, CommandId command);
  [[nodiscard]] engine::Preparation prepare(Version version, const BehaviorOptions& options, bool for_switch) const;
  /// Makes `json` the document's JSON: kept when it is (the usual case), else made again.
  static void keep_json(Value& json, const model::Document& document);
  void log(Severity severity, const std::string& message) const;

  Options options_;
  std::shared_ptr<const StateRegistry> registry_;
  engine::Executive executive_;
  std::unique_ptr<Relay> relay_;
  std::shared_ptr<Compiled> compiled_;  ///< shared with preparations on the worker thread
  std::unique_ptr<TelemetrySender> telemetry_;

  mutable std::mutex mutex_;
  model::BehaviorSet library_;                 ///< deployed documents, plus versions started since
  std::map<std::string, std::string> hashes_;  ///< behavior name -> hash of the library's version
  std::optional<Version> running_;
  std::map<CommandId, Version> pending_;    ///< starts and switches being prepared
  std::map<CommandId, SessionId> senders_;  ///< who sent which command, for its feedback
  std::size_t operators_ = 0;               ///< open sessions of operators and supervisors (io thread)

  std::unique_ptr<link::WebSocketServer> server_;
};

}  // namespace tandem::onboard
