#pragma once
// What the parser and the checker say about a document: structured, so that the command line, the
// engine before a switch and the editor each show it their way. Every code is listed with its
// meaning in docs/checks.md.

#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/event.hpp"
#include "tandem/model/document.hpp"

namespace tandem::model {

struct Diagnostic {
  Severity severity = Severity::error;
  std::string code;     ///< stable, kebab-case: "key-may-be-undefined"
  std::string message;  ///< one sentence: what is wrong and what is expected
  std::string path;     ///< the state path it concerns ("/a/b"), or "" for the behavior as a whole
  std::string file;     ///< "" when the document was not read from a file
  Location where{};
  /// For a document read from its JSON form: the JSON Pointer (RFC 6901) of the value concerned,
  /// "/root/states/3/rate"; "" for the document as a whole and for documents read from YAML.
  std::string pointer{};

  bool operator==(const Diagnostic&) const = default;
};

/// "file:line:column: severity: message [code]" (the parts that are known), as compilers print;
/// "source#/json/pointer: severity: message [code]" for a document read from JSON.
[[nodiscard]] std::string format(const Diagnostic& diagnostic);
/// The diagnostics as a JSON array of objects with the fields of Diagnostic.
[[nodiscard]] Value to_json(std::span<const Diagnostic> diagnostics);

[[nodiscard]] bool has_errors(std::span<const Diagnostic> diagnostics) noexcept;
[[nodiscard]] std::size_t count(std::span<const Diagnostic> diagnostics, Severity severity) noexcept;

/// Every code the parser and the checker can report, with its severity, in the order of docs/checks.md.
struct CodeInfo {
  std::string_view code;
  Severity severity;
  std::string_view summary;
};
[[nodiscard]] std::span<const CodeInfo> diagnostic_codes() noexcept;

}  // namespace tandem::model
