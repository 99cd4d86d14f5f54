#pragma once
// Runs one test file on a SimulatedClock: builds what it runs (substitutes in place), ticks it
// exactly as the run loop does, applies the scripted operator's steps at tick boundaries, and
// compares what happened with what the test expects. Deterministic: the same file gives the same
// result and the same events every time, and a ten-minute mission takes milliseconds.

#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "tandem/core/behavior.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/testing/test_file.hpp"

namespace tandem::codegen {
class CompiledLibrary;
}

namespace tandem::testing {

/// One event of a test run, copied out of the behavior (or a note of the runner: an operator step
/// applied, a switch), with the line that shows it in reports.
struct EventRecord {
  std::optional<EventKind> kind;  ///< nullopt for a note of the runner
  Time time{};
  std::string path;
  std::string outcome;  ///< outcome name; for feedback, the command's name
  std::string message;
  Autonomy level = Autonomy::off;
  Severity severity = Severity::info;
  bool accepted = false;
  CommandId command = 0;
  std::optional<Value> data;
  std::string line;  ///< "exited /classify some", "log info /greet: Hello", "operator: lock /drive (step 2)"
};

/// The record of `event`, with its line.
[[nodiscard]] EventRecord record_event(const Event& event);
/// Whether `record` is an event (not a note) that `pattern` matches.
[[nodiscard]] bool matches(const EventPattern& pattern, const EventRecord& record);
/// "  12.300 s  exited /classify some": how reports show an event.
[[nodiscard]] std::string event_line(const EventRecord& record);

/// One thing that differed from what the test expects.
struct Difference {
  std::string what;  ///< "outcome", "output 'payload'", "events", "operator step 2", "status"
  std::string expected;
  std::string actual;
  Location where{};                  ///< where the test file says what it expects
  std::vector<std::string> context;  ///< event_line() of the events around the difference
};

enum class Verdict : std::uint8_t {
  passed,
  failed,  ///< it ran, and something differed
  error,   ///< it could not run: the test file or what it runs is invalid (see diagnostics)
};
[[nodiscard]] std::string_view to_string(Verdict verdict) noexcept;

struct TestResult {
  std::string name;
  std::string file;
  Verdict verdict = Verdict::error;
  std::vector<Difference> differences;
  std::vector<Diagnostic> diagnostics;  ///< why it could not run
  BehaviorStatus status = BehaviorStatus::idle;
  std::string outcome;  ///< the root outcome, when finished
  Time ended{};         ///< the simulated time the run stopped at
  std::size_t ticks = 0;
  std::chrono::nanoseconds wall{};  ///< the real time the run took (for JUnit's time attribute)
  std::vector<EventRecord> events;  ///< everything that happened, in order

  [[nodiscard]] bool passed() const noexcept { return verdict == Verdict::passed; }
};

struct RunOptions {
  /// Events shown before and after a difference.
  std::size_t context_events = 5;
  /// More ticks than this at one simulated instant means the behavior never lets time pass (a
  /// state ticking more than 1e9 times a second has a period of 0): the run stops and the test fails.
  std::size_t max_ticks_per_instant = 10'000;
  /// The compiled behaviors `run: compiled: NAME` finds (codegen::CompiledLibrary::load on the
  /// behavior search path); none: such a test is invalid and says where to find them.
  std::shared_ptr<const codegen::CompiledLibrary> compiled{};
};

/// Runs `test` with the states of `registry` (and, for a compiled behavior, the states of its
/// manual sections). Never throws for anything the test or what it runs does: invalid input gives
/// Verdict::error with diagnostics, a failing behavior is an outcome.
[[nodiscard]] TestResult run_test(const TestFile& test, const StateRegistry& registry, const RunOptions& options = {});

/// A result that could not run because the test file does not read (diagnostics from load_test).
[[nodiscard]] TestResult invalid_test(const TestParse& parse);

/// The report of a result: a first line "PASS name", "FAIL name" or "ERROR name" with the file,
/// then for each difference "file:line:column: what: expected X, got Y" and the events around it
/// (indented), or the diagnostics.
[[nodiscard]] std::string format_result(const TestResult& result);

/// The results as a JUnit XML document: one <testsuite> named `suite` with a <testcase> per result;
/// a failed test has a <failure>, an invalid one an <error>, each with the report as text.
[[nodiscard]] std::string junit_xml(const std::vector<TestResult>& results, const std::string& suite = "tandem");

}  // namespace tandem::testing
