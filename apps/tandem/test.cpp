// tandem test PATH... : runs behavior tests (docs/behavior-tests.md) on simulated time.
// One line per test, the details of each failure under it, then "N passed, N failed".
// Exit 0 when every test passed, 1 when one failed, 2 when a test file is unreadable or invalid.

#include <filesystem>
#include <iostream>

#include "app.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/model/yaml.hpp"
#include "tandem/testing/runner.hpp"
#include "tandem/testing/test_file.hpp"

namespace tandem::app {

namespace {

struct TestArgs {
  std::vector<std::string> paths;
  std::vector<std::string> behavior_paths;
  std::string junit;
  bool events = false;
};

int run_tests(const TestArgs& args, const Shared& shared) {
  const std::vector<std::filesystem::path> paths(args.paths.begin(), args.paths.end());
  const testing::Discovery found = testing::find_test_files(paths);
  std::vector<testing::TestResult> results;
  for (const auto& d : found.diagnostics) {
    testing::TestResult r;
    r.name = d.file;
    r.file = d.file;
    r.verdict = testing::Verdict::error;
    r.diagnostics.push_back(d);
    results.push_back(std::move(r));
  }
  if (found.files.empty() && results.empty()) {
    std::cerr << "tandem test: no test file (*" << testing::test_suffix << ") found\n";
    return 2;
  }

  const auto registry = load_library(shared, true);
  // Compiled behaviors for `run: compiled:`; their manual-section states join the library, so that
  // documents using them are tested too (as `tandem codegen` checks them).
  auto compiled = std::make_shared<codegen::CompiledLibrary>();
  const codegen::BehaviorReport report = compiled->load(codegen::behavior_search_path(
      std::vector<std::filesystem::path>(args.behavior_paths.begin(), args.behavior_paths.end())));
  std::cerr << report.summary();
  for (const auto& name : compiled->register_states(*registry)) {
    std::cerr << "warning: state '" << name << "' of a behavior plugin is in the library already; that one is used\n";
  }
  const testing::RunOptions options{.compiled = compiled};
  for (const auto& file : found.files) {
    testing::TestParse parsed = testing::load_test(file);
    results.push_back(parsed.ok() ? testing::run_test(parsed.test, *registry, options) : testing::invalid_test(parsed));
  }

  std::size_t passed = 0, invalid = 0;
  for (const auto& r : results) {
    std::cout << testing::format_result(r);
    if (args.events && r.verdict != testing::Verdict::error) {
      for (const auto& e : r.events) std::cout << "    " << testing::event_line(e) << "\n";
    }
    passed += r.passed() ? 1 : 0;
    invalid += r.verdict == testing::Verdict::error ? 1 : 0;
  }
  std::cout << passed << " passed, " << results.size() - passed << " failed\n" << std::flush;

  if (!args.junit.empty()) {
    try {
      model::write_file_atomically(args.junit, testing::junit_xml(results));
    } catch (const std::exception& e) {
      std::cerr << "tandem test: cannot write " << args.junit << ": " << e.what() << "\n";
      return 2;
    }
  }
  if (invalid > 0) return 2;
  return passed == results.size() ? 0 : 1;
}

}  // namespace

void add_test_command(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<TestArgs>();
  auto* cmd = app.add_subcommand("test", "Run behavior tests (*.test.yaml) on simulated time");
  cmd->add_option("paths", args->paths, "Test files, or directories searched recursively for *.test.yaml")->required();
  cmd->add_option("--behavior-path", args->behavior_paths,
                  "Behavior plugin (compiled behaviors, for run: compiled:) or directory of them; also "
                  "TANDEM_BEHAVIOR_PATH");
  cmd->add_option("--junit", args->junit, "Also write the results as JUnit XML to this file");
  cmd->add_flag("--events", args->events, "Print every event of every test that ran");
  cmd->footer(
      "Exit status: 0 when every test passed, 1 when a test failed, 2 when a test file is unreadable or "
      "invalid. The file format: docs/behavior-tests.md.");
  cmd->callback([args, &shared] { shared.exit_code = run_tests(*args, shared); });
}

}  // namespace tandem::app
