#pragma once
// Behavior documents as JSON: what crosses the operator link (whole documents and RFC 6902 JSON
// Patches against them), what the station serves and the browser editor edits. The JSON has the
// structure of the YAML format (docs/behavior-format.md) field for field; a parameter value that
// references a behavior parameter (`!param NAME` in YAML) is the object {"$param": "NAME"}.
//
// A document's hash is computed on this JSON, with object keys in sorted order, so the robot and
// the station agree on a version whatever order a map was written in.

#include <cstdint>
#include <string>

#include "tandem/core/value.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::model {

[[nodiscard]] Value to_json(const Document& document);
/// Whether `json` is exactly to_json(document) (objects and arrays alike, numbers equal as
/// numbers), found without building it: a JSON that patches turned into a version can then stand
/// for that version's JSON, against which the next patch is made.
[[nodiscard]] bool is_json_of(const Value& json, const Document& document);

/// Reads a document from its JSON form with the reader of the YAML form (the same Document, the
/// same checks and messages); its diagnostics name `source` and the JSON Pointer of the value
/// (Diagnostic::pointer), and the Document's locations stay unknown.
[[nodiscard]] ParseResult document_from_json(const Value& json, std::string source = "<json>");

/// The version of a document: 16 hex digits of FNV-1a 64 over its sorted JSON.
[[nodiscard]] std::string document_hash(const Document& document);
/// The 32-bit behavior id the heartbeat carries for a version with this hash.
[[nodiscard]] std::uint32_t behavior_id_of(const std::string& hash) noexcept;

}  // namespace tandem::model
