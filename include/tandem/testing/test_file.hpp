#pragma once
// Behavior tests (docs/behavior-tests.md): one YAML file says what to run (a state implementation
// with parameter values, or a behavior document), with which input userdata and autonomy level,
// what a scripted operator does and when, which states are replaced by substitutes, and what must
// come out. Reading never crashes and never accepts garbage silently: anything that is not the
// format is a diagnostic with file, line and column, as for behavior documents.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/core/autonomy.hpp"
#include "tandem/core/clock.hpp"
#include "tandem/core/event.hpp"
#include "tandem/core/value.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/document.hpp"

namespace tandem::testing {

using model::Diagnostic;
using model::Location;

/// The newest test file format this library reads.
inline constexpr int current_test_format = 1;
/// The simulated time a test may run when it does not say: ten minutes.
inline constexpr Duration default_time_limit = std::chrono::minutes(10);

/// What a test runs.
enum class TargetKind : std::uint8_t {
  state,     ///< one state implementation of the library, with parameter values
  behavior,  ///< a behavior document (a file)
  compiled,  ///< a behavior compiled by code generation, by name (RunOptions::compiled)
};
[[nodiscard]] std::string_view to_string(TargetKind kind) noexcept;

struct Target {
  TargetKind kind = TargetKind::behavior;
  /// state: the implementation's name; behavior: the document's file as written; compiled: the name.
  std::string name;
  /// behavior: the document's file, resolved against the test file's directory.
  std::filesystem::path file;
  /// state only: the autonomy level each outcome requires (as `autonomy:` on a state of a document).
  std::vector<model::AutonomyGuard> guards;
  /// state only: the tick rate; the engine's default (10 Hz) when absent.
  std::optional<double> rate_hz;
  Location where{};
};

/// A value written in the test file, with where it was written.
struct Assignment {
  std::string name;
  Value value;
  Location where{};
};

/// Which events an `on:` trigger or an expected event matches. Fields left empty match anything.
/// Written as a line ("exited /classify some") or as a mapping ({event: log, message: Payload}).
struct EventPattern {
  EventKind kind = EventKind::entered;
  std::string path;
  std::string outcome;               ///< outcome name (exited, requested, held, finished) or command name (feedback)
  std::string message;               ///< a part of the message (log, failed, feedback)
  std::optional<Autonomy> level;     ///< autonomy: the new level; requested: the required one
  std::optional<Severity> severity;  ///< log
  std::optional<bool> accepted;      ///< feedback
  std::optional<Value> data;         ///< input: every field given must be in the request, equal
  std::optional<Time> at;            ///< the event's simulated time, exactly
  std::string text;                  ///< as written, for messages
  Location where{};
};

/// What a scripted operator does.
enum class ActionKind : std::uint8_t {
  confirm,   ///< confirm the pending request (of `path`; `outcome`, when given, must be the requested one)
  force,     ///< force `outcome` of the active state `path` (the active leaf when empty)
  autonomy,  ///< set the autonomy level to `level`
  lock,      ///< lock `path` (the active leaf when empty)
  unlock,    ///< unlock `path` (the only locked state when empty)
  pause,
  resume,
  preempt,
  repeat,      ///< repeat the active state `path`
  answer,      ///< answer the input request of `path` (the active leaf when empty) with `value`
  switch_to,   ///< switch the running behavior to the document `file` (written `switch`)
  breakpoint,  ///< set (`enabled`) or clear a breakpoint on `path`
};
[[nodiscard]] std::string_view to_string(ActionKind kind) noexcept;

/// One step of the operator script. Steps run in order: a step is considered once the one before
/// it has run (the first one at the start), and runs at the first tick boundary at which its
/// trigger holds.
struct OperatorStep {
  /// Runs at this simulated time (since the start), or at once if the step before ran later.
  std::optional<Duration> at;
  /// Runs this long after the step before it ran (or after the start), or after the `on` event.
  std::optional<Duration> after;
  /// Runs at the boundary after the first event that matches, among those since the step before ran.
  std::optional<EventPattern> on;

