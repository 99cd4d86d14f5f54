#pragma once
// Assembling behaviors in code: what tests, examples and generated code use. Every mistake the
// builder can see (an unknown outcome, target, key or child) is a LogicError naming the state.
//
//   auto root = StateMachineBuilder()
//       .outcomes({"done", "failed"})
//       .add<Navigate>("go", {{"target", "cp1"}}, {.transitions = {{"reached", "done"}, {"blocked", "failed"}},
//                                                  .autonomy = {{"blocked", Autonomy::high}}})
//       .build();

#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "tandem/core/node.hpp"
#include "tandem/core/registry.hpp"

namespace tandem {

/// How a state is instantiated in its container.
struct Options {
  /// outcome -> the next sibling, or one of the container's outcomes (state machines only).
  std::vector<std::pair<std::string, std::string>> transitions{};
  /// outcome -> the autonomy level it requires; outcomes not named require none.
  std::vector<std::pair<std::string, Autonomy>> autonomy{};
  /// the state's key -> the container's key.
  Remapping remapping{};
  double rate_hz = 10.0;
};

/// Common part of the container builders: the container's interface and its children.
template <typename Self>
class ContainerBuilder {
public:
  Self& outcomes(std::vector<std::string> names) {
    interface_.outcomes = std::move(names);
    return self();
  }
  Self& input_keys(std::vector<std::string> keys) {
    interface_.input_keys = std::move(keys);
    return self();
  }
  Self& output_keys(std::vector<std::string> keys) {
    interface_.output_keys = std::move(keys);
    return self();
  }
  Self& userdata(std::string key, Value default_value) {
    interface_.userdata.emplace_back(std::move(key), std::move(default_value));
    return self();
  }

  /// A leaf of a registered implementation.
  Self& add(std::string name, std::shared_ptr<const Implementation> implementation, const Parameters& parameters = {},
            Options options = {});
  /// A leaf of implementation T (declared through T::spec()).
  template <typename T>
  Self& add(std::string name, const Parameters& parameters = {}, Options options = {}) {
    return add(name, implementation_of<T>(name), parameters, std::move(options));
  }
  /// A nested container.
  Self& add(std::string name, std::unique_ptr<Container> container, Options options = {});

protected:
  struct Child {
    std::unique_ptr<Node> node;
    Options options;
  };
  Self& self() { return static_cast<Self&>(*this); }
  /// Configures every child (name, autonomy, remapping, rate); throws on unknown names.
  std::vector<std::unique_ptr<Node>> take_children(const std::string& kind);

  ContainerInterface interface_;
  std::vector<Child> children_;
};

class StateMachineBuilder : public ContainerBuilder<StateMachineBuilder> {
public:
  /// The first state added is the initial state unless named here.
  StateMachineBuilder& initial(std::string name) {
    initial_ = std::move(name);
    return *this;
  }
  /// A priority container: while active, it pauses the other branches of enclosing concurrency.
  StateMachineBuilder& priority(bool on = true) {
    priority_ = on;
    return *this;
  }
  [[nodiscard]] std::unique_ptr<StateMachine> build();

private:
  std::string initial_;
  bool priority_ = false;
};

class ConcurrencyBuilder : public ContainerBuilder<ConcurrencyBuilder> {
public:
  /// Adds an outcome condition: the container takes `outcome` once every (child, child outcome)
  /// pair holds. Conditions are tried in the order they are added; the first satisfied wins.
  ConcurrencyBuilder& condition(std::string outcome, std::vector<std::pair<std::string, std::string>> when) {
    conditions_.push_back({std::move(outcome), std::move(when)});
    return *this;
  }
  [[nodiscard]] std::unique_ptr<Concurrency> build();

private:
  struct NamedCondition {
    std::string outcome;
    std::vector<std::pair<std::string, std::string>> when;
  };
  std::vector<NamedCondition> conditions_;
};

extern template class ContainerBuilder<StateMachineBuilder>;
extern template class ContainerBuilder<ConcurrencyBuilder>;

}  // namespace tandem
