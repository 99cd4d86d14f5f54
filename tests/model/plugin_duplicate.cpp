// A broken test plugin: it declares TestBeep, which plugin_alpha already provides, beside a state
// of its own that must not be registered either.
#include "plugin_fixture.hpp"

namespace {
void register_states(tandem::StateRegistry& registry) {
  registry.add<fixture::Counter>("TestUnique");
  registry.add<fixture::Beep>("TestBeep");
}
}  // namespace

TANDEM_PLUGIN(register_states);
