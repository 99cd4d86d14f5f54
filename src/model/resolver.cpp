#include "tandem/model/resolver.hpp"

#include <algorithm>

#include "tandem/model/yaml.hpp"

namespace tandem::model {

BehaviorResolver no_behaviors() {
  return [](std::string_view) -> std::shared_ptr<const Document> { return nullptr; };
}

bool BehaviorSet::add(Document document) {
  return add(std::make_shared<const Document>(std::move(document)));
}

bool BehaviorSet::add(std::shared_ptr<const Document> document) {
  if (!document) return false;
  return documents_.emplace(document->name, std::move(document)).second;
}

std::vector<Diagnostic> BehaviorSet::load_directory(const std::filesystem::path& directory) {
  std::vector<Diagnostic> out;
  std::error_code ec;
  std::vector<std::filesystem::path> files;
  for (std::filesystem::directory_iterator it(directory, ec), end; !ec && it != end; it.increment(ec)) {
    const auto ext = it->path().extension();
    if (it->is_regular_file(ec) && (ext == ".yaml" || ext == ".yml")) files.push_back(it->path());
  }
  if (ec) {
    out.push_back({Severity::error,
                   "file-unreadable",
                   "the directory cannot be read: " + ec.message(),
                   {},
                   directory.string(),
                   {}});
    return out;
  }
  std::sort(files.begin(), files.end());  // the same order, and so the same diagnostics, every time
  for (const auto& f : files) {
    ParseResult r = load_document(f);
    out.insert(out.end(), r.diagnostics.begin(), r.diagnostics.end());
    if (!r.ok()) continue;
    const std::string name = r.document.name;
    const Location where = r.document.where;
    if (!add(std::move(r.document))) {
      out.push_back({Severity::error,
                     "behavior-duplicate",
                     "behavior '" + name + "' is also defined in " + documents_.at(name)->file +
                         ": give each behavior its own name",
                     {},
                     f.string(),
                     where});
    }
  }
  return out;
}

std::shared_ptr<const Document> BehaviorSet::find(std::string_view name) const {
  const auto it = documents_.find(name);
  return it == documents_.end() ? nullptr : it->second;
}

std::vector<std::string> BehaviorSet::names() const {
  std::vector<std::string> out;
  for (const auto& [name, d] : documents_) out.push_back(name);
  return out;
}

BehaviorResolver BehaviorSet::resolver() const {
  return [this](std::string_view name) { return find(name); };
}

}  // namespace tandem::model
