// A broken test plugin: built for another plugin ABI version.
#include "plugin_fixture.hpp"

namespace {
bool register_states(tandem::StateRegistry& registry, std::string& /*error*/) noexcept {
  try {
    registry.add<fixture::Beep>("TestFutureBeep");
  } catch (...) {
  }
  return true;
}
}  // namespace

extern "C" TANDEM_PLUGIN_EXPORT const tandem::PluginEntry* tandem_plugin_entry() noexcept {
  static constexpr tandem::PluginEntry entry{999, tandem::PluginLayout::current(), &register_states};
  return &entry;
}
