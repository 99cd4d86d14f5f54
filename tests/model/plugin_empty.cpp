// A broken test plugin: it registers nothing.
#include "plugin_fixture.hpp"

namespace {
void register_states(tandem::StateRegistry& /*registry*/) {}
}  // namespace

TANDEM_PLUGIN(register_states);
