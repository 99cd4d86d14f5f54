// tandem fmt FILE... : rewrites behavior documents in the canonical form (atomically).

#include <fstream>
#include <iostream>
#include <sstream>

#include "app.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::app {

namespace {

struct FmtArgs {
  std::vector<std::string> files;
  bool check = false;
};

int run_fmt(const FmtArgs& args) {
  int code = 0;
  for (const auto& file : args.files) {
    model::ParseResult parsed = model::load_document(file);
    if (!parsed.ok()) {
      for (const auto& d : parsed.diagnostics) std::cerr << model::format(d) << "\n";
      std::cerr << file << ": not rewritten, fix the errors above first\n";
      code = std::max(code, 1);
      continue;
    }
    std::ifstream in(file, std::ios::binary);
    std::stringstream current;
    current << in.rdbuf();
    const std::string canonical = model::write_document(parsed.document);
    if (canonical == current.str()) continue;
    if (args.check) {
      std::cout << file << ": not in canonical form\n";
      code = std::max(code, 1);
      continue;
    }
    model::write_file_atomically(file, canonical);
    std::cout << file << ": formatted\n";
  }
  return code;
}

}  // namespace

void add_fmt(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<FmtArgs>();
  auto* cmd = app.add_subcommand("fmt", "Rewrite behavior documents in the canonical form");
  cmd->add_option("files", args->files, "Behavior documents (YAML)")->required();
  cmd->add_flag("--check", args->check, "Change nothing; exit 1 when a file is not in canonical form");
  cmd->callback([args, &shared] { shared.exit_code = run_fmt(*args); });
}

}  // namespace tandem::app
