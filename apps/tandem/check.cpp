// tandem check FILE... : the consistency checker on the command line.
// Exit 0 without errors, 1 with errors, 2 when a file cannot be read.

#include <filesystem>
#include <iostream>
#include <set>

#include "app.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::app {

namespace {

struct CheckArgs {
  std::vector<std::string> files;
  std::vector<std::string> libraries;
  bool json = false;
  bool no_warnings = false;
};

int run_check(const CheckArgs& args, const Shared& shared) {
  const auto registry = load_library(shared, args.json);
  std::vector<model::Diagnostic> all;
  bool unreadable = false;

  // Embedded behaviors resolve from the --library directories, then from the files' own directories.
  model::BehaviorSet behaviors;
  std::set<std::filesystem::path> directories;
  for (const auto& d : args.libraries) directories.insert(d);
  for (const auto& f : args.files)
    directories.insert(std::filesystem::path(f).parent_path().empty() ? std::filesystem::path(".")
                                                                      : std::filesystem::path(f).parent_path());
  for (const auto& d : directories) {
    if (std::filesystem::is_directory(d)) (void)behaviors.load_directory(d);
  }

  for (const auto& file : args.files) {
    model::ParseResult parsed = model::load_document(file);
    for (const auto& d : parsed.diagnostics) {
      if (d.code == "file-unreadable") unreadable = true;
    }
    all.insert(all.end(), parsed.diagnostics.begin(), parsed.diagnostics.end());
    if (!parsed.ok()) continue;
    auto found = model::check(parsed.document, *registry, behaviors.resolver(),
                              {.embedded = true, .warnings = !args.no_warnings});
    all.insert(all.end(), found.begin(), found.end());
  }

  if (args.json) {
    std::cout << model::to_json(all).dump(2) << "\n";
  } else {
    for (const auto& d : all) std::cout << model::format(d) << "\n";
    const auto errors = model::count(all, Severity::error);
    const auto warnings = model::count(all, Severity::warning);
    std::cerr << args.files.size() << " file(s) checked: " << errors << " error(s), " << warnings << " warning(s)\n";
  }
  if (unreadable) return 2;
  return model::has_errors(all) ? 1 : 0;
}

}  // namespace

void add_check(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<CheckArgs>();
  auto* cmd = app.add_subcommand("check", "Check behavior documents for modelling mistakes");
  cmd->add_option("files", args->files, "Behavior documents (YAML)")->required();
  cmd->add_option("--library", args->libraries, "Directory of behavior documents that embedded behaviors come from");
  cmd->add_flag("--json", args->json, "Print the diagnostics as JSON");
  cmd->add_flag("--no-warnings", args->no_warnings, "Report errors only");
  cmd->callback([args, &shared] { shared.exit_code = run_check(*args, shared); });
}

}  // namespace tandem::app
