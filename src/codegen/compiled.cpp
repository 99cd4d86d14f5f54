// Behavior plugins on the engine's side: loading (a fresh image per open, the entry point checked
// like a state plugin's), the embedded models verified against their hashes, the manual-section
// states made to own their library, and building, checking and preparing compiled behaviors.

#include "tandem/codegen/compiled.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <set>
#include <system_error>

#include "tandem/core/error.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/diagnostic.hpp"
#include "tandem/model/json.hpp"
#include "tandem/model/yaml.hpp"

namespace tandem::codegen {

namespace fs = std::filesystem;
using model::PluginLibrary;

namespace {

// ---- the manual sections' states own their library ----

/// A State object created by a plugin's code, with the plugin's library: the library stays loaded
/// as long as the object lives, wherever it runs (after a switch, in the next version's tree).
/// Declared here, so that its own code is the engine's, not the plugin's.
class LibraryBound final : public State {
public:
  LibraryBound(std::shared_ptr<const PluginLibrary> library, std::unique_ptr<State> state) noexcept
      : library_(std::move(library)), state_(std::move(state)) {}
  LibraryBound(const LibraryBound&) = delete;
  LibraryBound& operator=(const LibraryBound&) = delete;
  ~LibraryBound() override = default;

  void on_start(Context& ctx) override { state_->on_start(ctx); }
  void on_enter(Context& ctx) override { state_->on_enter(ctx); }
  Outcome execute(Context& ctx) override { return state_->execute(ctx); }
  void on_exit(Context& ctx) override { state_->on_exit(ctx); }
  void on_stop(Context& ctx) override { state_->on_stop(ctx); }
  void on_pause(Context& ctx) override { state_->on_pause(ctx); }
  void on_resume(Context& ctx) override { state_->on_resume(ctx); }

private:
  std::shared_ptr<const PluginLibrary> library_;  ///< first: released after the state
  std::unique_ptr<State> state_;
};

struct Factory {
  std::shared_ptr<const PluginLibrary> library;  ///< first: released after the plugin's function
  std::function<std::unique_ptr<State>(const Parameters&)> create;
};

struct OwnedImplementation {
  std::shared_ptr<const PluginLibrary> library;  ///< first: released after the implementation
  Implementation implementation;
};

std::shared_ptr<const Implementation> owned(const std::shared_ptr<const PluginLibrary>& library,
                                            const Implementation& implementation, const std::string& origin) {
  auto factory = std::make_shared<const Factory>(Factory{library, implementation.create});
  auto o = std::make_shared<OwnedImplementation>(OwnedImplementation{library, implementation});
  o->implementation.origin = origin;
  o->implementation.create = [factory](const Parameters& p) -> std::unique_ptr<State> {
    auto state = factory->create(p);
    if (!state) return nullptr;
    return std::make_unique<LibraryBound>(factory->library, std::move(state));
  };
  return {o, &o->implementation};
}

// ---- loading ----

std::string layout_difference(const BehaviorLayout& theirs, const BehaviorLayout& ours) {
  std::string out;
  const auto compare = [&](const char* what, std::uint32_t a, std::uint32_t b) {
    if (a != b)
      out += (out.empty() ? "" : ", ") + std::string(what) + " " + std::to_string(a) + " here " + std::to_string(b);
  };
  compare("sizeof(StateRegistry)", theirs.states.registry, ours.states.registry);
  compare("sizeof(Implementation)", theirs.states.implementation, ours.states.implementation);
  compare("sizeof(StateSpec)", theirs.states.spec, ours.states.spec);
  compare("sizeof(Value)", theirs.states.value, ours.states.value);
  compare("sizeof(std::string)", theirs.states.string, ours.states.string);
  compare("nlohmann_json version", theirs.states.json_version, ours.states.json_version);
  compare("libstdc++ string ABI", theirs.states.cxx11_string, ours.states.cxx11_string);
  compare("_GLIBCXX_DEBUG", theirs.states.debug_library, ours.states.debug_library);
  compare("sizeof(Behavior)", theirs.behavior, ours.behavior);
  compare("sizeof(Leaf)", theirs.leaf, ours.leaf);
  compare("sizeof(StateMachine)", theirs.state_machine, ours.state_machine);
  compare("sizeof(Priority)", theirs.priority, ours.priority);
  compare("sizeof(Concurrency)", theirs.concurrency, ours.concurrency);
  compare("sizeof(Userdata)", theirs.userdata, ours.userdata);
  compare("sizeof(Parameters)", theirs.parameters, ours.parameters);
  compare("sizeof(Options)", theirs.options, ours.options);
  compare("sizeof(codegen::Build)", theirs.build, ours.build);
  return out;
}

void replace_all(std::string& text, const std::string& from, const std::string& to) {
  if (from.empty()) return;
  for (std::size_t at = text.find(from); at != std::string::npos; at = text.find(from, at + to.size())) {
    text.replace(at, from.size(), to);
  }
}

/// Opens a fresh image of `file`: a copy of it, beside it, that is removed again once loaded. The
/// dynamic loader hands out an image it already has for a path it knows, so without the copy a
/// plugin rebuilt at the same path would give the old version while the old one still runs.
std::shared_ptr<const PluginLibrary> open_fresh(const fs::path& file) {
  static std::atomic<unsigned> counter{0};
  const fs::path copy = file.parent_path() / ("." + file.filename().string() + ".tandem-" + std::to_string(::getpid()) +
                                              "-" + std::to_string(counter++));
  std::error_code ec;
  if (!fs::copy_file(file, copy, fs::copy_options::overwrite_existing, ec)) {
    return PluginLibrary::open(file);  // a directory we may not write to: the file itself
  }
  try {
    auto library = PluginLibrary::open(copy);
    fs::remove(copy, ec);
    return library;
  } catch (LogicError& e) {
    fs::remove(copy, ec);
    std::string message = e.what();
    replace_all(message, copy.string(), file.string());
    throw LogicError(message);
  }
}

std::string first_errors(const std::vector<model::Diagnostic>& diagnostics) {
  std::string out;
  std::size_t n = 0;
  for (const auto& d : diagnostics) {
    if (d.severity != Severity::error) continue;
    if (n++ == 3) {
      out += "; ...";
      break;
    }
    out += (out.empty() ? "" : "; ") + model::format(d);
  }
  return out;
}

}  // namespace

// ---- CompiledBehavior ----

StateRegistry CompiledBehavior::states_with(const StateRegistry& library) const {
  StateRegistry out;
  for (const auto& name : states_.names()) out.add(states_.find(name));
  for (const auto& name : library.names()) {
    if (!out.find(name)) out.add(library.find(name));
  }
  return out;
}

// ---- BehaviorPlugin ----

BehaviorPlugin::~BehaviorPlugin() = default;

std::shared_ptr<const BehaviorPlugin> BehaviorPlugin::open(const fs::path& file) {
  const std::string where = file.string();
  if (!fs::exists(file)) {
    throw LogicError(where + ": no such file: check the behavior search path (--behavior-path, " +
                     behavior_path_variable + ")");
  }
  auto plugin = std::make_shared<BehaviorPlugin>(Key{});
  plugin->file_ = file;
  plugin->library_ = open_fresh(file);

  const auto entry_point = reinterpret_cast<BehaviorEntryPoint>(plugin->library_->symbol(behavior_entry_symbol));
  if (!entry_point) {
    if (plugin->library_->symbol(plugin_entry_symbol)) {
      throw LogicError(where + ": is a state plugin, not a behavior plugin: put it on the plugin search path (" +
                       model::plugin_path_variable + ", --plugin-path) instead");
    }
    throw LogicError(where + ": is not a behavior plugin: it has no entry point '" + behavior_entry_symbol +
                     "'. Build the sources tandem codegen generates with tandem_add_behavior(), which adds it");
  }
  const BehaviorPluginEntry* entry = entry_point();
  if (!entry) throw LogicError(where + ": its entry point returned nothing: rebuild it with tandem_add_behavior()");
  if (entry->abi_version != behavior_abi_version) {
    throw LogicError(where + ": was built for behavior plugin ABI version " + std::to_string(entry->abi_version) +
                     ", but this engine uses version " + std::to_string(behavior_abi_version) +
                     ": rebuild it against this version of Tandem");
  }
  if (!(entry->layout == BehaviorLayout::current())) {
    throw LogicError(where + ": was built with another compiler setup or Tandem version (there " +
                     layout_difference(entry->layout, BehaviorLayout::current()) +
                     "): rebuild it against this Tandem, with the same compiler and standard library");
  }
  if (entry->count == 0 || !entry->behaviors) {
    throw LogicError(where +
                     ": holds no compiled behavior: give tandem_add_behavior() the sources tandem codegen "
                     "generated");
  }

  std::set<std::string> names;
  for (std::size_t i = 0; i < entry->count; ++i) {
    const CompiledBehaviorEntry& b = entry->behaviors[i];
    if (!b.name || !b.document || !b.hash || !b.build || !b.register_states) {
      throw LogicError(where + ": compiled behavior " + std::to_string(i + 1) +
                       " is incomplete: regenerate its source with tandem codegen");
    }
    const std::string name = b.name;
    const std::string about = where + ": the model embedded for behavior '" + name + "'";
    if (!names.insert(name).second) {
      throw LogicError(where + ": holds behavior '" + name + "' twice: give tandem_add_behavior() each source once");
    }
    std::string text = b.document;
    if (!text.empty() && text.front() == '\n') text.erase(0, 1);
    model::ParseResult parsed = model::parse_document(text, where + " (model of '" + name + "')");
    if (!parsed.ok()) {
      throw LogicError(about + " does not read (" + model::format(parsed.diagnostics.front()) +
                       "): regenerate its source with tandem codegen");
    }
    if (parsed.document.name != name) {
      throw LogicError(about + " is called '" + parsed.document.name + "': regenerate its source with tandem codegen");
    }
    const std::string hash = model::document_hash(parsed.document);
    if (hash != b.hash) {
      throw LogicError(about + " is not the one its code was generated from (version " + hash + ", the code's " +
                       b.hash + "): it was edited in the source. Change the model and regenerate instead");
    }
    StateRegistry own;
    std::string error;
    if (!b.register_states(own, error)) {
      throw LogicError(where + ": registering the states of behavior '" + name + "' failed: " + error +
                       ". Fix the state declaration in its manual sections and rebuild");
    }
    CompiledBehavior c;
    c.plugin_ = plugin.get();
    c.document_ = std::make_shared<const model::Document>(std::move(parsed.document));
    c.text_ = std::move(text);
    c.hash_ = hash;
    c.id_ = model::behavior_id_of(hash);
    c.build_ = b.build;
    for (const auto& state : own.names()) {
      const auto impl = own.find(state);
      if (!impl->create) throw LogicError(where + ": state '" + state + "' has no factory: it cannot be created");
      c.states_.add(owned(plugin->library_, *impl, where));
    }
    plugin->behaviors_.push_back(std::move(c));
  }
  return plugin;
}

std::vector<std::shared_ptr<const CompiledBehavior>> BehaviorPlugin::behaviors() const {
  std::vector<std::shared_ptr<const CompiledBehavior>> out;
  const auto self = shared_from_this();
  for (const auto& b : behaviors_) out.emplace_back(self, &b);
  return out;
}

std::shared_ptr<const CompiledBehavior> BehaviorPlugin::find(std::string_view name) const {
  for (const auto& b : behaviors_) {
    if (b.name() == name) return {shared_from_this(), &b};
  }
  return nullptr;
}

std::vector<std::string> BehaviorPlugin::names() const {
  std::vector<std::string> out;
  for (const auto& b : behaviors_) out.push_back(b.name());
  return out;
}

std::vector<std::string> BehaviorPlugin::register_states(StateRegistry& registry) const {
  std::vector<std::string> refused;
  for (const auto& b : behaviors_) {
    for (const auto& name : b.own_states().names()) {
      const auto impl = b.own_states().find(name);
      const auto existing = registry.find(name);
      if (existing == impl) continue;
      if (existing) {
        refused.push_back(name);
        continue;
      }
      registry.add(impl);
    }
  }
  return refused;
}

// ---- search path, report, library ----

std::vector<fs::path> behavior_search_path(const std::vector<fs::path>& option_paths, bool use_environment) {
  std::vector<fs::path> out = option_paths;
  if (use_environment) {
    if (const char* env = std::getenv(behavior_path_variable)) {  // NOLINT(concurrency-mt-unsafe): read at start
      for (auto& p : model::split_search_path(env)) out.push_back(std::move(p));
    }
  }
  return out;
}

std::string BehaviorReport::summary(bool verbose) const {
  std::string out;
  if (verbose) {
    for (const auto& p : loaded) {
      std::string names;
      for (const auto& b : p.behaviors) names += (names.empty() ? "" : ", ") + b;
      out += p.file.string() + ": loaded " + std::to_string(p.behaviors.size()) + " compiled behavior(s): " + names;
      if (!p.states.empty()) out += " and " + std::to_string(p.states.size()) + " state(s) of its own";
      out += "\n";
    }
  }
  for (const auto& f : failed) out += "error: " + f.error + "\n";
  for (const auto& w : warnings) out += "warning: " + w + "\n";
  return out;
}

Value BehaviorReport::to_json() const {
  Value out = {{"loaded", Value::array()}, {"failed", Value::array()}, {"warnings", warnings}};
  for (const auto& p : loaded) {
    out["loaded"].push_back({{"file", p.file.string()}, {"behaviors", p.behaviors}, {"states", p.states}});
  }
  for (const auto& f : failed) out["failed"].push_back({{"file", f.file.string()}, {"error", f.error}});
  return out;
}

BehaviorReport CompiledLibrary::load(const std::vector<fs::path>& search_path) {
  BehaviorReport report;
  std::set<fs::path> seen;
  const auto load_file = [&](const fs::path& file) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(file, ec);
    if (!seen.insert(ec ? file : canonical).second) return;
    try {
      const auto plugin = BehaviorPlugin::open(file);
      LoadedBehaviorPlugin loaded{file, plugin->names(), {}};
      for (const auto& b : plugin->behaviors()) {
        for (const auto& s : b->own_states().names()) loaded.states.push_back(s);
      }
      std::sort(loaded.states.begin(), loaded.states.end());
      for (const auto& name : add(plugin)) {
        report.warnings.push_back(file.string() + ": behavior '" + name + "' is loaded already from " +
                                  find(name)->plugin().file().string() + ": that one stays");
      }
      report.loaded.push_back(std::move(loaded));
    } catch (const std::exception& e) {
      report.failed.push_back({file, e.what()});
    }
  };
  for (const auto& entry : search_path) {
    std::error_code ec;
    const auto status = fs::status(entry, ec);
    if (ec || !fs::exists(status)) {
      report.warnings.push_back(entry.string() + ": behavior search path entry does not exist");
      continue;
    }
    if (!fs::is_directory(status)) {
      load_file(entry);
      continue;
    }
    std::vector<fs::path> files;
    for (fs::directory_iterator it(entry, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
         it.increment(ec)) {
      std::error_code item_ec;
      if (it->path().extension() == model::plugin_suffix() && it->is_regular_file(item_ec)) files.push_back(it->path());
    }
    if (ec) {
      report.warnings.push_back(entry.string() + ": cannot list the directory: " + ec.message());
      continue;
    }
    if (files.empty()) {
      report.warnings.push_back(entry.string() + ": holds no behavior plugin (no file ending in " +
                                std::string(model::plugin_suffix()) + ")");
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) load_file(f);
  }
  return report;
}

std::vector<std::string> CompiledLibrary::add(const std::shared_ptr<const BehaviorPlugin>& plugin, bool replace) {
  std::vector<std::string> refused;
  for (auto& b : plugin->behaviors()) {
    const auto at = std::lower_bound(behaviors_.begin(), behaviors_.end(), b->name(),
                                     [](const auto& x, const std::string& name) { return x->name() < name; });
    if (at != behaviors_.end() && (*at)->name() == b->name()) {
      if (replace) {
        *at = std::move(b);
      } else {
        refused.push_back(b->name());
      }
      continue;
    }
    behaviors_.insert(at, std::move(b));
  }
  return refused;
}

std::shared_ptr<const CompiledBehavior> CompiledLibrary::find(std::string_view name) const {
  const auto at = std::lower_bound(behaviors_.begin(), behaviors_.end(), name,
                                   [](const auto& x, std::string_view n) { return x->name() < n; });
  return at != behaviors_.end() && (*at)->name() == name ? *at : nullptr;
}

std::vector<std::string> CompiledLibrary::names() const {
  std::vector<std::string> out;
  for (const auto& b : behaviors_) out.push_back(b->name());
  return out;
}

model::BehaviorResolver CompiledLibrary::documents() const {
  auto behaviors = behaviors_;  // a snapshot: the resolver may outlive later additions
  return [behaviors = std::move(behaviors)](std::string_view name) -> std::shared_ptr<const model::Document> {
    for (const auto& b : behaviors) {
      if (b->name() == name) return b->document_ptr();
    }
    return nullptr;
  };
}

std::vector<std::string> CompiledLibrary::register_states(StateRegistry& registry) const {
  std::vector<std::string> refused;
  std::set<const BehaviorPlugin*> done;
  for (const auto& b : behaviors_) {
    if (!done.insert(&b->plugin()).second) continue;
    for (auto& name : b->plugin().register_states(registry)) refused.push_back(std::move(name));
  }
  return refused;
}

std::vector<CompiledBehaviorInfo> list_compiled_behaviors(const std::vector<fs::path>& search_path,
                                                          BehaviorReport* report) {
  std::vector<CompiledBehaviorInfo> out;
  {
    CompiledLibrary library;
    BehaviorReport r = library.load(search_path);
    for (const auto& name : library.names()) {
      const auto b = library.find(name);
      out.push_back({b->name(), b->hash(), b->plugin().file(), b->document_ptr()});
    }
    if (report) *report = std::move(r);
  }
  return out;
}

// ---- building ----

/// One build of a compiled behavior and of everything it embeds: finds embedded behaviors, keeps
/// every library the tree's code comes from, refuses a behavior that embeds itself.
class Session {
public:
  Session(const StateRegistry& library, const PrepareOptions& options) : library_(library), options_(options) {}

