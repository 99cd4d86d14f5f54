#include "tandem/ocs/library.hpp"

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "tandem/core/error.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/json.hpp"

namespace tandem::ocs {

namespace fs = std::filesystem;

namespace {

[[nodiscard]] std::optional<std::string> read_bytes(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) return std::nullopt;
  std::ostringstream out;
  out << in.rdbuf();
  if (in.bad()) return std::nullopt;
  return std::move(out).str();
}

[[nodiscard]] bool ends_with(std::string_view text, std::string_view end) noexcept {
  return text.size() >= end.size() && text.substr(text.size() - end.size()) == end;
}

}  // namespace

std::string version_of(std::string_view bytes) noexcept {
  std::uint64_t h = 14695981039346656037ull;
  for (const char c : bytes) {
    h ^= static_cast<std::uint8_t>(c);
    h *= 1099511628211ull;
  }
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(h));
  return text;
}

bool is_library_file_name(std::string_view name) noexcept {
  if (name.empty() || name.size() > 200 || name.front() == '.') return false;
  for (const char c : name) {
    const bool ok =
        (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '.' || c == '_' || c == '-';
    if (!ok) return false;
  }
  return (ends_with(name, ".yaml") && name.size() > 5) || (ends_with(name, ".yml") && name.size() > 4);
}

std::string_view to_string(WriteStatus status) noexcept {
  switch (status) {
    case WriteStatus::written: return "written";
    case WriteStatus::created: return "created";
    case WriteStatus::removed: return "removed";
    case WriteStatus::conflict: return "conflict";
    case WriteStatus::invalid: return "invalid";
    case WriteStatus::not_found: return "not_found";
  }
  return "invalid";
}

Library::Library(fs::path directory) : directory_(std::move(directory)) {
  std::error_code ec;
  fs::create_directories(directory_, ec);
  if (!fs::is_directory(directory_, ec)) {
    throw Error("behavior library: '" + directory_.string() + "' is not a directory" +
                (ec ? ": " + ec.message() : std::string()));
  }
}

std::vector<std::pair<std::string, std::string>> Library::files() const {
  std::vector<std::pair<std::string, std::string>> out;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(directory_, ec)) {
    const std::string name = entry.path().filename().string();
    if (!is_library_file_name(name) || !entry.is_regular_file(ec)) continue;
    if (auto bytes = read_bytes(entry.path())) out.emplace_back(name, std::move(*bytes));
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<LibraryEntry> Library::list() const {
  const std::lock_guard lock(mutex_);
  std::vector<LibraryEntry> out;
  for (const auto& [name, bytes] : files()) {
    LibraryEntry e;
    e.file = name;
    e.version = version_of(bytes);
    model::ParseResult parsed = model::parse_document(bytes, name);
    e.ok = parsed.ok();
    if (e.ok) {
      e.name = parsed.document.name;
      e.hash = model::document_hash(parsed.document);
      e.description = parsed.document.description;
      e.tags = parsed.document.tags;
    } else {
      e.diagnostics = std::move(parsed.diagnostics);
    }
    out.push_back(std::move(e));
  }
  return out;
}

std::optional<LibraryFile> Library::read(std::string_view file) const {
  if (!is_library_file_name(file)) return std::nullopt;
  const std::lock_guard lock(mutex_);
  auto bytes = read_bytes(directory_ / std::string(file));
  if (!bytes) return std::nullopt;
  LibraryFile out;
  out.file = std::string(file);
  out.version = version_of(*bytes);
  out.parsed = model::parse_document(*bytes, out.file);
  if (out.parsed.ok()) out.hash = model::document_hash(out.parsed.document);
  out.text = std::move(*bytes);
  return out;
}

WriteResult Library::write(std::string_view file, std::string_view text, const std::optional<std::string>& base) {
  WriteResult r;
  if (!is_library_file_name(file)) {
    r.message = "'" + std::string(file) + "' is no library file name (letters, digits, '.', '_', '-'; ending in .yaml)";
    return r;
  }
  const std::string name(file);
  model::ParseResult parsed = model::parse_document(text, name);
  if (!parsed.ok()) {
    r.message = "the text is not a behavior document: nothing was written";
    r.diagnostics = std::move(parsed.diagnostics);
    return r;
  }
  const std::lock_guard lock(mutex_);
  const fs::path path = directory_ / name;
  const auto current = read_bytes(path);
  r.current_exists = current.has_value();
  if (current) {
    r.current_version = version_of(*current);
    r.current_text = *current;
  }
  const bool stale = base ? (!current || r.current_version != *base) : current.has_value();
  if (stale) {
    r.status = WriteStatus::conflict;
    r.saved_as = name + ".conflict-" + version_of(text);
    try {
      model::write_file_atomically(directory_ / r.saved_as, text);
    } catch (const std::exception& e) {
      r.saved_as.clear();
      r.message = std::string("could not keep the refused text beside the file: ") + e.what() + "; ";
    }
    if (!base) {
      r.message += "'" + name + "' exists already (version " + r.current_version + "): read it and write over that";
    } else if (!current) {
      r.message += "'" + name + "' was removed since version " + *base + " was read";
    } else {
      r.message += "'" + name + "' changed since version " + *base + " was read: it is " + r.current_version + " now";
    }
    if (!r.saved_as.empty()) r.message += "; the text sent is kept as " + r.saved_as;
    return r;
  }
  // Behavior names are unique in a library: embedded behaviors are found by name.
  for (const auto& [other, bytes] : files()) {
    if (other == name) continue;
    const model::ParseResult o = model::parse_document(bytes, other);
    if (o.ok() && o.document.name == parsed.document.name) {
      r.message = "behavior '" + parsed.document.name + "' is in '" + other + "' already: give it another name";
      model::Diagnostic d;
      d.code = "behavior-duplicate";
      d.message = r.message;
      d.file = name;
      r.diagnostics.push_back(std::move(d));
      return r;
    }
  }
  try {
    model::write_file_atomically(path, text);
  } catch (const std::exception& e) {
    r.message = std::string("could not write '") + name + "': " + e.what();
    return r;
  }
  r.status = current ? WriteStatus::written : WriteStatus::created;
  r.version = version_of(text);
  r.hash = model::document_hash(parsed.document);
  r.message = "'" + name + "' " + std::string(to_string(r.status)) + ", version " + r.version;
  return r;
}

WriteResult Library::remove(std::string_view file, const std::string& base) {
  WriteResult r;
  if (!is_library_file_name(file)) {
    r.message = "'" + std::string(file) + "' is no library file name";
    return r;
  }
  const std::string name(file);
  const std::lock_guard lock(mutex_);
  const fs::path path = directory_ / name;
  const auto current = read_bytes(path);
  if (!current) {
    r.status = WriteStatus::not_found;
    r.message = "there is no '" + name + "'";
    return r;
  }
  r.current_exists = true;
  r.current_version = version_of(*current);
  if (r.current_version != base) {
    r.status = WriteStatus::conflict;
    r.current_text = *current;
    r.message = "'" + name + "' changed since version " + base + " was read: it is " + r.current_version + " now";
    return r;
  }
  std::error_code ec;
  if (!fs::remove(path, ec) || ec) {
    r.message = "could not remove '" + name + "': " + ec.message();
    return r;
  }
  r.status = WriteStatus::removed;
  r.message = "'" + name + "' removed";
  return r;
}

model::BehaviorSet Library::behaviors() const {
  const std::lock_guard lock(mutex_);
  model::BehaviorSet set;
  for (const auto& [name, bytes] : files()) {
    model::ParseResult parsed = model::parse_document(bytes, name);
    if (parsed.ok()) (void)set.add(std::move(parsed.document));
  }
  return set;
}

std::shared_ptr<const model::Document> Library::find_by_hash(std::string_view hash) const {
  if (hash.empty()) return nullptr;
  const std::lock_guard lock(mutex_);
  for (const auto& [name, bytes] : files()) {
    model::ParseResult parsed = model::parse_document(bytes, name);
    if (parsed.ok() && model::document_hash(parsed.document) == hash) {
      return std::make_shared<const model::Document>(std::move(parsed.document));
    }
  }
  return nullptr;
}

std::shared_ptr<const model::Document> Library::find_by_name(std::string_view name) const {
  return behaviors().find(name);
}

std::vector<model::Diagnostic> check_document(const model::ParseResult& parsed, const StateRegistry& registry,
                                              const Library* library) {
  std::vector<model::Diagnostic> out = parsed.diagnostics;
  if (!parsed.ok()) return out;
  model::BehaviorSet set;
  (void)set.add(parsed.document);  // first: it stands in for the library's version of itself
  if (library) {
    const model::BehaviorSet others = library->behaviors();
    for (const auto& name : others.names()) (void)set.add(others.find(name));
  }
  const auto checked = model::check(parsed.document, registry, set.resolver());
  out.insert(out.end(), checked.begin(), checked.end());
  return out;
}

}  // namespace tandem::ocs
