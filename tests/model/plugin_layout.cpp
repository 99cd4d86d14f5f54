// A broken test plugin: the right ABI version, but built with another layout of the shared types
// (as a plugin built with another standard library or JSON version would be).
#include "plugin_fixture.hpp"

namespace {
bool register_states(tandem::StateRegistry& /*registry*/, std::string& /*error*/) noexcept {
  return true;
}

constexpr tandem::PluginLayout other_layout() {
  tandem::PluginLayout l = tandem::PluginLayout::current();
  l.json_version -= 100;
  l.string = 8;
  return l;
}
}  // namespace

extern "C" TANDEM_PLUGIN_EXPORT const tandem::PluginEntry* tandem_plugin_entry() noexcept {
  static constexpr tandem::PluginEntry entry{tandem::plugin_abi_version, other_layout(), &register_states};
  return &entry;
}
