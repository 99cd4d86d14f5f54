#include "tandem/states/generic.hpp"

#include <type_traits>

namespace tandem::states {

namespace {

template <typename T>
void add(StateRegistry& registry, const char* name, const SandboxLimits& limits) {
  auto impl = std::make_shared<Implementation>();
  impl->name = name;
  impl->spec = T::spec();
  impl->create = [limits](const Parameters& p) -> std::unique_ptr<State> {
    if constexpr (std::is_constructible_v<T, const Parameters&, SandboxLimits>) {
      return std::make_unique<T>(p, limits);
    } else {
      return std::make_unique<T>(p);
    }
  };
  if constexpr (requires(const Parameters& p) { T::specialize(p); }) {
    impl->specialize = [](const Parameters& p) { return T::specialize(p); };
  }
  registry.add(std::move(impl));
}

}  // namespace

void register_generic_states(StateRegistry& registry) {
  register_generic_states(registry, {});
}

void register_generic_states(StateRegistry& registry, const GenericStateOptions& options) {
  const SandboxLimits& l = options.limits;
  add<Log>(registry, "Log", l);
  add<LogKey>(registry, "LogKey", l);
  add<Wait>(registry, "Wait", l);
  add<Calculation>(registry, "Calculation", l);
  add<FlexibleCalculation>(registry, "FlexibleCalculation", l);
  add<CheckCondition>(registry, "CheckCondition", l);
  add<FlexibleCheckCondition>(registry, "FlexibleCheckCondition", l);
  add<Decision>(registry, "Decision", l);
  add<OperatorDecision>(registry, "OperatorDecision", l);
  add<Input>(registry, "Input", l);
  add<SetUserdata>(registry, "SetUserdata", l);
}

std::vector<std::string> generic_state_names() {
  return {"Log",
          "LogKey",
          "Wait",
          "Calculation",
          "FlexibleCalculation",
          "CheckCondition",
          "FlexibleCheckCondition",
          "Decision",
          "OperatorDecision",
          "Input",
          "SetUserdata"};
}

}  // namespace tandem::states
