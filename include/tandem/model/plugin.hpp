#pragma once
// State plugins: shared libraries that add state implementations to the state library.
//
// Writing one (a plugin links Tandem::core only; see docs/plugins.md and examples/plugin/):
//
//   #include <tandem/core.hpp>
//   #include <tandem/model/plugin.hpp>
//
//   class Beep final : public tandem::State { ... static tandem::StateSpec spec(); ... };
//
//   void register_states(tandem::StateRegistry& registry) { registry.add<Beep>("Beep"); }
//   TANDEM_PLUGIN(register_states);
//
// Loading them: load_plugins() opens every plugin on a search path (the directories given by an
// option, then those of TANDEM_PLUGIN_PATH) and registers its states with origin = the plugin's
// file. A plugin that cannot be loaded, is not a Tandem plugin, was built against another Tandem,
// throws, or declares a state that is nonsense or already registered, registers nothing and is
// reported with what to do; the others load regardless.
//
// Lifetime: each registered implementation owns its plugin's library, so the library stays loaded
// while any implementation from it is alive (the registry, a behavior's states), and is unloaded
// after the last one goes. A State object a plugin created must not outlive its Implementation.

#include <cstdint>
#include <exception>
#include <filesystem>
#include <memory>
#include <string>
#include <string_view>
#include <vector>

#include "tandem/core/registry.hpp"
#include "tandem/core/value.hpp"

#if defined(_WIN32)
#define TANDEM_PLUGIN_EXPORT __declspec(dllexport)
#else
#define TANDEM_PLUGIN_EXPORT __attribute__((visibility("default")))
#endif

namespace tandem {

/// The version of the contract between the engine and its plugins. It changes whenever that
/// contract changes; a plugin built for another version is refused.
inline constexpr std::uint32_t plugin_abi_version = 1;

/// What both sides must agree on for a plugin's C++ code to work on the engine's registry: the
/// sizes of the types that cross, and the standard library and JSON library they were built with.
struct PluginLayout {
  std::uint32_t registry = 0;
  std::uint32_t implementation = 0;
  std::uint32_t spec = 0;
  std::uint32_t value = 0;
  std::uint32_t string = 0;
  std::uint32_t json_version = 0;   ///< nlohmann_json major * 10000 + minor * 100 + patch
  std::uint32_t cxx11_string = 0;   ///< libstdc++'s _GLIBCXX_USE_CXX11_ABI + 1, or 0
  std::uint32_t debug_library = 0;  ///< 1 with _GLIBCXX_DEBUG (it changes container layouts)

  [[nodiscard]] static constexpr PluginLayout current() noexcept {
    PluginLayout l;
    l.registry = sizeof(StateRegistry);
    l.implementation = sizeof(Implementation);
    l.spec = sizeof(StateSpec);
    l.value = sizeof(Value);
    l.string = sizeof(std::string);
    l.json_version =
        NLOHMANN_JSON_VERSION_MAJOR * 10000 + NLOHMANN_JSON_VERSION_MINOR * 100 + NLOHMANN_JSON_VERSION_PATCH;
#if defined(_GLIBCXX_USE_CXX11_ABI)
    l.cxx11_string = _GLIBCXX_USE_CXX11_ABI + 1;
#endif
#if defined(_GLIBCXX_DEBUG)
    l.debug_library = 1;
#endif
    return l;
  }
  friend constexpr bool operator==(const PluginLayout&, const PluginLayout&) noexcept = default;
};

/// What a plugin's entry point returns. `abi_version` stays the first member in every version, so
/// that the engine can read it from a plugin of any version before it trusts the rest.
struct PluginEntry {
  std::uint32_t abi_version = 0;
  PluginLayout layout{};
  /// Calls the plugin's register function on `registry`. Exceptions do not cross: it returns false
  /// and puts the message in `error` instead.
  bool (*register_states)(StateRegistry& registry, std::string& error) noexcept = nullptr;
};

/// The name of the entry point TANDEM_PLUGIN defines, and its type.
inline constexpr const char* plugin_entry_symbol = "tandem_plugin_entry";
using PluginEntryPoint = const PluginEntry* (*)() noexcept;

namespace detail {
/// Runs a plugin's register function, turning exceptions into a message.
template <typename Register>
bool call_register(Register&& register_function, StateRegistry& registry, std::string& error) noexcept {
  try {
    register_function(registry);
    return true;
  } catch (const std::exception& e) {
    try {
      error = e.what();
    } catch (...) {
    }
  } catch (...) {
    try {
      error = "it threw an exception that is not a std::exception";
    } catch (...) {
    }
  }
  return false;
}
}  // namespace detail

}  // namespace tandem

