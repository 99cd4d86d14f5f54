// tandem-codegen-probe PLUGIN BEHAVIOR: loads a behavior plugin, builds BEHAVIOR from it with the
// generic states and the plugin's own, runs it alone (full autonomy, simulated time) and prints how
// it ended. The package test runs it on plugins built against an installed Tandem.

#include <chrono>
#include <cstdio>
#include <exception>

#include "tandem/codegen/compiled.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: tandem-codegen-probe PLUGIN BEHAVIOR\n");
    return 2;
  }
  try {
    const auto plugin = codegen::BehaviorPlugin::open(argv[1]);
    const auto behavior = plugin->find(argv[2]);
    if (!behavior) {
      std::fprintf(stderr, "%s holds no behavior '%s'\n", argv[1], argv[2]);
      return 1;
    }
    StateRegistry registry;
    states::register_generic_states(registry);
    auto b = codegen::build_behavior(*behavior, registry, {.build = {.autonomy = Autonomy::full}});
    SimulatedClock clock;
    const BehaviorStatus status = run(*b, clock, clock.now() + std::chrono::minutes(10));
    std::printf("%s: %s %s%s\n", argv[2], std::string(to_string(status)).c_str(), b->outcome().c_str(),
                b->failure().c_str());
    return status == BehaviorStatus::finished ? 0 : 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
}
