// One tick of the kernel: the paper's automated-driving graph (20 behaviors under 7
// arbitrators) and random graphs of 200 and 2,000 behaviors, trace on and off. Counts heap allocations per
// tick: after the first tick there must be none (commands are trivially copyable).

#include <benchmark/benchmark.h>

#include "alloc_counter.hpp"
#include "bench_graphs.hpp"

namespace {

namespace arb = arbiter::arbitration;

void runTicks(benchmark::State& state, const arb::GraphStructure& structure, bool trace) {
  arb::AbstractGraph graph(arb::buildAbstract(structure), arb::abstractVerifier(), arb::GraphOptions{.trace = trace});
  const auto rows = arbiter::bench::randomInputs(structure, 64, 7);
  // Warm-up: the first tick of each row may size what the commands keep.
  for (std::size_t k = 0; k < rows.size(); ++k) graph.tick(rows[k], arb::Time{0.1 * static_cast<double>(k)});
  std::size_t k = 0;
  double now = 10.0;
  const auto before = arbiter::bench::allocationCount();
  for (auto _ : state) {
    auto decision = graph.tick(rows[k], arb::Time{now});
    benchmark::DoNotOptimize(decision);
    k = (k + 1) % rows.size();
    now += 0.1;
  }
  const auto allocated = arbiter::bench::allocationCount() - before;
  state.counters["allocs/tick"] = benchmark::Counter(static_cast<double>(allocated) / static_cast<double>(state.iterations()));
  state.counters["nodes"] = static_cast<double>(structure.size());
}

void BM_PaperGraphTick(benchmark::State& state) {
  static const auto structure = arbiter::bench::paperStructure();
  runTicks(state, structure, state.range(0) != 0);
}
BENCHMARK(BM_PaperGraphTick)->ArgName("trace")->Arg(0)->Arg(1);

void BM_RandomGraph200Tick(benchmark::State& state) {
  static const auto structure = arbiter::bench::randomStructure(2026);
  runTicks(state, structure, state.range(0) != 0);
}
BENCHMARK(BM_RandomGraph200Tick)->ArgName("trace")->Arg(0)->Arg(1);

void BM_RandomGraph2000Tick(benchmark::State& state) {
  static const auto structure = arbiter::bench::randomStructure2000(2026);
  runTicks(state, structure, state.range(0) != 0);
}
BENCHMARK(BM_RandomGraph2000Tick)->ArgName("trace")->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
