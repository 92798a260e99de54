// Corridor optimizer on the benchmark problem: 50 steps of 0.1 s on a curved two-lane
// road (radius 120 m) at 50 km/h with a leader at 30 km/h ahead.
//   Cold:  every solve from the heuristic profile.
//   Warm:  receding horizon, the ego advances 0.1 s along the previous plan and replans
//          warm-started from the shifted previous solution (every 40 ticks the scenario is
//          reset, outside the timed region).
// Per-solve wall times are collected, so the counters give median and p99 (Google
// Benchmark's own statistics only give means over repetitions).

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <stdexcept>
#include <vector>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/scenarios.hpp"

namespace {

using namespace arbiter::planners;

double quantile(std::vector<double> values, double q) {
  std::sort(values.begin(), values.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(values.size()));
  return values[std::min(values.size() - 1, i)];
}

double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return 1e3 * static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_nsec);
}

struct Samples {
  std::vector<double> ms;     // wall clock per solve
  std::vector<double> cpuMs;  // CPU time of this thread per solve (robust to a loaded machine)
  std::vector<double> iterations;
  void report(benchmark::State& state) {
    if (ms.empty()) return;
    state.counters["median_ms"] = quantile(ms, 0.5);
    state.counters["p99_ms"] = quantile(ms, 0.99);
    state.counters["max_ms"] = quantile(ms, 1.0);
    state.counters["median_cpu_ms"] = quantile(cpuMs, 0.5);
    state.counters["p99_cpu_ms"] = quantile(cpuMs, 0.99);
    double sum = 0.0;
    for (double i : iterations) sum += i;
    state.counters["mean_iter"] = sum / static_cast<double>(iterations.size());
    std::vector<double> it = iterations;
    std::sort(it.begin(), it.end());
    state.counters["max_iter"] = it.back();
    state.counters["solves"] = static_cast<double>(ms.size());
  }
};

PlanResult timedPlan(CorridorPlanner& planner, const CorridorProblem& problem, Samples& samples) {
  const double c0 = threadCpuMs();
  const auto t0 = std::chrono::steady_clock::now();
  PlanResult result = planner.plan(problem);
  const auto t1 = std::chrono::steady_clock::now();
  samples.cpuMs.push_back(threadCpuMs() - c0);
  samples.ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
  samples.iterations.push_back(result.iterations);
  return result;
}

void BM_CorridorCold(benchmark::State& state) {
  const auto scenario = makeRoadScenario(curvedTwoLaneWithLeader());
  PlannerOptions options;
  options.warmStart = false;
  CorridorPlanner planner({}, options);
  Samples samples;
  for (auto _ : state) {
    const PlanResult result = timedPlan(planner, scenario.problem, samples);
    if (!result.ok()) {
      state.SkipWithError(("cold solve failed: " + result.message).c_str());
      break;
    }
  }
  samples.report(state);
}

void BM_CorridorWarm(benchmark::State& state) {
  const auto scenario = makeRoadScenario(curvedTwoLaneWithLeader());
  CorridorProblem problem = scenario.problem;
  CorridorPlanner planner;
  Samples samples;
  PlanResult last = planner.plan(problem);
  int tick = 0;
  for (auto _ : state) {
    if (!last.ok()) {
      state.SkipWithError(("solve failed: " + last.message).c_str());
      break;
    }
    if (++tick % 40 == 0) {
      state.PauseTiming();
      problem = scenario.problem;
      planner.resetWarmStart();
      last = planner.plan(problem);
      state.ResumeTiming();
      continue;
    }
    const auto& next = last.trajectory->points[1];
    advanceScenario(problem, EgoState{next.position, next.heading, next.speed, next.acceleration,
                                      next.curvature, next.time});
    last = timedPlan(planner, problem, samples);
    if (!last.warmStarted) {
      state.SkipWithError("solve was not warm-started");
      break;
    }
  }
  samples.report(state);
}

}  // namespace

BENCHMARK(BM_CorridorCold)->Unit(benchmark::kMillisecond)->Iterations(200);
BENCHMARK(BM_CorridorWarm)->Unit(benchmark::kMillisecond)->Iterations(1000);

BENCHMARK_MAIN();
