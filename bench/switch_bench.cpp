// Runtime switch of a 1000-state behavior (DESIGN.md section 6, target <= 5 ms): from the arrival
// of a JSON Patch against the running version to B' running, the locked state carried over. It is
// the work the onboard does: apply the patch, read the document, check it, build it (these four on
// the worker thread while B keeps ticking), then check the switch conditions and move the running
// state over at a tick boundary. Reported separately: the part that happens on the tick thread.
//   build/bin/tandem-bench --benchmark_filter=Switch --benchmark_repetitions=5

#include <benchmark/benchmark.h>

#include "tandem/core/switch.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/generate.hpp"
#include "tandem/model/json.hpp"

using namespace tandem;
using namespace tandem::model;

namespace {

struct Running {
  StateRegistry registry;
  Value json;
  std::unique_ptr<Behavior> behavior;
};

/// B running with its active state locked.
Running start(std::size_t states) {
  Running r;
  r.registry.add(generated_step_implementation());
  const Document doc = generate_document(states);
  r.json = to_json(doc);
  r.behavior = build_behavior(doc, r.registry);
  r.behavior->start(Time::zero());
  r.behavior->tick(Time::zero());
  r.behavior->submit({.id = 1, .action = command::Lock{}});
  r.behavior->tick(Time::zero());
  return r;
}

/// A small edit far from the active state: the description, as a supervisor's edit would be.
Value patch_for(std::int64_t i) {
  return Value::array({{{"op", "replace"}, {"path", "/description"}, {"value", "version " + std::to_string(i)}}});
}

void SwitchFromPatch(benchmark::State& state) {
  Running r = start(static_cast<std::size_t>(state.range(0)));
  std::int64_t version = 0;
  double tick_thread_ns = 0;
  for (auto _ : state) {
    const Value next_json = r.json.patch(patch_for(++version));
    ParseResult parsed = document_from_json(next_json);
    if (!parsed.ok() || has_errors(check(parsed.document, r.registry))) {
      state.SkipWithError("B' does not read or check");
      break;
    }
    auto next = build_behavior(parsed.document, r.registry);
    const auto boundary = std::chrono::steady_clock::now();
    if (auto refusal = switch_behavior(*r.behavior, *next)) {
      state.SkipWithError(refusal->message.c_str());
      break;
    }
    tick_thread_ns += std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - boundary).count();
    next->tick(Time::zero());  // B' ticking
    r.behavior = std::move(next);
    r.json = next_json;
  }
  state.counters["tick_thread_us"] =
      benchmark::Counter(tick_thread_ns / 1000.0 / static_cast<double>(state.iterations()));
}
BENCHMARK(SwitchFromPatch)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
