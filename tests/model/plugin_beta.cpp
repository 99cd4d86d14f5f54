// Another good test plugin, with a parameter-dependent interface: the outcomes are a parameter.
#include "plugin_fixture.hpp"

namespace {

class Choose final : public tandem::State {
 public:
  explicit Choose(const tandem::Parameters& p) : pick_(p.get<std::string>("pick")) {}
  static tandem::StateSpec spec() {
    return {.description = "Takes the outcome named by 'pick'.",
            .outcomes = {"a"},
            .parameters = {{.name = "outcomes", .type = tandem::ParamType::any, .doc = "the outcomes"},
                           {.name = "pick", .type = tandem::ParamType::text, .doc = "the outcome taken"}}};
  }
  tandem::Outcome execute(tandem::Context& ctx) override { return ctx.outcome(pick_); }

 private:
  std::string pick_;
};

void register_states(tandem::StateRegistry& registry) {
  auto impl = std::make_shared<tandem::Implementation>(*tandem::implementation_of<Choose>("TestChoose"));
  impl->specialize = [](const tandem::Parameters& p) {
    tandem::StateSpec s = Choose::spec();
    s.outcomes = p.get<std::vector<std::string>>("outcomes");
    return s;
  };
  registry.add(std::move(impl));
}

}  // namespace

TANDEM_PLUGIN(register_states);
