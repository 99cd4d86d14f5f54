#pragma once
// Compiled behaviors on the engine's side: loading behavior plugins, reading the model each one
// embeds, building and starting them like documents, and switching a running one to a recompiled
// version (docs/codegen.md).
//
//   auto plugin = codegen::BehaviorPlugin::open("build/behaviors.so");     // throws LogicError
//   auto patrol = plugin->find("Patrol");
//   executive.start(codegen::prepare(patrol, registry), 1);                // like a document
//   ... lock a state, rebuild the plugin, then:
//   executive.switch_to(codegen::prepare(codegen::BehaviorPlugin::open("build/behaviors.so")->find("Patrol"),
//                                        registry), 2);
//
// Lifetime: the runtime tree of a compiled behavior is code of its plugin, and so are the state
// classes of its manual sections. A built behavior owns the libraries its tree came from, and every
// State object a plugin's manual section created owns that plugin's library: after a switch, the
// library of B stays loaded while a state of B still runs in B' and is unloaded when nothing of it
// is left. Each open() loads a fresh image of the file, so a plugin rebuilt at the same path loads
// as a new version while the old one still runs.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/codegen/behavior_plugin.hpp"
#include "tandem/core/behavior.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/engine/executive.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/document.hpp"
#include "tandem/model/plugin.hpp"
#include "tandem/model/resolver.hpp"

namespace tandem::codegen {

class BehaviorPlugin;
class CompiledLibrary;

/// One behavior of a loaded behavior plugin: its model (the embedded document, read and verified
/// against the hash generated with it) and its compiled code. Shares ownership of its plugin.
class CompiledBehavior {
public:
  [[nodiscard]] const std::string& name() const noexcept { return document_->name; }
  [[nodiscard]] const model::Document& document() const noexcept { return *document_; }
  [[nodiscard]] const std::shared_ptr<const model::Document>& document_ptr() const noexcept { return document_; }
  /// The embedded document exactly as the plugin holds it: canonical YAML.
  [[nodiscard]] const std::string& document_text() const noexcept { return text_; }
  /// model::document_hash() of the document, and the 32-bit id the heartbeat carries for it: the
  /// same as for the document itself, so the station sees one version either way.
  [[nodiscard]] const std::string& hash() const noexcept { return hash_; }
  [[nodiscard]] std::uint32_t id() const noexcept { return id_; }
  [[nodiscard]] const BehaviorPlugin& plugin() const noexcept { return *plugin_; }
  /// The state classes of this behavior's manual sections (origin: the plugin's file).
  [[nodiscard]] const StateRegistry& own_states() const noexcept { return states_; }
  /// `library` with this behavior's own states added (they win over library states of the same
  /// name): what its model is checked and its tree is built with.
  [[nodiscard]] StateRegistry states_with(const StateRegistry& library) const;

private:
  friend class BehaviorPlugin;
  friend class Session;
  const BehaviorPlugin* plugin_ = nullptr;
  std::shared_ptr<const model::Document> document_;
  std::string text_, hash_;
  std::uint32_t id_ = 0;
  StateRegistry states_;
  bool (*build_)(const Build&, std::unique_ptr<Container>&, std::string&) noexcept = nullptr;
};

/// A loaded behavior plugin: its library and its behaviors.
class BehaviorPlugin : public std::enable_shared_from_this<BehaviorPlugin> {
  struct Key {
    explicit Key() = default;
  };

public:
  /// Loads a fresh image of `file` and reads every behavior in it. Throws LogicError, naming the
  /// file and saying what to do, when it cannot be loaded, is not a behavior plugin (a state plugin
  /// is told so), was built for another ABI version or layout, holds no behavior, holds a model that
  /// does not read or was changed after generation, or its state registration fails.
  [[nodiscard]] static std::shared_ptr<const BehaviorPlugin> open(const std::filesystem::path& file);

