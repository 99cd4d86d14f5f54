#pragma once
// The sim's data files (sites, timelines, operator scripts) are YAML: read into a tree that
// remembers where every value was, then read by each format's rules with the helpers below, which
// throw SiteError "file:line:column: what is wrong; what to write instead".

#include <filesystem>
#include <initializer_list>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/sim/site.hpp"

namespace tandem::sim {

/// A YAML value with the place it was read from.
struct Yaml {
  enum class Kind { null, scalar, sequence, mapping } kind = Kind::null;
  std::string text;   ///< a scalar's text
  bool plain = true;  ///< a scalar written without quotes
  Place place;
  std::vector<Yaml> items;                    ///< a sequence's
  std::vector<std::pair<Yaml, Yaml>> fields;  ///< a mapping's: key, value
};

/// Reads YAML text; throws SiteError at the place of a syntax error.
[[nodiscard]] Yaml read_yaml(std::string_view text, const std::string& file);
/// A file's text; throws SiteError when it cannot be read.
[[nodiscard]] std::string read_text_file(const std::filesystem::path& file);

namespace yaml {

[[noreturn]] void fail(const Place& at, const std::string& message);
/// "'x'", "a list", ... for messages.
[[nodiscard]] std::string kind_name(const Yaml& y);
const Yaml& mapping(const Yaml& y, const std::string& what);
const Yaml& sequence(const Yaml& y, const std::string& what);
/// Refuses keys outside `allowed`, and a key given twice.
void only(const Yaml& map, std::initializer_list<std::string_view> allowed, const std::string& what);
[[nodiscard]] const Yaml* field(const Yaml& map, std::string_view key);
const Yaml& required(const Yaml& map, std::string_view key, const std::string& what);
[[nodiscard]] double number(const Yaml& y, const std::string& what);
[[nodiscard]] double number(const Yaml& map, std::string_view key, double fallback, const std::string& what);
[[nodiscard]] double positive(const Yaml& y, const std::string& what);
[[nodiscard]] double positive(const Yaml& map, std::string_view key, double fallback, const std::string& what);
[[nodiscard]] bool boolean(const Yaml& y, const std::string& what);
[[nodiscard]] std::string text_of(const Yaml& y, const std::string& what);
/// A text without spaces (an id).
[[nodiscard]] std::string name(const Yaml& y, const std::string& what);
/// Requires `format: 1`.
void check_format(const Yaml& root, const std::string& what);

}  // namespace yaml

}  // namespace tandem::sim
