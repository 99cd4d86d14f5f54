#pragma once
// The station's behavior library: a directory of behavior documents that operators read, edit,
// check and start. Files are named by their file name ("inspect_site.yaml"); each read gives the
// file's version (a hash of its bytes), and a write names the version it replaces, so that a
// write over a file that changed on disk since it was read is refused. Nothing is lost then: the
// refused text is saved beside the file (FILE.conflict-VERSION, which the library does not load)
// and the current text is returned, so that the editor can show both.
//
// Writes are atomic (model::write_file_atomically) and serialised within the station; a file is
// written only if it parses, and only if no other file of the library uses its behavior's name.

#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/resolver.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::ocs {

/// The version of a file: 16 hex digits of FNV-1a 64 over its bytes.
[[nodiscard]] std::string version_of(std::string_view bytes) noexcept;
/// Whether `name` may name a library file: letters, digits, '.', '_' and '-', not starting with
/// '.', ending in ".yaml" or ".yml", at most 200 characters. Nothing else reaches the disk.
[[nodiscard]] bool is_library_file_name(std::string_view name) noexcept;

/// One file of the library, as listed.
struct LibraryEntry {
  std::string file;
  std::string version;      ///< of the bytes on disk
  bool ok = false;          ///< whether it parses
  std::string name;         ///< the behavior's name (when it parses)
  std::string hash;         ///< model::document_hash, what the robot verifies (when it parses)
  std::string description;  ///< when it parses
  std::vector<std::string> tags;
  std::vector<model::Diagnostic> diagnostics;  ///< parse errors
};

/// One file, read.
struct LibraryFile {
  std::string file;
  std::string version;
  std::string text;
  model::ParseResult parsed;
  std::string hash;  ///< "" when it does not parse
};

enum class WriteStatus : std::uint8_t {
  written,    ///< an existing file was replaced
  created,    ///< a new file
  removed,    ///< remove(): the file is gone
  conflict,   ///< the file changed since `base` (or exists, for a create): nothing written but the copy beside it
  invalid,    ///< the text does not parse, or its behavior's name is another file's
  not_found,  ///< remove() of a file that does not exist
};
[[nodiscard]] std::string_view to_string(WriteStatus status) noexcept;

struct WriteResult {
  WriteStatus status = WriteStatus::invalid;
  std::string message;  ///< what happened, in words
  std::string version;  ///< written / created: the new version
  std::string hash;     ///< written / created: the document's hash
  // conflict: what is on disk now, and where the refused text went.
  bool current_exists = false;
  std::string current_version;
  std::string current_text;
  std::string saved_as;                        ///< file name of the copy beside it
  std::vector<model::Diagnostic> diagnostics;  ///< invalid: why
};

class Library {
public:
  /// Creates the directory when it does not exist; throws tandem::Error when it cannot.
  explicit Library(std::filesystem::path directory);

  [[nodiscard]] const std::filesystem::path& directory() const noexcept { return directory_; }

  /// Every *.yaml and *.yml file, sorted by file name.
  [[nodiscard]] std::vector<LibraryEntry> list() const;
  /// nullopt when there is no such file (or the name is not a library file's).
  [[nodiscard]] std::optional<LibraryFile> read(std::string_view file) const;
  /// Replaces `file` by `text` if its version on disk is still `base`; creates it when `base` is
  /// nullopt and it does not exist.
  [[nodiscard]] WriteResult write(std::string_view file, std::string_view text, const std::optional<std::string>& base);
  /// Removes `file` if its version on disk is still `base`.
  [[nodiscard]] WriteResult remove(std::string_view file, const std::string& base);

  /// Every document that parses, by behavior name (a name two files use: the first file's).
  [[nodiscard]] model::BehaviorSet behaviors() const;
  /// The document whose model::document_hash is `hash`, or nullptr.
  [[nodiscard]] std::shared_ptr<const model::Document> find_by_hash(std::string_view hash) const;
  /// The document of the behavior called `name`, or nullptr.
  [[nodiscard]] std::shared_ptr<const model::Document> find_by_name(std::string_view name) const;

private:
  [[nodiscard]] std::vector<std::pair<std::string, std::string>> files() const;  // name, bytes

  std::filesystem::path directory_;
  mutable std::mutex mutex_;  ///< serialises writes (and reads against them)
};

/// What check answers: parse and checker diagnostics of one document, the library resolving its
/// embedded behaviors (the document itself standing in for the library's version of it).
[[nodiscard]] std::vector<model::Diagnostic> check_document(const model::ParseResult& parsed,
                                                            const StateRegistry& registry, const Library* library);

}  // namespace tandem::ocs
