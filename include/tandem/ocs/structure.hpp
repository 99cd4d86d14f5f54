#pragma once
// What the station knows about a version of a behavior that runs on the robot: its tree of state
// instantiations with their ids, paths, outcome names and transitions, made from the behavior
// document and the state library (paper, Section V: the robot sends ids and outcome indices, the
// station knows what they mean). Embedded behaviors are expanded from the station's library, the
// way the robot's builder expands them, so that every path the robot reports has a node here.

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "tandem/core/event.hpp"
#include "tandem/core/node.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/resolver.hpp"

namespace tandem::ocs {

/// One state instantiation (or container) of the running behavior.
struct StructureNode {
  StateId id = 0;
  std::string path;  ///< "/" for the root, "/a/b" below
  std::string name;  ///< the last element of the path ("" for the root)
  NodeKind kind = NodeKind::state;
  std::string implementation;  ///< a leaf's state implementation, an embedded behavior's name, or ""
  bool embedded = false;       ///< a container that is an embedded behavior
  /// The outcome names by index, as the robot numbers them. For a leaf they come from the state
  /// library; when the station lacks the implementation, `outcomes_known` is false and the names
  /// are only those the document connects (their indices are then not the robot's).
  std::vector<std::string> outcomes;
  bool outcomes_known = true;
  std::optional<std::size_t> parent;   ///< index of the container in Structure::nodes()
  std::vector<std::size_t> children;   ///< indices, in document order
  std::optional<std::size_t> initial;  ///< state machine and priority: the index of the initial child
  /// Where each outcome leads in the parent state machine: a sibling (node index) or an outcome of
  /// the parent (its outcome index); neither when not connected or unknown.
  struct Target {
    std::optional<std::size_t> sibling;
    std::optional<std::size_t> outcome;
  };
  std::vector<Target> targets;
  std::size_t depth = 0;

  [[nodiscard]] bool is_container() const noexcept { return kind != NodeKind::state; }
};

class Structure {
public:
  /// The tree of `document`. `registry` names the leaves' outcomes (nullptr: from the document
  /// alone); `resolver` finds embedded behaviors; `parameters` are the behavior's parameter values
  /// when known (the outcomes of some states depend on them; defaults stand in for the others).
  [[nodiscard]] static Structure of(std::shared_ptr<const model::Document> document, const StateRegistry* registry,
                                    const model::BehaviorResolver& resolver,
                                    const std::vector<std::pair<std::string, Value>>& parameters = {});

  [[nodiscard]] const std::shared_ptr<const model::Document>& document() const noexcept { return document_; }
  /// The document's version (model::document_hash) and the behavior id the robot gives it.
  [[nodiscard]] const std::string& hash() const noexcept { return hash_; }
  [[nodiscard]] std::uint32_t behavior_id() const noexcept { return behavior_id_; }
  [[nodiscard]] const std::vector<StructureNode>& nodes() const noexcept { return nodes_; }
  [[nodiscard]] const StructureNode& root() const noexcept { return nodes_.front(); }
  /// The node with this id, or nullptr.
  [[nodiscard]] const StructureNode* find(StateId id) const noexcept;
  [[nodiscard]] std::optional<std::size_t> index_of(StateId id) const noexcept;
  /// The node's path, or "#<id>" for an id that is not in the tree.
  [[nodiscard]] std::string path_of(StateId id) const;
  /// The name of outcome `index` of the node, or "#<index>" when not known.
  [[nodiscard]] std::string outcome_name(StateId id, std::size_t index) const;
  /// Embedded behaviors the station's library did not have (their insides are unknown).
  [[nodiscard]] const std::vector<std::string>& missing() const noexcept { return missing_; }

private:
  std::shared_ptr<const model::Document> document_;
  std::string hash_;
  std::uint32_t behavior_id_ = 0;
  std::vector<StructureNode> nodes_;
  std::unordered_map<StateId, std::size_t> by_id_;
  std::vector<std::string> missing_;

  friend class StructureBuilder;
};

}  // namespace tandem::ocs
