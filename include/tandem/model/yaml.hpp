#pragma once
// Behavior documents on disk (docs/behavior-format.md). Reading never crashes and never accepts
// garbage silently: anything that is not the format is a diagnostic with file, line and column.
// Writing is canonical: the same model always gives the same bytes, in a fixed key order, so a small
// edit gives a small diff; saving is atomic (temporary file, fsync, rename).

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/model/diagnostic.hpp"
#include "tandem/model/document.hpp"

namespace tandem::model {

struct ParseResult {
  /// The document as far as it could be read. Complete and faithful only when ok().
  Document document;
  /// Parse errors (codes in docs/checks.md, section "Reading"); empty on success.
  std::vector<Diagnostic> diagnostics;

  [[nodiscard]] bool ok() const noexcept { return !has_errors(diagnostics); }
};

/// Parses YAML text. `file` names the source in diagnostics and is kept in Document::file.
[[nodiscard]] ParseResult parse_document(std::string_view text, std::string file = {});
/// Reads and parses a file; a file that cannot be read gives the diagnostic "file-unreadable".
[[nodiscard]] ParseResult load_document(const std::filesystem::path& file);

/// The canonical YAML text of `document`.
[[nodiscard]] std::string write_document(const Document& document);
/// Writes `document` to `file` atomically: a temporary file in the same directory, fsync, rename,
/// fsync of the directory. Throws std::filesystem::filesystem_error on failure; the old file, if
/// any, is then left as it was.
void save_document(const Document& document, const std::filesystem::path& file);
/// Writes `text` to `file` atomically, as save_document does.
void write_file_atomically(const std::filesystem::path& file, std::string_view text);

}  // namespace tandem::model
