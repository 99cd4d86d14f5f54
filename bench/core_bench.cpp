// Core figures (DESIGN.md section 6): cost of one transition with an observer recording every
// event, cost of one tick of a 100-child concurrency container, and bytes per state instance.
//   build/bin/tandem-bench --benchmark_filter=Core --benchmark_repetitions=5 --benchmark_report_aggregates_only=true

#include <benchmark/benchmark.h>

#include <malloc.h>

#include <string>
#include <vector>

#include "tandem/core.hpp"

namespace {

/// Heap bytes in use, as malloc accounts them (headers included): temporaries of the builder are freed again and do
/// not count. Asked of malloc rather than counted by a replaced operator new, which would slow
/// every other benchmark in this binary.
long long live() {
  const struct mallinfo2 m = mallinfo2();
  return static_cast<long long>(m.uordblks + m.hblkhd);  // the arena's chunks and the mmapped ones
}

}  // namespace

namespace {

using namespace tandem;

/// Returns its only outcome at once: a transition per tick.
class Instant final : public State {
public:
  static StateSpec spec() { return {.description = "ends at once", .outcomes = {"done"}}; }
  Outcome execute(Context&) override { return Outcome(0); }
};

/// Never ends: a concurrency child that runs every tick.
class Busy final : public State {
public:
  static StateSpec spec() { return {.description = "runs forever", .outcomes = {"done"}}; }
  Outcome execute(Context&) override {
    benchmark::DoNotOptimize(++ticks_);
    return Outcome::none();
  }

private:
  std::uint64_t ticks_ = 0;
};

/// The observer the issue asks for: it records every event (as the link and the recorder would).
class Recording final : public Observer {
public:
  struct Entry {
    EventKind kind;
    StateId state;
    int outcome;
    Time time;
  };
  Recording() { entries.reserve(1 << 16); }
  void on_event(const Event& e) override {
    if (entries.size() == entries.capacity()) entries.clear();
    entries.push_back({e.kind, e.state, e.outcome, e.time});
  }
  std::vector<Entry> entries;
};

/// "s<i>"; built with append, which GCC 12 does not mistake for an overlapping copy (-Wrestrict).
std::string name_of(char prefix, std::size_t i) {
  std::string name(1, prefix);
  name += std::to_string(i);
  return name;
}

/// A cyclic chain s0 -> s1 -> ... -> s(n-1) -> s0, so that every tick is one transition.
std::unique_ptr<Container> chain(std::size_t n) {
  const auto impl = implementation_of<Instant>("Instant");
  StateMachineBuilder sm;
  sm.outcomes({"finished"});
  for (std::size_t i = 0; i < n; ++i) {
    sm.add(name_of('s', i), impl, {}, {.transitions = {{"done", name_of('s', (i + 1) % n)}}});
  }
  return sm.build();
}

void CoreTransition(benchmark::State& state) {
  Behavior b(chain(static_cast<std::size_t>(state.range(0))), {.name = "chain"});
  Recording rec;
  b.add_observer(rec);
  b.start(Time::zero());
  Time now{};
  for (auto _ : state) {
    b.tick(now);  // one tick = on_enter + execute + on_exit of one state, and the transition
  }
  state.SetItemsProcessed(state.iterations());
  state.counters["ns_per_transition"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                           benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  state.counters["events"] = static_cast<double>(rec.entries.size());
}
BENCHMARK(CoreTransition)->Arg(1000)->Arg(10000);

void CoreConcurrencyTick(benchmark::State& state) {
  const auto impl = implementation_of<Busy>("Busy");
  ConcurrencyBuilder cc;
  cc.outcomes({"done"});
  const auto n = static_cast<std::size_t>(state.range(0));
  for (std::size_t i = 0; i < n; ++i) cc.add(name_of('c', i), impl, {}, {.rate_hz = 1000.0});
  cc.condition("done", {{"c0", "done"}});
  auto root = StateMachineBuilder()
                  .outcomes({"finished"})
                  .add("all", cc.build(), {.transitions = {{"done", "finished"}}})
                  .build();
  Behavior b(std::move(root), {.name = "concurrency"});
  Recording rec;
  b.add_observer(rec);
  b.start(Time::zero());
  Time now{};
  for (auto _ : state) {
    now += std::chrono::milliseconds(1);  // every child is due on every tick
    b.tick(now);
  }
  state.counters["ns_per_tick"] = benchmark::Counter(static_cast<double>(state.iterations()),
                                                     benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}
BENCHMARK(CoreConcurrencyTick)->Arg(100);

void CoreMemoryPerState(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  double per_state = 0;
  for (auto _ : state) {
    const long long before = live();
    Behavior b(chain(n), {.name = "chain"});
    per_state = static_cast<double>(live() - before) / static_cast<double>(n);
    benchmark::DoNotOptimize(&b);
  }
  state.counters["bytes_per_state"] = per_state;
}
BENCHMARK(CoreMemoryPerState)->Arg(10000)->Iterations(3);

void CoreBuildChain(benchmark::State& state) {
  const auto n = static_cast<std::size_t>(state.range(0));
  for (auto _ : state) {
    Behavior b(chain(n), {.name = "chain"});
    benchmark::DoNotOptimize(&b);
  }
  state.SetComplexityN(state.range(0));
}
BENCHMARK(CoreBuildChain)->Arg(1000)->Arg(10000)->Unit(benchmark::kMicrosecond);

}  // namespace
