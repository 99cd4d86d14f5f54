#pragma once
// Test support for the code generation tests: documents and files of the source tree, the test
// plugins, temporary directories, and whether a library image is still mapped.

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "tandem/model/diagnostic.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::codegen::testing {

namespace fs = std::filesystem;

inline const fs::path source_dir = TANDEM_SOURCE_DIR;
inline const fs::path examples_dir = source_dir / "examples" / "behaviors";
inline const fs::path tutorial_dir = source_dir / "examples" / "t02_compiled_behavior";
inline const fs::path data_dir = source_dir / "tests" / "codegen" / "data";
inline const fs::path plugin_dir = TANDEM_CODEGEN_PLUGIN_DIR;

inline fs::path plugin(const std::string& name) {
  return plugin_dir / (name + TANDEM_CODEGEN_PLUGIN_SUFFIX);
}

inline std::string read_text(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  EXPECT_TRUE(in.good()) << "cannot read " << file;
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

inline void write_text(const fs::path& file, const std::string& text) {
  std::ofstream out(file, std::ios::binary | std::ios::trunc);
  out << text;
}

inline model::Document load(const fs::path& file) {
  model::ParseResult r = model::load_document(file);
  for (const auto& d : r.diagnostics) ADD_FAILURE() << model::format(d);
  return std::move(r.document);
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

/// Whether the image of `library` is still mapped in this process (/proc/self/maps names the file
/// it was loaded from, also once that file is deleted).
inline bool mapped(const fs::path& library_file) {
  std::ifstream maps("/proc/self/maps");
  std::string line;
  while (std::getline(maps, line)) {
    if (contains(line, library_file.string())) return true;
  }
  return false;
}

/// A temporary directory, removed at the end of the test.
struct TempDir {
  explicit TempDir(const std::string& name)
      : path(fs::temp_directory_path() / ("tandem-codegen-test-" + name + "-" + std::to_string(::getpid()))) {
    fs::remove_all(path);
    fs::create_directories(path);
  }
  TempDir(const TempDir&) = delete;
  TempDir& operator=(const TempDir&) = delete;
  ~TempDir() {
    std::error_code ec;
    fs::remove_all(path, ec);
  }
  fs::path path;
};

}  // namespace tandem::codegen::testing