  std::unique_ptr<Container> compiled(const CompiledBehavior& b, const Values& given) {
    if (std::find(stack_.begin(), stack_.end(), b.name()) != stack_.end()) {
      throw LogicError("behavior '" + b.name() + "' embeds itself: a behavior cannot contain itself");
    }
    stack_.push_back(b.name());
    const Values parameters = model::resolve_behavior_parameters(b.document(), given);
    const StateRegistry states = b.states_with(library_);
    libraries_.push_back(b.plugin().library().lock());
    const Build build(states, parameters,
                      [this, &b](std::string_view name, const Parameters& g) { return embed(b, name, g); });
    std::unique_ptr<Container> root;
    std::string error;
    if (!b.build_(build, root, error)) throw LogicError(error);
    if (!root) throw LogicError("its build function returned no container: regenerate its source");
    stack_.pop_back();
    return root;
  }

  /// The libraries of the tree, for BehaviorOptions::owner.
  [[nodiscard]] std::shared_ptr<const void> owner() const {
    return std::make_shared<const std::vector<std::shared_ptr<const PluginLibrary>>>(libraries_);
  }

  /// Embedded documents for `from`: its plugin's behaviors, then the compiled library, then documents.
  [[nodiscard]] static model::BehaviorResolver resolver_for(const CompiledBehavior& from, const PrepareOptions& o) {
    const auto plugin = from.plugin().shared_from_this();
    return [plugin, compiled = o.compiled,
            documents = o.documents](std::string_view name) -> std::shared_ptr<const model::Document> {
      if (auto b = plugin->find(name)) return b->document_ptr();
      if (compiled) {
        if (auto b = compiled->find(name)) return b->document_ptr();
      }
      return documents ? documents(name) : nullptr;
    };
  }

private:
  std::unique_ptr<Container> embed(const CompiledBehavior& from, std::string_view name, const Parameters& given) {
    std::shared_ptr<const CompiledBehavior> c = from.plugin().find(name);
    if (!c && options_.compiled) c = options_.compiled->find(name);
    if (c) return compiled(*c, given.items());
    if (const auto document = options_.documents ? options_.documents(name) : nullptr) {
      return model::build_container(*document, library_, resolver_for(from, options_), given.items());
    }
    throw LogicError("embeds behavior '" + std::string(name) +
                     "', which is neither compiled (in its plugin or the compiled library) nor among the documents");
  }

