// Behavior documents: load (YAML text -> model), check, build (model -> runtime behavior), and the
// three together, on generated documents of 1000 and 10 000 states (tandem/model/generate.hpp).
// Also the canonical writer. Figures: docs/benchmarks-model.md.
#include <benchmark/benchmark.h>

#include <map>

#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/generate.hpp"
#include "tandem/model/yaml.hpp"

using namespace tandem;
using namespace tandem::model;

namespace {

struct Fixture {
  Document document;
  std::string text;
  StateRegistry registry;
};

const Fixture& fixture(std::size_t states) {
  static std::map<std::size_t, Fixture> cache;
  auto it = cache.find(states);
  if (it == cache.end()) {
    Fixture f;
    f.document = generate_document(states);
    f.text = write_document(f.document);
    f.registry.add(generated_step_implementation());
    it = cache.emplace(states, std::move(f)).first;
  }
  return it->second;
}

void counters(benchmark::State& state, const Fixture& f) {
  state.counters["states"] = static_cast<double>(f.document.state_count());
  state.counters["bytes"] = static_cast<double>(f.text.size());
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * f.text.size()));
}

void ModelLoad(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    ParseResult r = parse_document(f.text, "generated.yaml");
    if (!r.ok()) state.SkipWithError("the generated document does not read back");
    benchmark::DoNotOptimize(r);
  }
  counters(state, f);
}

void ModelCheck(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto ds = check(f.document, f.registry);
    if (!ds.empty()) state.SkipWithError("the generated document does not check clean");
    benchmark::DoNotOptimize(ds);
  }
  counters(state, f);
}

void ModelBuild(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    auto b = build_behavior(f.document, f.registry);
    benchmark::DoNotOptimize(b);
  }
  counters(state, f);
}

void ModelLoadCheckBuild(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    ParseResult r = parse_document(f.text, "generated.yaml");
    auto ds = check(r.document, f.registry);
    if (!r.ok() || has_errors(ds)) state.SkipWithError("the generated document is not clean");
    auto b = build_behavior(r.document, f.registry);
    benchmark::DoNotOptimize(b);
  }
  counters(state, f);
}

void ModelWrite(benchmark::State& state) {
  const Fixture& f = fixture(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) {
    std::string text = write_document(f.document);
    benchmark::DoNotOptimize(text);
  }
  counters(state, f);
}

}  // namespace

BENCHMARK(ModelLoad)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(ModelCheck)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(ModelBuild)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(ModelLoadCheckBuild)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
BENCHMARK(ModelWrite)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);
