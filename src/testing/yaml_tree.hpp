#pragma once
// Test files are small, so they are read in two steps: libfyaml's event stream, as behavior
// documents read it (src/model/yaml_events.hpp), becomes a tree of YAML nodes that remember their
// line and column, and the test reader walks that tree, in which the keys of a mapping can be looked
// at in any order. (libfyaml's own document tree gives no line and column for mappings and lists.)
// Broken YAML, anchors, aliases, tags and duplicate keys are diagnostics here, with the codes
// behavior documents use (docs/checks.md, section "Reading").

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/value.hpp"
#include "tandem/model/diagnostic.hpp"

namespace tandem::testing::detail {

struct YamlEntry;

struct YamlNode {
  enum class Kind : std::uint8_t { scalar, mapping, sequence };
  Kind kind = Kind::scalar;
  std::string text;   ///< scalar only
  bool plain = true;  ///< scalar only: unquoted, so it may be a number, a bool or null
  model::Location where{};
  std::vector<YamlEntry> entries;  ///< mapping only, in file order
  std::vector<YamlNode> items;     ///< sequence only

  [[nodiscard]] bool is_scalar() const noexcept { return kind == Kind::scalar; }
  [[nodiscard]] bool is_mapping() const noexcept { return kind == Kind::mapping; }
  [[nodiscard]] bool is_sequence() const noexcept { return kind == Kind::sequence; }
  /// A plain null scalar: ~, null or nothing at all.
  [[nodiscard]] bool is_null() const;
  /// "a mapping", "a list", "a scalar ('text')" for messages.
  [[nodiscard]] std::string shape() const;
  /// The JSON value the node denotes, scalars resolved as behavior documents resolve them.
  [[nodiscard]] Value value() const;
  /// The entry called `key` of a mapping, or nullptr.
  [[nodiscard]] const YamlEntry* find(std::string_view key) const noexcept;
};

struct YamlEntry {
  std::string key;
  model::Location where{};  ///< where the key is written
  YamlNode value;
};

struct YamlTree {
  std::optional<YamlNode> root;  ///< nullopt for an empty file or broken YAML
  std::vector<model::Diagnostic> diagnostics;
};

/// Reads one YAML document. `file` names the source in diagnostics.
[[nodiscard]] YamlTree read_yaml(std::string_view text, const std::string& file);

}  // namespace tandem::testing::detail
