#pragma once
// Compiled behaviors (paper, Section VI.C): the contract between a behavior plugin and the engine
// that loads it. `tandem codegen` writes one C++ source per behavior document; tandem_add_behavior()
// compiles such sources into a behavior plugin, a shared library. This header is all that generated
// code includes, and like a state plugin it needs Tandem::core only (docs/codegen.md).
//
// Each generated source ends with TANDEM_COMPILED_BEHAVIOR(...), which adds its behavior to the
// plugin's list when the library is loaded; tandem_add_behavior() adds the one source holding
// TANDEM_BEHAVIOR_PLUGIN(), the entry point. The entry point gives the engine the ABI version and
// the layout of the types both sides share (checked as for state plugins, but for more types: the
// plugin builds the runtime tree itself) and, per behavior, its name, its embedded document (the
// model), that document's hash, the function that builds the runtime tree, and the function that
// registers the state classes of its manual sections. Exceptions never cross the boundary: every
// function returns false and puts the message in `error` instead.

#include <cstddef>
#include <cstdint>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "tandem/core/behavior.hpp"
#include "tandem/core/builder.hpp"
#include "tandem/core/error.hpp"
#include "tandem/core/node.hpp"
#include "tandem/core/registry.hpp"
#include "tandem/core/userdata.hpp"
#include "tandem/model/plugin.hpp"

namespace tandem::codegen {

/// The version of the contract between the engine and behavior plugins; a plugin built for another
/// version is refused.
inline constexpr std::uint32_t behavior_abi_version = 1;

/// Values of a behavior's parameters, by name.
using Values = std::vector<std::pair<std::string, Value>>;

/// What the engine gives a compiled behavior's build function: the state library (the plugin's own
/// states first), the values of the behavior's parameters, and a way to build embedded behaviors.
class Build {
public:
  /// Builds the root container of behavior `behavior` embedded with the parameter values `given`.
  using Embed = std::function<std::unique_ptr<Container>(std::string_view behavior, const Parameters& given)>;

  Build(const StateRegistry& states, const Values& parameters, Embed embed) noexcept
      : states_(&states), parameters_(&parameters), embed_(std::move(embed)) {}

  /// The state implementation called `name`; throws LogicError naming the closest ones when the
  /// library has none.
  [[nodiscard]] std::shared_ptr<const Implementation> state(std::string_view name) const { return states_->at(name); }

  /// The value of the behavior's parameter `name`: the one given at start, checked against its
  /// declaration, or its default.
  [[nodiscard]] const Value& parameter(std::string_view name) const {
    for (const auto& [key, value] : *parameters_) {
      if (key == name) return value;
    }
    throw LogicError("the behavior has no parameter '" + std::string(name) + "': declare it in the model");
  }

  /// The root container of the behavior `behavior`, embedded as a state with these parameter values.
  [[nodiscard]] std::unique_ptr<Container> embed(std::string_view behavior, const Parameters& given) const {
    if (!embed_)
      throw LogicError("embeds behavior '" + std::string(behavior) + "', but no behavior can be embedded here");
    return embed_(behavior, given);
  }

  [[nodiscard]] const StateRegistry& states() const noexcept { return *states_; }
  [[nodiscard]] const Values& parameters() const noexcept { return *parameters_; }

private:
  const StateRegistry* states_;
  const Values* parameters_;
  Embed embed_;
};

/// The layout both sides must agree on: a state plugin's, plus the runtime tree the plugin builds
/// and the engine runs, and what the build function receives.
struct BehaviorLayout {
  PluginLayout states{};
  std::uint32_t behavior = 0;
  std::uint32_t leaf = 0;
  std::uint32_t state_machine = 0;
  std::uint32_t priority = 0;
  std::uint32_t concurrency = 0;
  std::uint32_t userdata = 0;
  std::uint32_t parameters = 0;
  std::uint32_t options = 0;
  std::uint32_t build = 0;

