// Runtime switch of a 1000-state behavior (DESIGN.md section 6, target <= 5 ms): from the arrival
// of the Switch message's bytes (MessagePack, a JSON Patch against the running version) to B'
// ticking, the locked state carried over. It is the onboard's work, step by step as
// onboard::Onboard does it: decode the message, apply the patch in place to the running version's
// JSON, read the document, hash it (the version id), check and build (on the worker thread while B
// keeps ticking), then the switch conditions and the move of the running state at a tick boundary,
// and B' ticking. Each step's CPU time is a counter (µs per switch); tick_thread_us is the part on
// the tick thread. Two counters are not timed, being off the way to B' ticking: json_us, the check
// that the patched JSON is the new version's (for the next patch), which the onboard does on the io
// thread while the worker checks and builds; end_of_b_us, freeing B (its states and its document),
// which the executive hands to the worker thread (engine::Executive::release) while B' ticks.
//   build/bin/tandem-bench --benchmark_filter=Switch --benchmark_repetitions=5

#include <benchmark/benchmark.h>

#include <array>
#include <ctime>

#include "tandem/core/switch.hpp"
#include "tandem/link/codec.hpp"
#include "tandem/model/build.hpp"
#include "tandem/model/check.hpp"
#include "tandem/model/generate.hpp"
#include "tandem/model/json.hpp"

using namespace tandem;
using namespace tandem::model;

namespace {

/// CPU time of this thread, in ns: the machine is shared, wall time says little.
double thread_ns() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e9 + static_cast<double>(t.tv_nsec);
}

/// Adds the time since the last call to one of the steps.
class Steps {
public:
  static constexpr std::size_t count = 9;
  static constexpr std::array<const char*, count> names{"decode_us", "patch_us", "read_us",   "hash_us",    "json_us",
                                                        "check_us",  "build_us", "switch_us", "end_of_b_us"};
  void start() { last_ = thread_ns(); }
  void done(std::size_t step) {
    const double now = thread_ns();
    total_[step] += now - last_;
    last_ = now;
  }
  void report(benchmark::State& state) const {
    const auto n = static_cast<double>(state.iterations());
    for (std::size_t i = 0; i < count; ++i) state.counters[names[i]] = total_[i] / 1000.0 / n;
    state.counters["tick_thread_us"] = total_[7] / 1000.0 / n;
  }

private:
  double last_ = 0;
  std::array<double, count> total_{};
};

struct Running {
  StateRegistry registry;
  std::unique_ptr<Behavior> behavior;
  std::shared_ptr<const Document> document;
  std::shared_ptr<Value> json;  ///< the running version's JSON, as the onboard keeps it
  std::uint32_t id = 0;
};

/// B running with its active state locked.
Running start(std::size_t states) {
  Running r;
  r.registry.add(generated_step_implementation());
  r.document = std::make_shared<const Document>(generate_document(states));
  r.json = std::make_shared<Value>(to_json(*r.document));
  r.id = behavior_id_of(document_hash(*r.document));
  r.behavior = build_behavior(*r.document, r.registry);
  r.behavior->start(Time::zero());
  r.behavior->tick(Time::zero());
  r.behavior->submit({.id = 1, .action = command::Lock{}});
  r.behavior->tick(Time::zero());
  return r;
}

/// What the supervisor sends: a small edit far from the active state, as a JSON Patch.
std::string message_for(const Running& r, std::int64_t i) {
  const Value patch =
      Value::array({{{"op", "replace"}, {"path", "/description"}, {"value", "version " + std::to_string(i)}}});
  return link::encode(link::Switch{static_cast<CommandId>(i), r.id, link::Patch{patch}, ""}, link::Encoding::msgpack);
}

void SwitchFromMessage(benchmark::State& state) {
  Running r = start(static_cast<std::size_t>(state.range(0)));
  std::int64_t version = 0;
  Steps steps;
  for (auto _ : state) {
    state.PauseTiming();
    const std::string bytes = message_for(r, ++version);
    state.ResumeTiming();
    steps.start();
    link::Decoded decoded = link::decode(bytes, link::Encoding::msgpack);
    if (!decoded) {
      state.SkipWithError(decoded.error().message().c_str());
      break;
    }
    const auto& request = std::get<link::Switch>(decoded.message());
    steps.done(0);
    std::shared_ptr<Value> json = std::move(r.json);
    json->patch_inplace(std::get<link::Patch>(request.revision).operations);
    steps.done(1);
    ParseResult parsed = document_from_json(*json, "switch");
    steps.done(2);
    const std::uint32_t next_id = behavior_id_of(document_hash(parsed.document));
    steps.done(3);
    auto document = std::make_shared<const Document>(std::move(parsed.document));
    if (!parsed.ok() || has_errors(check(*document, r.registry, no_behaviors(), {.warnings = false}))) {
      state.SkipWithError("B' does not read or check");
      break;
    }
    steps.done(5);
    auto next = build_behavior(*document, r.registry);
    steps.done(6);
    // On the io thread while the worker checks and builds, off the way to B' ticking.
    state.PauseTiming();
    steps.start();
    if (!is_json_of(*json, *document)) *json = to_json(*document);
    steps.done(4);
    state.ResumeTiming();
    steps.start();
    if (auto refusal = switch_behavior(*r.behavior, *next)) {
      state.SkipWithError(refusal->message.c_str());
      break;
    }
    std::shared_ptr<const Behavior> ended = std::exchange(r.behavior, std::move(next));
    std::shared_ptr<const Document> ended_document = std::exchange(r.document, std::move(document));
    r.json = std::move(json);
    r.id = next_id;
    r.behavior->tick(Time::zero());  // B' ticking
    steps.done(7);
    // On the worker thread while B' ticks, off the way to B' ticking.
    state.PauseTiming();
    steps.start();
    ended.reset();
    ended_document.reset();
    steps.done(8);
    state.ResumeTiming();
  }
  steps.report(state);
}
BENCHMARK(SwitchFromMessage)->Arg(1000)->Unit(benchmark::kMillisecond);

}  // namespace
