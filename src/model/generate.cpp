#include "tandem/model/generate.hpp"

#include <string>

namespace tandem::model {

namespace {

class GeneratedStep final : public tandem::State {
 public:
  explicit GeneratedStep(const Parameters& parameters) : increment_(parameters.get<double>("increment")) {}

  static StateSpec spec() {
    StateSpec s;
    s.description = "adds 'increment' to userdata key 'value' (a synthetic state for benchmarks)";
    s.outcomes = {"done", "failed"};
    s.input_keys = {{"value", "the number to increment"}};
    s.output_keys = {{"value", "the incremented number"}};
    s.parameters = {{.name = "increment", .type = ParamType::number, .default_value = Value(1.0), .doc = "added"}};
    return s;
  }

  Outcome execute(Context& ctx) override {
    ctx.set("value", ctx.input<double>("value") + increment_);
    return Outcome(0);
  }

 private:
  double increment_;
};

State leaf(std::size_t group, std::size_t i, std::size_t steps) {
  State s;
  s.name = "step" + std::to_string(i);
  s.kind = StateKind::implementation;
  s.implementation = std::string(generated_implementation);
  if (i % 2 == 0) {
    s.parameters.push_back({"increment", Value(static_cast<double>(i) + 0.5), "", {}});
  } else {
    s.parameters.push_back({"increment", Value(), "step", {}});
  }
  s.transitions = {{"done", i + 1 < steps ? "step" + std::to_string(i + 1) : "done", {}}, {"failed", "failed", {}}};
  s.autonomy = {{"failed", Autonomy::high, {}}};
  s.remapping = {{"value", "counter", {}}};
  s.position = Position{static_cast<double>(i) * 160.0, static_cast<double>(group % 7) * 90.0 + 40.0};
  return s;
}

}  // namespace

Document generate_document(std::size_t states) {
  constexpr std::size_t group_size = 10;  // one container and nine steps
  const std::size_t groups = std::max<std::size_t>(1, states / group_size);
  Document d;
  d.name = "Generated " + std::to_string(groups * group_size);
  d.description = "A synthetic behavior of chained groups of states, for benchmarks.";
  d.author = "tandem generate_document";
  d.date = "2024-01-01";
  d.tags = {"generated", "benchmark"};
  d.parameters.push_back({.name = "step",
                          .type = ParameterType::number,
                          .label = "Step",
                          .hint = "what the odd steps add",
                          .default_value = Value(1.0),
                          .min = 0.0,
                          .max = 1000.0,
                          .options = {},
                          .where = {}});
  d.interface.outcomes = {{"finished", {}}, {"failed", {}}};
  d.interface.output_keys = {{"counter", {}}};
  d.userdata = {{"counter", Value(0.0), {}}};
  d.root.kind = ContainerKind::state_machine;
  d.root.initial = {"group0", {}};
  d.root.layout.outcomes = {{"finished", {200.0, 900.0}}, {"failed", {400.0, 900.0}}};
  d.root.layout.notes.push_back({"Generated: every group runs nine steps.", {20.0, 20.0}, Position{240.0, 60.0}, {}});
  d.root.states.reserve(groups);
  for (std::size_t g = 0; g < groups; ++g) {
    State c;
    c.name = "group" + std::to_string(g);
    c.kind = StateKind::container;
    const bool concurrent = g % 10 == 9;
    c.container.kind = concurrent ? ContainerKind::concurrency : ContainerKind::state_machine;
    c.container.outcomes = {{"done", {}}, {"failed", {}}};
    c.container.input_keys = {{"counter", {}}};
    c.container.output_keys = {{"counter", {}}};
    const std::size_t steps = group_size - 1;
    c.container.states.reserve(steps);
    for (std::size_t i = 0; i < steps; ++i) {
      State s = leaf(g, i, steps);
      if (concurrent) {
        s.transitions.clear();
        s.remapping = {{"value", "counter", {}}};
      }
      c.container.states.push_back(std::move(s));
    }
    if (concurrent) {
      ConcurrencyCondition all_done{"done", {}, {}};
      for (std::size_t i = 0; i < steps; ++i) {
        all_done.when.push_back({"step" + std::to_string(i), "done", {}});
        c.container.conditions.push_back({"failed", {{"step" + std::to_string(i), "failed", {}}}, {}});
      }
      c.container.conditions.insert(c.container.conditions.begin(), std::move(all_done));
    } else {
      c.container.initial = {"step0", {}};
    }
    c.transitions = {{"done", g + 1 < groups ? "group" + std::to_string(g + 1) : "finished", {}},
                     {"failed", "failed", {}}};
    c.autonomy = {{"failed", Autonomy::low, {}}};
    c.position = Position{static_cast<double>(g % 10) * 200.0, static_cast<double>(g / 10) * 120.0};
    d.root.states.push_back(std::move(c));
  }
  return d;
}

std::shared_ptr<const Implementation> generated_step_implementation() {
  return implementation_of<GeneratedStep>(std::string(generated_implementation));
}

}  // namespace tandem::model