  [[nodiscard]] static constexpr BehaviorLayout current() noexcept {
    BehaviorLayout l;
    l.states = PluginLayout::current();
    l.behavior = sizeof(Behavior);
    l.leaf = sizeof(Leaf);
    l.state_machine = sizeof(StateMachine);
    l.priority = sizeof(Priority);
    l.concurrency = sizeof(Concurrency);
    l.userdata = sizeof(Userdata);
    l.parameters = sizeof(Parameters);
    l.options = sizeof(Options);
    l.build = sizeof(Build);
    return l;
  }
  friend constexpr bool operator==(const BehaviorLayout&, const BehaviorLayout&) noexcept = default;
};

/// One compiled behavior of a plugin.
struct CompiledBehaviorEntry {
  const char* name = nullptr;      ///< the behavior's name, as in its document
  const char* document = nullptr;  ///< the document's canonical YAML (a leading newline is ignored)
  const char* hash = nullptr;      ///< model::document_hash() of the document when it was generated
  /// Builds the runtime tree into `root`.
  bool (*build)(const Build& build, std::unique_ptr<Container>& root, std::string& error) noexcept = nullptr;
  /// Registers the state classes of the behavior's manual sections.
  bool (*register_states)(StateRegistry& registry, std::string& error) noexcept = nullptr;
};

/// What a behavior plugin's entry point returns. `abi_version` stays the first member in every
/// version, so that the engine can read it before it trusts the rest.
struct BehaviorPluginEntry {
  std::uint32_t abi_version = 0;
  BehaviorLayout layout{};
  std::size_t count = 0;
  const CompiledBehaviorEntry* behaviors = nullptr;
};

/// The name of the entry point TANDEM_BEHAVIOR_PLUGIN defines, and its type.
inline constexpr const char* behavior_entry_symbol = "tandem_behavior_plugin_entry";
using BehaviorEntryPoint = const BehaviorPluginEntry* (*)() noexcept;

namespace detail {

/// The behaviors of this plugin: every TANDEM_COMPILED_BEHAVIOR adds one when the library loads.
/// (Each plugin has its own: its symbols are hidden and it is built with -fno-gnu-unique.)
inline std::vector<CompiledBehaviorEntry>& compiled_behaviors() {
  static std::vector<CompiledBehaviorEntry> all;
  return all;
}

/// Runs `function`, turning an exception into a message.
template <typename Function>
bool guarded(Function&& function, std::string& error) noexcept {
  try {
    function();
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

/// Adds one compiled behavior to its plugin when the library is loaded (TANDEM_COMPILED_BEHAVIOR).
struct Registration {
  explicit Registration(const CompiledBehaviorEntry& entry) { detail::compiled_behaviors().push_back(entry); }
};

}  // namespace tandem::codegen

/// Declares the compiled behavior of a generated source: its name, its document's YAML and hash,
/// `std::unique_ptr<tandem::Container> build_function(const tandem::codegen::Build&)` and
/// `void register_function(tandem::StateRegistry&)`. Once per generated source, in its namespace.
#define TANDEM_COMPILED_BEHAVIOR(name, document, hash, build_function, register_function)                           \
  const ::tandem::codegen::Registration tandem_compiled_behavior_registration {                                     \
    ::tandem::codegen::CompiledBehaviorEntry {                                                                      \
      name, document, hash,                                                                                         \
          [](const ::tandem::codegen::Build& tandem_build_, std::unique_ptr<::tandem::Container>& tandem_root_,     \
             std::string& tandem_error_) noexcept -> bool {                                                         \
            return ::tandem::codegen::detail::guarded([&] { tandem_root_ = build_function(tandem_build_); },        \
                                                      tandem_error_);                                               \
          },                                                                                                        \
          [](::tandem::StateRegistry& tandem_registry_, std::string& tandem_error_) noexcept -> bool {              \
            return ::tandem::codegen::detail::guarded([&] { register_function(tandem_registry_); }, tandem_error_); \
          }                                                                                                         \
    }                                                                                                               \
  }

/// The entry point of a behavior plugin; tandem_add_behavior() adds the source that holds it.
#define TANDEM_BEHAVIOR_PLUGIN()                                                                                       \
  extern "C" TANDEM_PLUGIN_EXPORT const ::tandem::codegen::BehaviorPluginEntry*                                        \
  tandem_behavior_plugin_entry() noexcept {                                                                            \
    static const ::tandem::codegen::BehaviorPluginEntry entry{::tandem::codegen::behavior_abi_version,                 \
                                                              ::tandem::codegen::BehaviorLayout::current(),            \
                                                              ::tandem::codegen::detail::compiled_behaviors().size(),  \
                                                              ::tandem::codegen::detail::compiled_behaviors().data()}; \
    return &entry;                                                                                                     \
  }                                                                                                                    \
  static_assert(true, "TANDEM_BEHAVIOR_PLUGIN() takes a semicolon after it")
