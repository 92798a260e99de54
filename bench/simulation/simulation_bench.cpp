// Closed-loop speed: the town's default drives (experiment and full graph, 24 traffic vehicles
// and 8 pedestrians) for a fixed stretch of simulated time or the whole route, reported as realtime_factor
// (simulated seconds per CPU second; issue #13 asks for >= 50). docs/performance.md records it.

#include <benchmark/benchmark.h>

#include "arbiter/simulation/drive.hpp"

namespace {

namespace sim = arbiter::simulation;

void driveFor(benchmark::State& state, arbiter::behaviors::GraphKind graph) {
  const double simulated = static_cast<double>(state.range(0));
  sim::DriveRequest request;
  request.graph = graph;
  const sim::DriveSetup setup = sim::makeDriveSetup(request);
  double total = 0.0;
  for (auto _ : state) {
    sim::SimulationConfig config;
    config.graph = graph;
    config.timeLimit = simulated;
    sim::Simulation s(setup, config);
    s.run();
    total += s.summary().simTime;
    benchmark::DoNotOptimize(s.records().size());
  }
  // Simulated seconds per second of CPU time (the counter is divided by the CPU time).
  state.counters["realtime_factor"] = benchmark::Counter(total, benchmark::Counter::kIsRate);
}

void BM_ExperimentDrive(benchmark::State& state) { driveFor(state, arbiter::behaviors::GraphKind::Experiment); }
void BM_FullDrive(benchmark::State& state) { driveFor(state, arbiter::behaviors::GraphKind::Full); }

}  // namespace

// 120 s of simulated time, and the whole default route (the drive ends parked at the goal long
// before the 3,600 s limit).
BENCHMARK(BM_ExperimentDrive)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK(BM_FullDrive)->Arg(120)->Arg(3600)->Unit(benchmark::kMillisecond)->Iterations(3);
BENCHMARK_MAIN();
