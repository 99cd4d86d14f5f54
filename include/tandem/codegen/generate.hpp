#pragma once
// Code generation (paper, Section VI.C): the model is the source, C++ is generated from it, and an
// expert's code in the marked manual sections survives every regeneration byte for byte.
//
// A generated file is plain text with marker lines, read back without interpreting any C++:
//
//   // [manual NAME] what the section is for          <- begin marker (its comment is generated)
//   ...your code, kept byte for byte...
//   // [/manual NAME]                                  <- end marker
//
//   // [model] ...
//   constexpr char model[] = R"tandem-model(
//   ...the document's canonical YAML...
//   )tandem-model";
//   // [/model]
//
// The sections, in file order: "includes" (#include lines), "helpers" (functions and state classes
// of this behavior), "states" (registration of those state classes, so that the model can use them)
// and "creation" (code run each time the behavior is created, before its states are built).
// docs/codegen.md shows a whole file.

#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/model/document.hpp"

namespace tandem::codegen {

/// The version of the generated code's shape; the header of every generated file names it.
inline constexpr int generator_version = 1;

/// The text of one manual section: everything between its two marker lines.
struct ManualSection {
  std::string name;
  std::string text;

  bool operator==(const ManualSection&) const = default;
};

/// The names of the manual sections the generator writes, in file order.
[[nodiscard]] const std::vector<std::string>& manual_section_names();

/// The manual sections of a generated file, in file order, found by their marker lines. Throws
/// LogicError naming the line when the markers do not pair up (a section opened twice, never
/// closed, closed under another name, or nested).
[[nodiscard]] std::vector<ManualSection> manual_sections(std::string_view source);

/// The document embedded in a generated file (its canonical YAML), found by its markers; nullopt
/// when the text holds none. Manual sections are skipped, whatever they contain.
[[nodiscard]] std::optional<std::string> extract_document(std::string_view source);

/// Whether `source` was written by the generator (its first line says so).
[[nodiscard]] bool is_generated(std::string_view source) noexcept;

/// "Hello World" -> "hello_world": the behavior's name as a C++ identifier (and file name stem).
/// Throws LogicError when the name has no letter or digit.
[[nodiscard]] std::string identifier_of(std::string_view behavior_name);

/// The C++ source of `document`: its behavior built with the builder API, the manual sections (the
/// text given for each name; empty for the others) and the embedded document. Deterministic: the
/// same document and sections always give the same bytes. Throws LogicError when the document
/// cannot be generated (a manual section the generator does not write, a value that has no C++
/// literal, a document that holds the raw string's delimiter).
[[nodiscard]] std::string generate_source(const model::Document& document,
                                          const std::vector<ManualSection>& manual = {});

/// The source of `document` for a file that holds `existing`: its manual sections kept byte for
/// byte. Throws LogicError, without writing anything, when `existing` was not written by the
/// generator, its markers are broken, it has a section the generator does not write, or its
/// generated part was edited since it was generated (moved code would be lost) — unless `force`,
/// which keeps the manual sections and overwrites the rest.
[[nodiscard]] std::string regenerate_source(std::string_view existing, const model::Document& document,
                                            bool force = false);

/// A CMakeLists.txt for a project that compiles `sources` into the behavior plugin `target` with
/// find_package(Tandem) and tandem_add_behavior().
[[nodiscard]] std::string cmake_project(const std::string& target, const std::vector<std::string>& sources);

struct GenerateOptions {
  std::filesystem::path directory;
  /// Overwrite generated parts that were edited by hand (manual sections are kept regardless).
  bool force = false;
  /// Write DIR/CMakeLists.txt when there is none (an existing one is never touched).
  bool cmake = true;
  /// The plugin target the CMakeLists.txt makes.
  std::string target = "behaviors";
};

struct GeneratedFile {
  enum class Action { created, updated, unchanged };
  std::filesystem::path file;
  Action action = Action::created;
};

struct GenerateReport {
  std::vector<GeneratedFile> files;  ///< the sources, then the CMakeLists.txt when written
  /// Things to know that are not errors: an existing CMakeLists.txt that does not name a source.
  std::vector<std::string> notes;
};

/// Writes the source of every document into `options.directory` (created if needed), named after
/// the behavior (identifier_of + ".cpp"); an existing file is regenerated with regenerate_source.
/// Everything is generated before anything is written: any error (two behaviors with one file
/// name, an edited file) throws LogicError naming the file, and no file changes. Unchanged files
/// are not rewritten, so a build does not recompile them.
GenerateReport generate_files(const std::vector<model::Document>& documents, const GenerateOptions& options);

}  // namespace tandem::codegen
