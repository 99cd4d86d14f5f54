#pragma once
// Embedded behaviors are named in documents; a resolver finds the document of a behavior by name.
// The checker and the builder take one, so that documents may come from a directory, the operator
// station's library or memory alike.

#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/model/diagnostic.hpp"
#include "tandem/model/document.hpp"

namespace tandem::model {

/// The document of the behavior called `name`, or nullptr when there is none.
using BehaviorResolver = std::function<std::shared_ptr<const Document>(std::string_view name)>;

/// A resolver that knows no behavior.
[[nodiscard]] BehaviorResolver no_behaviors();

/// A set of documents by behavior name: what a resolver usually looks in.
class BehaviorSet {
 public:
  /// Adds a document under its name; returns false (and changes nothing) when the name is taken.
  bool add(Document document);
  bool add(std::shared_ptr<const Document> document);
  /// Parses every *.yaml and *.yml file of `directory` (not recursively) and adds those that parse;
  /// returns the parse diagnostics, and "behavior-duplicate" for a name that two files use.
  [[nodiscard]] std::vector<Diagnostic> load_directory(const std::filesystem::path& directory);

  [[nodiscard]] std::shared_ptr<const Document> find(std::string_view name) const;
  [[nodiscard]] std::size_t size() const noexcept { return documents_.size(); }
  [[nodiscard]] std::vector<std::string> names() const;
  /// A resolver reading this set; the set must outlive it.
  [[nodiscard]] BehaviorResolver resolver() const;

 private:
  std::map<std::string, std::shared_ptr<const Document>, std::less<>> documents_;
};

}  // namespace tandem::model
