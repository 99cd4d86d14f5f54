// tandem codegen FILE... -o DIR : behaviors as compiled C++, with manual sections that survive
// regeneration (docs/codegen.md); tandem codegen --extract FILE : the model a generated source or a
// behavior plugin embeds.

#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include "app.hpp"
#include "tandem/codegen/compiled.hpp"
#include "tandem/codegen/generate.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::app {

namespace {

namespace fs = std::filesystem;

struct CodegenArgs {
  std::vector<std::string> files;
  std::string out;
  std::vector<std::string> behavior_paths;
  std::string target = "behaviors";
  std::string extract;
  bool force = false;
  bool no_check = false;
  bool no_cmake = false;
};

/// Prints the model embedded in a generated source (found by its markers) or in a behavior plugin.
int extract_model(const std::string& file) {
  const fs::path path(file);
  if (path.extension() != model::plugin_suffix()) {
    std::ifstream in(path, std::ios::binary);
    if (!in) {
      std::cerr << "tandem codegen: " << file << ": cannot be read\n";
      return 2;
    }
    std::ostringstream text;
    text << in.rdbuf();
    const auto document = codegen::extract_document(text.str());
    if (!document) {
      std::cerr << "tandem codegen: " << file << ": holds no embedded model (no // [model] block)\n";
      return 1;
    }
    std::cout << *document;
    return 0;
  }
  try {
    const auto plugin = codegen::BehaviorPlugin::open(path);
    const auto behaviors = plugin->behaviors();
    for (const auto& b : behaviors) {
      if (behaviors.size() > 1) std::cout << "# " << b->name() << ", version " << b->hash() << "\n";
      std::cout << b->document_text();
    }
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "tandem codegen: " << e.what() << "\n";
    return 1;
  }
}

/// Checks every document against the state library, the states of the behavior plugins on the
/// behavior search path (a model may use a state class of a manual section once it is built) and
/// the other documents; prints the diagnostics. False when one has errors.
bool check_all(const std::vector<model::Document>& documents, const CodegenArgs& args, const Shared& shared) {
  const auto registry = load_library(shared, true);
  const std::vector<fs::path> options(args.behavior_paths.begin(), args.behavior_paths.end());
  codegen::CompiledLibrary compiled;
  const codegen::BehaviorReport report = compiled.load(codegen::behavior_search_path(options));
  for (const auto& f : report.failed) std::cerr << "error: " << f.error << "\n";
  for (const auto& name : compiled.register_states(*registry)) {
    std::cerr << "warning: state '" << name << "' of a behavior plugin is in the library already; that one is used\n";
  }
  model::BehaviorSet behaviors;
  for (const auto& d : documents) behaviors.add(d);
  for (const auto& f : args.files) {
    const auto dir = fs::path(f).parent_path();
    (void)behaviors.load_directory(dir.empty() ? "." : dir);
  }
  const model::BehaviorResolver from_compiled = compiled.documents();
  const model::BehaviorResolver resolver = [&](std::string_view name) {
    const auto d = behaviors.find(name);
    return d ? d : from_compiled(name);
  };
  bool ok = true;
  for (const auto& d : documents) {
    const auto diagnostics = model::check(d, *registry, resolver, {.warnings = false});
    for (const auto& diagnostic : diagnostics) std::cerr << model::format(diagnostic) << "\n";
    if (model::has_errors(diagnostics)) {
      std::cerr << (d.file.empty() ? d.name : d.file) << ": not generated, fix the errors above first"
                << " (a state of a manual section: build its plugin and give --behavior-path; or --no-check)\n";
      ok = false;
    }
  }
  return ok;
}

int run_codegen(const CodegenArgs& args, const Shared& shared) {
  if (!args.extract.empty()) return extract_model(args.extract);
  if (args.files.empty() || args.out.empty()) {
    std::cerr << "tandem codegen: give the documents and -o DIR (or --extract FILE)\n";
    return 2;
  }
  std::vector<model::Document> documents;
  bool readable = true;
  for (const auto& f : args.files) {
    model::ParseResult r = model::load_document(f);
    for (const auto& d : r.diagnostics) std::cerr << model::format(d) << "\n";
    if (!r.ok()) {
      readable = false;
      continue;
    }
    documents.push_back(std::move(r.document));
  }
  if (!readable) return 2;
  if (!args.no_check && !check_all(documents, args, shared)) return 1;

  try {
    const codegen::GenerateReport report = codegen::generate_files(
        documents, {.directory = args.out, .force = args.force, .cmake = !args.no_cmake, .target = args.target});
    for (const auto& f : report.files) {
      const char* what = f.action == codegen::GeneratedFile::Action::created   ? "wrote    "
                         : f.action == codegen::GeneratedFile::Action::updated ? "updated  "
                                                                               : "unchanged";
      std::cout << what << " " << f.file.string() << "\n";
    }
    for (const auto& n : report.notes) std::cerr << "note: " << n << "\n";
  } catch (const std::exception& e) {
    std::cerr << "tandem codegen: " << e.what() << "\n";
    return 1;
  }
  return 0;
}

}  // namespace

void add_codegen(CLI::App& app, Shared& shared) {
  auto args = std::make_shared<CodegenArgs>();
  auto* cmd = app.add_subcommand("codegen", "Generate C++ for behavior documents, to compile into a behavior plugin");
  cmd->add_option("files", args->files, "Behavior documents (YAML)");
  cmd->add_option("-o,--output", args->out, "Directory for the sources (regenerated in place, manual sections kept)");
  cmd->add_option("--behavior-path", args->behavior_paths,
                  "Behavior plugins whose manual-section states the documents use (repeatable; then "
                  "TANDEM_BEHAVIOR_PATH)");
  cmd->add_option("--target", args->target, "Name of the plugin a new CMakeLists.txt builds (default behaviors)");
  cmd->add_option("--extract", args->extract, "Print the model embedded in a generated source or a behavior plugin");
  cmd->add_flag("--force", args->force,
                "Overwrite generated code that was edited by hand (the manual sections are kept regardless)");
  cmd->add_flag("--no-check", args->no_check, "Generate without checking the documents against the state library");
  cmd->add_flag("--no-cmake", args->no_cmake, "Write no CMakeLists.txt (one that exists is never touched)");
  cmd->footer(
      "Each document becomes DIR/<behavior name>.cpp; code between // [manual NAME] and // [/manual NAME] "
      "lines is kept byte for byte. A new DIR gets a CMakeLists.txt with tandem_add_behavior(). See "
      "docs/codegen.md.");
  cmd->callback([args, &shared] { shared.exit_code = run_codegen(*args, shared); });
}

}  // namespace tandem::app
