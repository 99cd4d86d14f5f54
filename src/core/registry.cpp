#include "tandem/core/registry.hpp"

#include <algorithm>
#include <vector>

#include "tandem/core/edit_distance.hpp"

namespace tandem {

std::size_t edit_distance(std::string_view a, std::string_view b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

void StateRegistry::add(std::shared_ptr<const Implementation> implementation) {
  if (!implementation) throw LogicError("cannot register a null state implementation");
  validate_spec(implementation->name, implementation->spec);
  if (!implementation->create) {
    throw LogicError("state implementation '" + implementation->name + "' has no factory: it cannot be created");
  }
  if (auto it = implementations_.find(implementation->name); it != implementations_.end()) {
    throw LogicError("state implementation '" + implementation->name + "' from " + implementation->origin +
                     " is already registered from " + it->second->origin + ": rename one of them");
  }
  implementations_.emplace(implementation->name, std::move(implementation));
}

std::shared_ptr<const Implementation> StateRegistry::find(std::string_view name) const {
  const auto it = implementations_.find(name);
  return it == implementations_.end() ? nullptr : it->second;
}

std::shared_ptr<const Implementation> StateRegistry::at(std::string_view name) const {
  if (auto impl = find(name)) return impl;
  std::string best;
  std::size_t best_distance = 4;
  for (const auto& [known, impl] : implementations_) {
    const std::size_t d = edit_distance(name, known);
    if (d < best_distance) {
      best_distance = d;
      best = known;
    }
  }
  throw LogicError("unknown state implementation '" + std::string(name) + "'" +
                   (best.empty() ? ": is the plugin that provides it loaded?" : ": did you mean '" + best + "'?"));
}

std::vector<std::string> StateRegistry::names() const {
  std::vector<std::string> out;
  out.reserve(implementations_.size());
  for (const auto& [name, impl] : implementations_) out.push_back(name);
  return out;
}

}  // namespace tandem