  ActionKind action = ActionKind::confirm;
  std::string path;
  std::string outcome;
  Autonomy level = Autonomy::off;
  Value value;
  bool enabled = true;
  /// switch: the new document, resolved against the test file's directory, and its parameters.
  std::filesystem::path file;
  std::vector<Assignment> parameters;
  /// When set, the operator expects this step to be refused, with a reason containing this text
  /// ("" = any reason). Unset: the step must be accepted.
  std::optional<std::string> refused;
  Location where{};
};

/// What a substitute does the n-th time it is entered (the last entry repeats).
struct SubstituteEntry {
  /// The outcome it returns; none: it returns nothing and waits for the operator.
  std::optional<std::string> outcome;
  /// How long after being entered it returns (simulated time; time paused does not count).
  Duration after = Duration::zero();
  /// Output keys it writes just before it returns.
  std::vector<Assignment> outputs;
  Location where{};
};

/// Replaces states that talk to the outside, so that a behavior runs without its robot: the state
/// at `path` (a state, a container or an embedded behavior), or every state of `implementation`.
/// The substitute has the interface of what it replaces.
struct Substitute {
  std::string path;
  std::string implementation;
  std::vector<SubstituteEntry> entries;
  Location where{};
};

enum class ExpectedStatus : std::uint8_t { finished, failed, preempted, running };
[[nodiscard]] std::string_view to_string(ExpectedStatus status) noexcept;

struct ExpectedOutput {
  std::string key;
  Value value;
  /// Numbers (also inside lists and objects) may differ by this much; 0 means exactly.
  double tolerance = 0;
  Location where{};
};

struct Expectation {
  ExpectedStatus status = ExpectedStatus::finished;
  /// The root outcome (status finished); "" when any outcome will do.
  std::string outcome;
  /// status failed: a part of the failure message; "" when any failure will do.
  std::string failure;
  std::vector<ExpectedOutput> outputs;
  /// These events must happen in this order, others may come between them.
  std::vector<EventPattern> events;
  Location where{};
  Location status_where{};
};

/// An environment variable set while the test runs, for states that read their configuration
/// from the environment (a simulated site, a device address); the old value comes back after.
struct EnvironmentVariable {
  std::string name;
  std::string value;  ///< as written, or a `file:` path resolved against the test file's directory
  Location where{};
};

/// One test file.
struct TestFile {
  int format = current_test_format;
  std::string name;  ///< the `name:` key, or the file's name without ".test.yaml"
  std::string description;
  std::string file;  ///< the file it was read from ("" when parsed from text without one)
  Target target;
  std::vector<Assignment> parameters;  ///< of the state implementation or of the behavior
  std::vector<Assignment> inputs;      ///< input userdata
  Autonomy autonomy = Autonomy::high;
  Duration time_limit = default_time_limit;
  /// Directories of behavior documents for embedded behaviors, besides the behavior's own.
  std::vector<std::filesystem::path> library;
  std::vector<EnvironmentVariable> environment;
  std::vector<Substitute> substitutes;
  std::vector<OperatorStep> script;
  Expectation expect;
  Location where{};
};

struct TestParse {
  TestFile test;
  std::vector<Diagnostic> diagnostics;
  [[nodiscard]] bool ok() const noexcept { return !model::has_errors(diagnostics); }
};

/// Parses a test file's text. `file` names it in diagnostics and resolves relative paths in it
/// (the behavior, switch files, library directories) against its directory.
[[nodiscard]] TestParse parse_test(std::string_view text, std::string file = {});
/// Reads and parses a file; a file that cannot be read gives the diagnostic "file-unreadable".
[[nodiscard]] TestParse load_test(const std::filesystem::path& file);

/// Parses the line form of an event pattern ("exited /classify some"); nullopt and `error` set
/// when it is not one.
[[nodiscard]] std::optional<EventPattern> parse_event_pattern(std::string_view text, std::string& error);

/// The test files under `paths`: each path that is a file, and every file ending in ".test.yaml"
/// in a directory, recursively; sorted, each once. A path that does not exist is a
/// "file-unreadable" diagnostic.
struct Discovery {
  std::vector<std::filesystem::path> files;
  std::vector<Diagnostic> diagnostics;
};
[[nodiscard]] Discovery find_test_files(const std::vector<std::filesystem::path>& paths);

/// The file name ending of test files.
inline constexpr std::string_view test_suffix = ".test.yaml";

}  // namespace tandem::testing
