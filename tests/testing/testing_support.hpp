#pragma once
// Test support for behavior tests: a scratch directory for test files and documents, the state
// library, and running a test file's text in one call.

#include <unistd.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>

#include "tandem/codegen/compiled.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/states/generic.hpp"
#include "tandem/testing/runner.hpp"
#include "tandem/testing/test_file.hpp"

namespace tandem::testing::support {

namespace fs = std::filesystem;

/// A directory of its own under the system's temporary directory, removed with everything in it.
class Scratch {
public:
  Scratch() {
    static std::atomic<int> counter{0};
    path_ =
        fs::temp_directory_path() / ("tandem-testing-" + std::to_string(::getpid()) + "-" + std::to_string(counter++));
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  Scratch(const Scratch&) = delete;
  Scratch& operator=(const Scratch&) = delete;
  ~Scratch() {
    std::error_code ec;
    fs::remove_all(path_, ec);
  }

  [[nodiscard]] const fs::path& path() const noexcept { return path_; }
  /// Writes `text` to `name` (directories created) and returns the file's path.
  fs::path write(const std::string& name, const std::string& text) const {
    const fs::path file = path_ / name;
    fs::create_directories(file.parent_path());
    std::ofstream(file, std::ios::binary) << text;
    return file;
  }

private:
  fs::path path_;
};

/// The generic states, and the plugins the example behaviors use when they are built (the
/// simulated site's states), as `tandem test examples` has them.
inline const StateRegistry& library() {
  static const StateRegistry registry = [] {
    StateRegistry r;
    states::register_generic_states(r);
#ifdef TANDEM_EXAMPLE_PLUGINS
    const model::PluginReport report = model::load_plugins(r, {fs::path(TANDEM_EXAMPLE_PLUGINS)});
    if (!report.ok()) ADD_FAILURE() << report.summary(false);
#endif
    return r;
  }();
  return registry;
}

/// The compiled behaviors of the examples (the tutorial's Patrol, built by the project's CMake with
/// tandem_add_behavior), as `tandem test --behavior-path` loads them for the example tests.
inline std::shared_ptr<const codegen::CompiledLibrary> compiled() {
  static const auto library = [] {
    auto l = std::make_shared<codegen::CompiledLibrary>();
#ifdef TANDEM_EXAMPLE_BEHAVIORS
    const codegen::BehaviorReport report = l->load({fs::path(TANDEM_EXAMPLE_BEHAVIORS)});
    if (!report.ok()) ADD_FAILURE() << report.summary();
#endif
    return std::shared_ptr<const codegen::CompiledLibrary>(std::move(l));
  }();
  return library;
}

/// How the example tests run: with the compiled behaviors of the examples.
inline RunOptions with_compiled() {
  return {.compiled = compiled()};
}

/// The example behaviors and their tests.
inline fs::path examples() {
  return fs::path(TANDEM_SOURCE_DIR) / "examples";
}

/// Parses `text` as the test file `file`; the test fails when it does not read.
inline TestFile parsed(const std::string& text, const std::string& file = "test.test.yaml") {
  TestParse p = parse_test(text, file);
  for (const auto& d : p.diagnostics) ADD_FAILURE() << model::format(d);
  return p.test;
}

/// Writes `text` as `name` in `dir`, reads it back and runs it with the generic states.
inline TestResult run_file(const Scratch& dir, const std::string& name, const std::string& text,
                           const RunOptions& options = {}) {
  const TestParse p = load_test(dir.write(name, text));
  if (!p.ok()) return invalid_test(p);
  return run_test(p.test, library(), options);
}

/// The differences of `result`, one "what: expected X, got Y" line each.
inline std::vector<std::string> differences(const TestResult& result) {
  std::vector<std::string> out;
  for (const auto& d : result.differences) out.push_back(d.what + ": expected " + d.expected + ", got " + d.actual);
  return out;
}

/// The diagnostics of `result` (or of a parse), as "line:column: code: message".
inline std::vector<std::string> located(const std::vector<Diagnostic>& diagnostics) {
  std::vector<std::string> out;
  for (const auto& d : diagnostics) {
    out.push_back(std::to_string(d.where.line) + ":" + std::to_string(d.where.column) + ": " + d.code + ": " +
                  d.message);
  }
  return out;
}

/// A small behavior document: `greet` logs, `wait` waits `seconds`, `ask` asks for a number
/// (written to `count`), then `done`. Outcome `aborted` of `ask` requires full autonomy.
inline std::string document(double seconds = 1.0, const std::string& goodbye = "Goodbye.") {
  return "format: 1\n"
         "name: Greeter\n"
         "description: Greets, waits, asks and says goodbye.\n"
         "author: tests\n"
         "interface:\n"
         "  outcomes: [done, aborted]\n"
         "  output_keys: [count]\n"
         "userdata:\n"
         "  count: 0\n"
         "root:\n"
         "  container: state_machine\n"
         "  initial: greet\n"
         "  states:\n"
         "    - name: greet\n"
         "      implementation: Log\n"
         "      parameters: {text: Hello}\n"
         "      transitions: {done: wait}\n"
         "    - name: wait\n"
         "      implementation: Wait\n"
         "      parameters: {seconds: " +
         std::to_string(seconds) +
         "}\n"
         "      transitions: {done: ask}\n"
         "    - name: ask\n"
         "      implementation: Input\n"
         "      parameters: {type: number}\n"
         "      transitions: {received: goodbye, aborted: aborted}\n"
         "      autonomy: {aborted: full}\n"
         "      remapping: {data: count}\n"
         "    - name: goodbye\n"
         "      implementation: Log\n"
         "      parameters: {text: " +
         goodbye +
         "}\n"
         "      transitions: {done: done}\n";
}

}  // namespace tandem::testing::support