/// Makes this shared library a Tandem plugin whose states `register_function` adds: a function
/// `void register_function(tandem::StateRegistry&)`. Use it once per plugin, at global scope:
///   TANDEM_PLUGIN(register_states);
#define TANDEM_PLUGIN(register_function)                                                        \
  extern "C" TANDEM_PLUGIN_EXPORT const ::tandem::PluginEntry* tandem_plugin_entry() noexcept { \
    static constexpr ::tandem::PluginEntry entry{                                               \
        ::tandem::plugin_abi_version, ::tandem::PluginLayout::current(),                        \
        [](::tandem::StateRegistry& registry, std::string& error) noexcept -> bool {            \
          return ::tandem::detail::call_register(register_function, registry, error);           \
        }};                                                                                     \
    return &entry;                                                                              \
  }                                                                                             \
  static_assert(true, "TANDEM_PLUGIN(register_function) takes a semicolon after it")

namespace tandem::model {

/// An open shared library (a dlopen handle), closed when the last owner lets it go.
class PluginLibrary {
  struct Key {
    explicit Key() = default;
  };

 public:
  /// Opens `file` with all its symbols resolved now; throws LogicError saying why it cannot.
  [[nodiscard]] static std::shared_ptr<PluginLibrary> open(const std::filesystem::path& file);

  /// For open() only: the key is private.
  PluginLibrary(Key /*key*/, std::filesystem::path file, void* handle) noexcept
      : file_(std::move(file)), handle_(handle) {}
  PluginLibrary(const PluginLibrary&) = delete;
  PluginLibrary& operator=(const PluginLibrary&) = delete;
  ~PluginLibrary();

  [[nodiscard]] const std::filesystem::path& file() const noexcept { return file_; }
  /// The address of `name` in the library, or nullptr.
  [[nodiscard]] void* symbol(const char* name) const noexcept;

 private:
  struct Close {
    void operator()(void* handle) const noexcept;
  };
  std::filesystem::path file_;
  std::unique_ptr<void, Close> handle_;
};

/// The environment variable that lists plugin directories (or files), separated by ':'.
inline constexpr const char* plugin_path_variable = "TANDEM_PLUGIN_PATH";

/// "a:b::c" -> {a, b, c}: the entries of a search path text, empty ones dropped.
[[nodiscard]] std::vector<std::filesystem::path> split_search_path(std::string_view text);

/// The search path: `option_paths` (e.g. from --plugin-path) first, then the entries of
/// TANDEM_PLUGIN_PATH when `use_environment`. Each entry is a directory or a plugin file.
[[nodiscard]] std::vector<std::filesystem::path> plugin_search_path(
    const std::vector<std::filesystem::path>& option_paths, bool use_environment = true);

/// The file name ending of plugins on this platform (".so", or ".dylib" on macOS).
[[nodiscard]] std::string_view plugin_suffix() noexcept;

struct LoadedPlugin {
  std::filesystem::path file;
  std::vector<std::string> states;  ///< the names it registered, sorted
};

struct FailedPlugin {
  std::filesystem::path file;
  std::string error;  ///< what is wrong and what to do, starting with the file
};

/// What a load did: every plugin loaded (with its states) and every one that failed (with why).
struct PluginReport {
  std::vector<LoadedPlugin> loaded;
  std::vector<FailedPlugin> failed;
  /// Search path entries that do not exist or hold no plugin: not errors, but worth saying.
  std::vector<std::string> warnings;

  [[nodiscard]] bool ok() const noexcept { return failed.empty(); }
  /// The number of states loaded from all plugins.
  [[nodiscard]] std::size_t state_count() const noexcept;
  /// One line per failure and warning (and, with `verbose`, per loaded plugin).
  [[nodiscard]] std::string summary(bool verbose = false) const;
  /// {"loaded": [{"file", "states"}], "failed": [{"file", "error"}], "warnings": [...]}
  [[nodiscard]] Value to_json() const;
  void merge(PluginReport other);
};

/// Loads the plugin `file` into `registry`: all its states, or none.
[[nodiscard]] PluginReport load_plugin(StateRegistry& registry, const std::filesystem::path& file);

/// Loads every plugin on `search_path` into `registry`: each entry that is a file, and each file
/// ending in plugin_suffix() in an entry that is a directory (not recursively, in name order).
/// A file reached twice is loaded once. Never throws for a bad plugin: see the report.
[[nodiscard]] PluginReport load_plugins(StateRegistry& registry, const std::vector<std::filesystem::path>& search_path);

}  // namespace tandem::model
