// A behavior plugin built for another version of the behavior plugin ABI.
#include <tandem/codegen/behavior_plugin.hpp>

extern "C" TANDEM_PLUGIN_EXPORT const tandem::codegen::BehaviorPluginEntry* tandem_behavior_plugin_entry() noexcept {
  static const tandem::codegen::BehaviorPluginEntry entry{tandem::codegen::behavior_abi_version + 41, {}, 0, nullptr};
  return &entry;
}