  explicit BehaviorPlugin(Key /*key*/) {}
  BehaviorPlugin(const BehaviorPlugin&) = delete;
  BehaviorPlugin& operator=(const BehaviorPlugin&) = delete;
  ~BehaviorPlugin();

  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }
  /// Every behavior, in the order the plugin declares them; each shares ownership of the plugin.
  [[nodiscard]] std::vector<std::shared_ptr<const CompiledBehavior>> behaviors() const;
  [[nodiscard]] std::shared_ptr<const CompiledBehavior> find(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> names() const;
  /// The loaded image, for those who must know when it is unloaded (tests, diagnostics).
  [[nodiscard]] std::weak_ptr<const model::PluginLibrary> library() const noexcept { return library_; }
  /// Registers the manual-section states of every behavior in `registry` (origin: this file), so
  /// that the editor lists them like library states. Returns the names it could not register (taken).
  std::vector<std::string> register_states(StateRegistry& registry) const;

private:
  std::shared_ptr<const model::PluginLibrary> library_;  ///< first: released last
  std::filesystem::path file_;
  std::vector<CompiledBehavior> behaviors_;
};

/// The environment variable that lists behavior plugin directories (or files), separated by ':'.
inline constexpr const char* behavior_path_variable = "TANDEM_BEHAVIOR_PATH";

/// `option_paths` first, then the entries of TANDEM_BEHAVIOR_PATH when `use_environment`.
[[nodiscard]] std::vector<std::filesystem::path> behavior_search_path(
    const std::vector<std::filesystem::path>& option_paths, bool use_environment = true);

struct LoadedBehaviorPlugin {
  std::filesystem::path file;
  std::vector<std::string> behaviors;
  std::vector<std::string> states;  ///< of the manual sections, sorted
};

/// What a load did, like model::PluginReport for state plugins.
struct BehaviorReport {
  std::vector<LoadedBehaviorPlugin> loaded;
  std::vector<model::FailedPlugin> failed;
  /// Search path entries that do not exist or hold no plugin, behavior names loaded twice.
  std::vector<std::string> warnings;

  [[nodiscard]] bool ok() const noexcept { return failed.empty(); }
  [[nodiscard]] std::string summary(bool verbose = false) const;
  [[nodiscard]] Value to_json() const;
};

/// The compiled behaviors the robot has, by name: what the engine starts "by name like documents".
class CompiledLibrary {
public:
  /// Opens every behavior plugin on `search_path`: each entry that is a file, and each file ending
  /// in model::plugin_suffix() in an entry that is a directory (not recursively, in name order). A
  /// plugin that fails is reported and skipped; a behavior name already taken is a warning, and the
  /// first one stays.
  BehaviorReport load(const std::vector<std::filesystem::path>& search_path);
  /// Adds the behaviors of `plugin`; with `replace`, one that has the name of a known behavior
  /// takes its place (a recompiled version). Returns the names not added.
  std::vector<std::string> add(const std::shared_ptr<const BehaviorPlugin>& plugin, bool replace = false);

  [[nodiscard]] std::shared_ptr<const CompiledBehavior> find(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] std::size_t size() const noexcept { return behaviors_.size(); }
  /// The embedded documents by behavior name: a resolver for the checker and for documents that
  /// embed a compiled behavior (which then runs from its model).
  [[nodiscard]] model::BehaviorResolver documents() const;
  /// Registers the manual-section states of every plugin in `registry` (see BehaviorPlugin).
  std::vector<std::string> register_states(StateRegistry& registry) const;

private:
  std::vector<std::shared_ptr<const CompiledBehavior>> behaviors_;  ///< sorted by name
};

/// One entry of the listing a station shows next to its documents.
struct CompiledBehaviorInfo {
  std::string name;
  std::string hash;
  std::filesystem::path file;
  std::shared_ptr<const model::Document> document;  ///< the embedded model, parsed
};

/// Every compiled behavior found on `search_path` (see CompiledLibrary::load), sorted by name. The
/// plugins are unloaded again before this returns; failures go to `report` when given.
[[nodiscard]] std::vector<CompiledBehaviorInfo> list_compiled_behaviors(
    const std::vector<std::filesystem::path>& search_path, BehaviorReport* report = nullptr);

struct PrepareOptions {
  /// Parameter values, input keys, autonomy and breakpoints, as for documents.
  model::BuildOptions build{};
  /// Compiled behaviors it may embed, besides those of its own plugin (which come first).
  std::shared_ptr<const CompiledLibrary> compiled{};
  /// Documents of embedded behaviors that are not compiled.
  model::BehaviorResolver documents{};
  /// Check the model against the state library before building, as the onboard does for documents.
  bool check = true;
  /// Called with the built tree before it becomes the behavior (which binds its userdata and
  /// assigns its paths), so that states can still be replaced: a behavior test's substitutes. What
  /// it throws is reported like a failed build.
  std::function<void(Container& root)> built{};
};

/// The runnable behavior: its model checked (errors only) against `library` plus its own states,
/// then its compiled code run. Throws LogicError saying why not.
[[nodiscard]] std::unique_ptr<Behavior> build_behavior(const CompiledBehavior& behavior, const StateRegistry& library,
                                                       const PrepareOptions& options = {});

/// Starts or switches to a compiled behavior on the executive, exactly as a document: built on the
/// worker thread, with the name and the id of its model.
[[nodiscard]] engine::Preparation prepare(std::shared_ptr<const CompiledBehavior> behavior,
                                          std::shared_ptr<const StateRegistry> library, PrepareOptions options = {});

/// The compiled behavior `name` of `compiled`; throws LogicError listing the known ones when there
/// is none.
[[nodiscard]] engine::Preparation prepare(const std::shared_ptr<const CompiledLibrary>& compiled, std::string_view name,
                                          std::shared_ptr<const StateRegistry> library, PrepareOptions options = {});

}  // namespace tandem::codegen
