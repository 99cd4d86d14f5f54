// A good test plugin: two states.
#include "plugin_fixture.hpp"

namespace {
void register_states(tandem::StateRegistry& registry) {
  registry.add<fixture::Beep>("TestBeep");
  registry.add<fixture::Counter>("TestCounter");
}
}  // namespace

TANDEM_PLUGIN(register_states);
