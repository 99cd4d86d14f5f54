#pragma once
// The state library: every state implementation the robot has, by name, with its full declaration.
// Registration validates the declaration, so nonsense is caught when a plugin loads, not mid-mission.

#include <functional>
#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include "tandem/core/spec.hpp"
#include "tandem/core/state.hpp"

namespace tandem {

struct Implementation {
  std::string name;
  /// The declaration. For states whose interface depends on their parameters (a decision's
  /// outcomes, a flexible calculation's input keys) it lists the parameters and a representative
  /// interface; `specialize` then gives the interface of one instantiation.
  StateSpec spec;
  std::function<std::unique_ptr<State>(const Parameters&)> create;
  std::string origin = "built-in";  ///< where it came from: "built-in" or the plugin's file
  /// Optional: the interface of an instantiation with these (resolved) parameter values. It may
  /// throw LogicError to reject a combination of values.
  std::function<StateSpec(const Parameters&)> specialize;

  /// The interface of an instantiation: `specialize(parameters)` when given, else `spec`.
  [[nodiscard]] StateSpec instance_spec(const Parameters& parameters) const {
    return specialize ? specialize(parameters) : spec;
  }
};

template <typename T>
concept StateImplementation = std::is_base_of_v<State, T> && requires {
  { T::spec() } -> std::convertible_to<StateSpec>;
};

/// Builds an Implementation of `T`, which must derive from State, declare `static StateSpec spec()`
/// and be constructible from `const Parameters&` or by default.
template <typename T>
[[nodiscard]] std::shared_ptr<const Implementation> implementation_of(std::string name) {
  static_assert(std::is_base_of_v<State, T>, "a state implementation must derive from tandem::State");
  static_assert(StateImplementation<T>,
                "a state implementation must declare its interface: static tandem::StateSpec spec();");
  static_assert(std::is_constructible_v<T, const Parameters&> || std::is_default_constructible_v<T>,
                "a state implementation needs a constructor T(const tandem::Parameters&) or T()");
  auto impl = std::make_shared<Implementation>();
  impl->name = std::move(name);
  impl->spec = T::spec();
  impl->create = [](const Parameters& p) -> std::unique_ptr<State> {
    if constexpr (std::is_constructible_v<T, const Parameters&>) {
      return std::make_unique<T>(p);
    } else {
      return std::make_unique<T>();
    }
  };
  validate_spec(impl->name, impl->spec);
  return impl;
}

class StateRegistry {
public:
  /// Adds an implementation; throws LogicError when the declaration is nonsense or the name is taken.
  void add(std::shared_ptr<const Implementation> implementation);
  template <typename T>
  void add(std::string name) {
    add(implementation_of<T>(std::move(name)));
  }

  [[nodiscard]] std::shared_ptr<const Implementation> find(std::string_view name) const;
  /// Like find, but throws LogicError with the closest known names when `name` is unknown.
  [[nodiscard]] std::shared_ptr<const Implementation> at(std::string_view name) const;
  [[nodiscard]] std::vector<std::string> names() const;
  [[nodiscard]] std::size_t size() const noexcept { return implementations_.size(); }

private:
  std::map<std::string, std::shared_ptr<const Implementation>, std::less<>> implementations_;
};

}  // namespace tandem
