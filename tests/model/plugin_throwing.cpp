// A broken test plugin: its register function throws.
#include <stdexcept>

#include "plugin_fixture.hpp"

namespace {
void register_states(tandem::StateRegistry& registry) {
  registry.add<fixture::Beep>("TestThrowingBeep");
  throw std::runtime_error("the arm driver is not installed");
}
}  // namespace

TANDEM_PLUGIN(register_states);
