// Tutorial 2, last step: a compiled behavior started by name on the onboard executive, exactly as
// the robot starts a document. Loads the behavior plugins of a file or directory (default: the one
// this build made), adds the states of their manual sections to the state library, and runs one
// behavior on simulated time at full autonomy, printing what an operator would see.
//
//   t02_compiled_behavior [PLUGIN_OR_DIRECTORY] [BEHAVIOR] [NAME=VALUE...]
//   t02_compiled_behavior build/lib/patrol.so Patrol checkpoints=3

#include <chrono>
#include <cstdio>
#include <memory>
#include <optional>
#include <string>

#include "tandem/codegen/compiled.hpp"
#include "tandem/engine/executive.hpp"
#include "tandem/states/generic.hpp"

using namespace tandem;
using namespace std::chrono_literals;

namespace {

/// Prints the behavior's life as it happens.
class Console final : public engine::Listener {
public:
  void on_event(const Event& e) override {
    const double t = std::chrono::duration<double>(e.time).count();
    const std::string path(e.path);
    switch (e.kind) {
      case EventKind::entered: std::printf("%6.2fs  enter    %s\n", t, path.c_str()); break;
      case EventKind::exited:
        if (e.outcome >= 0)
          std::printf("%6.2fs  outcome  %s -> %s\n", t, path.c_str(), std::string(e.outcome_name).c_str());
        break;
      case EventKind::log: std::printf("%6.2fs  log      %s\n", t, std::string(e.message).c_str()); break;
      default: break;
    }
  }
  void on_status(const engine::StatusReport& r) override {
    std::printf("         %-9s %s %s\n", std::string(to_string(r.status)).c_str(), r.behavior.c_str(),
                r.detail.c_str());
    if (r.status == engine::Status::finished || r.status == engine::Status::failed ||
        r.status == engine::Status::error) {
      ended = r.status;
    }
  }
  std::optional<engine::Status> ended;
};

}  // namespace

int main(int argc, char** argv) {
  const std::string where = argc > 1 ? argv[1] : TANDEM_TUTORIAL_PLUGIN;
  const std::string name = argc > 2 ? argv[2] : "Patrol";
  codegen::PrepareOptions options;
  options.build.autonomy = Autonomy::full;
  for (int i = 3; i < argc; ++i) {
    const std::string arg = argv[i];
    const auto eq = arg.find('=');
    if (eq == std::string::npos) {
      std::fprintf(stderr, "expected NAME=VALUE, not '%s'\n", arg.c_str());
      return 2;
    }
    const Value v = Value::parse(arg.substr(eq + 1), nullptr, false);
    options.build.parameters.emplace_back(arg.substr(0, eq), v.is_discarded() ? Value(arg.substr(eq + 1)) : v);
  }

  // The state library: the generic states, plus the states the behavior plugins bring.
  auto compiled = std::make_shared<codegen::CompiledLibrary>();
  const codegen::BehaviorReport report = compiled->load({where});
  std::fputs(report.summary(true).c_str(), stdout);
  auto registry = std::make_shared<StateRegistry>();
  states::register_generic_states(*registry);
  (void)compiled->register_states(*registry);

  SimulatedClock clock;
  engine::Executive executive(clock);
  Console console;
  executive.add_listener(console);
  try {
    executive.start(codegen::prepare(compiled, name, registry, options), 1);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 1;
  }
  // The tick loop, driven here so that simulated time moves 100 ms per tick until the behavior ends.
  for (int tick = 0; !console.ended && tick < 100000; ++tick) {
    executive.spin_once();
    clock.advance(100ms);
  }
  return console.ended == engine::Status::finished ? 0 : 1;
}
