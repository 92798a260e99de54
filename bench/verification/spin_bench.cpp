// SPIN on the paper's automated-driving graph, compositionally (one model per arbitrator):
// the whole check, and one arbitrator model as its option count grows. Each iteration runs
// spin -a, the C compiler and pan for every property, so iterations are few and slow.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <string>

#include "arbiter/examples/paper_graphs.hpp"
#include "arbiter/verification/promela.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace v = arbiter::verification;

std::string workDir(const std::string& name) {
  return (std::filesystem::temp_directory_path() / ("arbiter-spin-bench-" + name)).string();
}

void report(benchmark::State& state, const v::SpinVerification& result) {
  std::uint64_t states = 0, transitions = 0;
  for (const auto& m : result.models) {
    for (const auto& r : m.results) {
      states += r.states;
      transitions += r.transitions;
      if (!r.passed) state.SkipWithError(("property failed: " + m.name + " " + r.property).c_str());
    }
  }
  state.counters["models"] = static_cast<double>(result.models.size());
  state.counters["states"] = static_cast<double>(states);
  state.counters["transitions"] = static_cast<double>(transitions);
}

void BM_SpinAutomatedDrivingCompositional(benchmark::State& state) {
  const auto structure = arb::describe(*arbiter::examples::automatedDrivingGraph());
  for (auto _ : state) {
    const auto result = v::verifyWithSpin(structure, true, {workDir("ad"), 300, 18});
    report(state, result);
  }
}
BENCHMARK(BM_SpinAutomatedDrivingCompositional)->Unit(benchmark::kSecond)->Iterations(1)->UseRealTime();

// A cost arbitrator (the heaviest scheme: every applicable option is evaluated) over n free
// options plus a priority root with SafeStop, checked as the cost arbitrator's model.
void BM_SpinCostArbitratorByOptions(benchmark::State& state) {
  const auto n = static_cast<int>(state.range(0));
  using namespace arbiter::examples;
  auto cost = std::make_shared<arb::CostArbitrator<ScriptedWorld, ManeuverCommand>>("Cost", urbanCostEstimator(),
                                                                                     arb::CostSettings{1.0, arb::Time{0.0}});
  for (int k = 0; k < n; ++k) cost->addOption(scripted("B" + std::to_string(k)), k % 2 ? kInterruptable : arb::OptionFlags{});
  const auto structure = v::isolateArbitrator(arb::describe(*cost), 0);
  v::PromelaOptions options;
  options.freeOptions = true;
  options.checkRootInvariants = false;
  const auto model = v::toPromela(structure, options);
  for (auto _ : state) {
    const auto results = v::runSpin(model, {workDir("cost-" + std::to_string(n)), 300, 18});
    v::SpinVerification wrapped;
    v::SpinModelReport m;
    m.name = "Cost";
    m.options = static_cast<std::size_t>(n);
    m.results = results;
    wrapped.models.push_back(std::move(m));
    report(state, wrapped);
  }
}
BENCHMARK(BM_SpinCostArbitratorByOptions)->ArgName("options")->DenseRange(2, 6, 2)->Unit(benchmark::kSecond)
    ->Iterations(1)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
