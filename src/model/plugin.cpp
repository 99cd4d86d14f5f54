#include "tandem/model/plugin.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <set>
#include <system_error>

#include "tandem/core/error.hpp"
#include "tandem/core/spec.hpp"

namespace tandem::model {

namespace fs = std::filesystem;

// ---- PluginLibrary ----

void PluginLibrary::Close::operator()(void* handle) const noexcept {
  if (handle) dlclose(handle);
}

std::shared_ptr<PluginLibrary> PluginLibrary::open(const fs::path& file) {
  dlerror();  // clear a stale message
  void* handle = dlopen(file.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (!handle) {
    const char* why = dlerror();
    throw LogicError(file.string() + ": cannot be loaded: " + (why ? why : "unknown reason") +
                     ". Check that it was built for this machine and that the libraries it needs are installed "
                     "(ldd " +
                     file.string() + ")");
  }
  return std::make_shared<PluginLibrary>(Key{}, file, handle);
}

PluginLibrary::~PluginLibrary() = default;

void* PluginLibrary::symbol(const char* name) const noexcept {
  return handle_ ? dlsym(handle_.get(), name) : nullptr;
}

// ---- search path ----

std::vector<fs::path> split_search_path(std::string_view text) {
  std::vector<fs::path> out;
  std::size_t start = 0;
  while (start <= text.size()) {
    const std::size_t end = std::min(text.find(':', start), text.size());
    if (end > start) out.emplace_back(std::string(text.substr(start, end - start)));
    start = end + 1;
  }
  return out;
}

std::vector<fs::path> plugin_search_path(const std::vector<fs::path>& option_paths, bool use_environment) {
  std::vector<fs::path> out = option_paths;
  if (use_environment) {
    if (const char* env = std::getenv(plugin_path_variable)) {  // NOLINT(concurrency-mt-unsafe): read once at start
      for (auto& p : split_search_path(env)) out.push_back(std::move(p));
    }
  }
  return out;
}

std::string_view plugin_suffix() noexcept {
#if defined(__APPLE__)
  return ".dylib";
#else
  return ".so";
#endif
}

// ---- report ----

std::size_t PluginReport::state_count() const noexcept {
  std::size_t n = 0;
  for (const auto& p : loaded) n += p.states.size();
  return n;
}

std::string PluginReport::summary(bool verbose) const {
  std::string out;
  if (verbose) {
    for (const auto& p : loaded) {
      std::string names;
      for (const auto& s : p.states) names += (names.empty() ? "" : ", ") + s;
      out += p.file.string() + ": loaded " + std::to_string(p.states.size()) + " state(s): " + names + "\n";
    }
  }
  for (const auto& f : failed) out += "error: " + f.error + "\n";
  for (const auto& w : warnings) out += "warning: " + w + "\n";
  return out;
}

Value PluginReport::to_json() const {
  Value out = {{"loaded", Value::array()}, {"failed", Value::array()}, {"warnings", warnings}};
  for (const auto& p : loaded) out["loaded"].push_back({{"file", p.file.string()}, {"states", p.states}});
  for (const auto& f : failed) out["failed"].push_back({{"file", f.file.string()}, {"error", f.error}});
  return out;
}

void PluginReport::merge(PluginReport other) {
  for (auto& p : other.loaded) loaded.push_back(std::move(p));
  for (auto& f : other.failed) failed.push_back(std::move(f));
  for (auto& w : other.warnings) warnings.push_back(std::move(w));
}

// ---- loading ----

namespace {

/// An implementation registered from a plugin: a copy whose control block also owns the library,
/// declared first so that it is released last, after the implementation's plugin code is gone.
struct FromPlugin {
  std::shared_ptr<PluginLibrary> library;
  Implementation implementation;
};

std::string layout_difference(const PluginLayout& theirs, const PluginLayout& ours) {
  std::string out;
  const auto compare = [&](const char* what, std::uint32_t a, std::uint32_t b) {
    if (a != b) {
      out += (out.empty() ? "" : ", ") + std::string(what) + " " + std::to_string(a) + " here " + std::to_string(b);
    }
  };
  compare("sizeof(StateRegistry)", theirs.registry, ours.registry);
  compare("sizeof(Implementation)", theirs.implementation, ours.implementation);
  compare("sizeof(StateSpec)", theirs.spec, ours.spec);
  compare("sizeof(Value)", theirs.value, ours.value);
  compare("sizeof(std::string)", theirs.string, ours.string);
  compare("nlohmann_json version", theirs.json_version, ours.json_version);
  compare("libstdc++ string ABI", theirs.cxx11_string, ours.cxx11_string);
  compare("_GLIBCXX_DEBUG", theirs.debug_library, ours.debug_library);
  return out;
}

/// Loads `file` or throws LogicError with the reason and what to do; registers nothing on failure.
std::vector<std::string> load_one(StateRegistry& registry, const fs::path& file) {
  const std::string where = file.string();
  const auto library = PluginLibrary::open(file);

  const auto entry_point = reinterpret_cast<PluginEntryPoint>(library->symbol(plugin_entry_symbol));
  if (!entry_point) {
    throw LogicError(where + ": is not a Tandem plugin: it has no entry point '" + plugin_entry_symbol +
                     "'. Declare its states with TANDEM_PLUGIN(register_function); in one of its sources "
                     "(#include <tandem/model/plugin.hpp>)");
  }
  const PluginEntry* entry = entry_point();
  if (!entry) throw LogicError(where + ": its entry point returned nothing: rebuild it with TANDEM_PLUGIN(...)");
  if (entry->abi_version != plugin_abi_version) {
    throw LogicError(where + ": was built for plugin ABI version " + std::to_string(entry->abi_version) +
                     ", but this engine uses version " + std::to_string(plugin_abi_version) +
                     ": rebuild the plugin against this version of Tandem");
  }
  if (!(entry->layout == PluginLayout::current())) {
    throw LogicError(where + ": was built with another compiler setup or Tandem version (there " +
                     layout_difference(entry->layout, PluginLayout::current()) +
                     "): rebuild it against this Tandem, with the same compiler and standard library");
  }
  if (!entry->register_states) throw LogicError(where + ": its entry point has no register function");

  // The plugin registers into a registry of its own first: nothing reaches `registry` unless all of
  // its states are sound and new.
  StateRegistry own;
  std::string error;
  if (!entry->register_states(own, error)) {
    throw LogicError(where + ": its register function failed: " + error +
                     ". Fix the state declaration it names and rebuild the plugin");
  }
  if (own.size() == 0) {
    throw LogicError(where + ": registers no state: call registry.add<YourState>(\"Name\") in its register function");
  }
  std::vector<std::shared_ptr<const Implementation>> accepted;
  for (const auto& name : own.names()) {
    const auto impl = own.find(name);
    try {
      validate_spec(name, impl->spec);
    } catch (const LogicError& e) {
      throw LogicError(where + ": " + e.what() + ". Fix the declaration and rebuild the plugin");
    }
    if (!impl->create) throw LogicError(where + ": state '" + name + "' has no factory: it cannot be created");
    if (const auto existing = registry.find(name)) {
      throw LogicError(where + ": declares state '" + name + "', which is already registered from " + existing->origin +
                       ": rename the state in one of them, or do not load both");
    }
    auto owned = std::make_shared<FromPlugin>(FromPlugin{library, *impl});
    owned->implementation.origin = where;
    accepted.emplace_back(owned, &owned->implementation);
  }
  std::vector<std::string> names;
  for (auto& impl : accepted) {
    names.push_back(impl->name);
    registry.add(std::move(impl));
  }
  return names;
}

}  // namespace

PluginReport load_plugin(StateRegistry& registry, const fs::path& file) {
  PluginReport report;
  try {
    if (!fs::exists(file)) {
      throw LogicError(file.string() + ": no such file: check the plugin search path (--plugin-path, " +
                       plugin_path_variable + ")");
    }
    report.loaded.push_back({file, load_one(registry, file)});
  } catch (const LogicError& e) {
    report.failed.push_back({file, e.what()});
  } catch (const std::exception& e) {
    report.failed.push_back({file, file.string() + ": " + e.what()});
  }
  return report;
}

PluginReport load_plugins(StateRegistry& registry, const std::vector<fs::path>& search_path) {
  PluginReport report;
  std::set<fs::path> seen;
  const auto load = [&](const fs::path& file) {
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(file, ec);
    if (!seen.insert(ec ? file : canonical).second) return;
    report.merge(load_plugin(registry, file));
  };
  for (const auto& entry : search_path) {
    std::error_code ec;
    const auto status = fs::status(entry, ec);
    if (ec || !fs::exists(status)) {
      report.warnings.push_back(entry.string() + ": plugin search path entry does not exist");
      continue;
    }
    if (!fs::is_directory(status)) {
      load(entry);
      continue;
    }
    std::vector<fs::path> files;
    for (fs::directory_iterator it(entry, fs::directory_options::skip_permission_denied, ec), end; !ec && it != end;
         it.increment(ec)) {
      std::error_code item_ec;
      if (it->path().extension() == plugin_suffix() && it->is_regular_file(item_ec)) files.push_back(it->path());
    }
    if (ec) {
      report.warnings.push_back(entry.string() + ": cannot list the directory: " + ec.message());
      continue;
    }
    if (files.empty()) {
      report.warnings.push_back(entry.string() + ": holds no plugin (no file ending in " +
                                std::string(plugin_suffix()) + ")");
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) load(f);
  }
  return report;
}

}  // namespace tandem::model
