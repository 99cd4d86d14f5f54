// A broken test plugin: a state without outcomes.
#include "plugin_fixture.hpp"

namespace {

class Stuck final : public tandem::State {
 public:
  static tandem::StateSpec spec() { return {.description = "Never ends."}; }
  tandem::Outcome execute(tandem::Context&) override { return tandem::Outcome::none(); }
};

void register_states(tandem::StateRegistry& registry) {
  registry.add<Stuck>("TestStuck");
}

}  // namespace

TANDEM_PLUGIN(register_states);
