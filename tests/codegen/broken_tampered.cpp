// A behavior plugin whose embedded model was edited in the source after generation: the hash the
// code was generated with no longer matches, and the loader refuses it.
#include <tandem/codegen/behavior_plugin.hpp>

namespace {

void register_states(tandem::StateRegistry& /*states*/) {}

std::unique_ptr<tandem::Container> build(const tandem::codegen::Build& ctx) {
  return tandem::StateMachineBuilder()
      .outcomes({"done"})
      .add("wait", ctx.state("Wait"), {}, {.transitions = {{"done", "done"}}})
      .build();
}

constexpr char model[] = R"tandem-model(
format: 1
name: Tampered
description: A model edited after its code was generated.
author: ""
interface:
  outcomes: [done]
root:
  container: state_machine
  initial: wait
  states:
    - name: wait
      implementation: Wait
      transitions: {done: done}
)tandem-model";

TANDEM_COMPILED_BEHAVIOR("Tampered", model, "0123456789abcdef", build, register_states);

}  // namespace

TANDEM_BEHAVIOR_PLUGIN();