  const StateRegistry& library_;
  const PrepareOptions& options_;
  std::vector<std::string> stack_;
  std::vector<std::shared_ptr<const PluginLibrary>> libraries_;
};

std::unique_ptr<Behavior> build_behavior(const CompiledBehavior& behavior, const StateRegistry& library,
                                         const PrepareOptions& options) {
  const std::string who = "compiled behavior '" + behavior.name() + "' (" + behavior.plugin().file().string() + ")";
  if (options.check) {
    // The states of other compiled behaviors it may embed count too, after its own.
    StateRegistry states = behavior.states_with(library);
    const auto add_states_of = [&](const CompiledBehavior& other) {
      for (const auto& name : other.own_states().names()) {
        if (!states.find(name)) states.add(other.own_states().find(name));
      }
    };
    for (const auto& other : behavior.plugin().behaviors()) add_states_of(*other);
    if (options.compiled) {
      for (const auto& name : options.compiled->names()) add_states_of(*options.compiled->find(name));
    }
    const auto diagnostics = model::check(behavior.document(), states, Session::resolver_for(behavior, options),
                                          {.embedded = true, .warnings = false});
    if (model::has_errors(diagnostics)) {
      throw LogicError(who + " fails the consistency check: " + first_errors(diagnostics));
    }
  }
  try {
    Session session(library, options);
    auto root = session.compiled(behavior, options.build.parameters);
    if (options.built) options.built(*root);
    BehaviorOptions bo;
    bo.name = behavior.name();
    bo.autonomy = options.build.autonomy;
    bo.inputs = options.build.inputs;
    bo.breakpoints = options.build.breakpoints;
    bo.owner = session.owner();
    return std::make_unique<Behavior>(std::move(root), std::move(bo));
  } catch (const std::exception& e) {
    throw LogicError(who + ": " + e.what());
  }
}

engine::Preparation prepare(std::shared_ptr<const CompiledBehavior> behavior,
                            std::shared_ptr<const StateRegistry> library, PrepareOptions options) {
  if (!behavior) throw LogicError("prepare: no compiled behavior given");
  if (!library) throw LogicError("prepare: no state library given");
  return [behavior = std::move(behavior), library = std::move(library), options = std::move(options)]() {
    auto built = build_behavior(*behavior, *library, options);
    return engine::Prepared{std::move(built), behavior->name(), behavior->id()};
  };
}

engine::Preparation prepare(const std::shared_ptr<const CompiledLibrary>& compiled, std::string_view name,
                            std::shared_ptr<const StateRegistry> library, PrepareOptions options) {
  auto behavior = compiled ? compiled->find(name) : nullptr;
  if (!behavior) {
    std::string known;
    if (compiled) {
      for (const auto& n : compiled->names()) known += (known.empty() ? "" : ", ") + n;
    }
    throw LogicError("there is no compiled behavior '" + std::string(name) + "'" +
                     (known.empty() ? ": no behavior plugin is loaded" : " (compiled: " + known + ")"));
  }
  if (!options.compiled) options.compiled = compiled;
  return prepare(std::move(behavior), std::move(library), std::move(options));
}

}  // namespace tandem::codegen
