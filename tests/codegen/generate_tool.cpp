// tandem-codegen-generate [--names-match-files] [--cmake] -o DIR FILE...: what `tandem codegen` does
// (with --cmake, the CMakeLists.txt too), without the state library's check, so that the test build
// generates the examples' sources without building the whole `tandem` command. With --names-match-files, each behavior's source must be called like
// its document (hello_world.yaml -> hello_world.cpp), which the build declares as its outputs.

#include <filesystem>
#include <iostream>
#include <string>
#include <vector>

#include "tandem/codegen/generate.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/yaml.hpp"

namespace fs = std::filesystem;
using namespace tandem;

int main(int argc, char** argv) {
  std::vector<std::string> files;
  std::string out;
  bool names_match = false;
  bool cmake = false;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (arg == "-o" && i + 1 < argc) {
      out = argv[++i];
    } else if (arg == "--names-match-files") {
      names_match = true;
    } else if (arg == "--cmake") {
      cmake = true;
    } else {
      files.push_back(arg);
    }
  }
  if (out.empty() || files.empty()) {
    std::cerr << "usage: tandem-codegen-generate [--names-match-files] [--cmake] -o DIR FILE...\n";
    return 2;
  }
  std::vector<model::Document> documents;
  for (const auto& f : files) {
    model::ParseResult r = model::load_document(f);
    for (const auto& d : r.diagnostics) std::cerr << model::format(d) << "\n";
    if (!r.ok()) return 2;
    if (names_match && codegen::identifier_of(r.document.name) != fs::path(f).stem().string()) {
      std::cerr << f << ": behavior '" << r.document.name << "' is generated into "
                << codegen::identifier_of(r.document.name) << ".cpp: call the document like that\n";
      return 2;
    }
    documents.push_back(std::move(r.document));
  }
  try {
    const auto report = codegen::generate_files(documents, {.directory = out, .force = true, .cmake = cmake});
    // The build checks the outputs' times: an unchanged file counts as made now.
    for (const auto& f : report.files) fs::last_write_time(f.file, fs::file_time_type::clock::now());
  } catch (const std::exception& e) {
    std::cerr << "tandem-codegen-generate: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
