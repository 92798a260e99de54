// The SMT proof (verifySmt: encoding, local screening, global queries, witness) on the
// random well-formed graphs of `arbiter export --example random:N` (seed 1), and on the
// paper's automated-driving graph. One iteration is one whole proof of Inv, I1-I5 and the
// witness; counters give the encoding's size and the seconds of its parts.

#include <benchmark/benchmark.h>

#include "arbiter/arbitration/describe.hpp"
#include "arbiter/examples/paper_graphs.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace v = arbiter::verification;

void prove(benchmark::State& state, const arb::GraphStructure& structure) {
  v::VerifyReport report;
  for (auto _ : state) {
    report = v::verifySmt(structure);
    if (!report.allHold()) state.SkipWithError("an invariant does not hold");
  }
  double screened = 0.0;
  for (const auto& r : report.results) {
    if (r.id == "I2" || r.id == "I2-witness") {
      state.counters[r.id == "I2" ? "I2_s" : "witness_s"] = r.seconds;
    } else {
      screened += r.seconds;
    }
  }
  state.counters["nodes"] = static_cast<double>(structure.size());
  state.counters["variables"] = static_cast<double>(report.variables);
  state.counters["assertions"] = static_cast<double>(report.assertions);
  state.counters["encode_s"] = report.encodeSeconds;
  state.counters["other_rows_s"] = screened;
}

void BM_VerifySmtRandom(benchmark::State& state) {
  prove(state, v::randomStructure(static_cast<std::size_t>(state.range(0)), 1));
}
BENCHMARK(BM_VerifySmtRandom)->Arg(40)->Arg(200)->Arg(2000)->Unit(benchmark::kMillisecond)->UseRealTime();
// About a minute per iteration: one repetition, whatever --benchmark_repetitions says.
BENCHMARK(BM_VerifySmtRandom)->Arg(20000)->Unit(benchmark::kSecond)->UseRealTime()->Iterations(1)->Repetitions(1);

// A violation is found as fast as a proof: plantedStructure's chain shadows the fallback. One
// iteration is the whole proof (every row) plus the replay of the counterexample in the kernel.
void BM_VerifySmtPlanted(benchmark::State& state) {
  const auto structure = v::plantedStructure(static_cast<std::size_t>(state.range(0)), 1);
  v::VerifyReport report;
  for (auto _ : state) {
    report = v::verifySmt(structure);
    bool shown = false;
    for (const auto& r : report.results) {
      if (r.id != "I2" || !r.counterexample) continue;
      // The run is kept: a range-for over a member of runReplay's temporary would dangle.
      const auto run = v::runReplay(v::replayOf(structure, r));
      for (const auto& violation : run.front().violations) {
        shown = shown || violation.invariant == "I2";
      }
    }
    if (!shown) state.SkipWithError("the planted violation was not found and replayed");
  }
  state.counters["nodes"] = static_cast<double>(structure.size());
  state.counters["I2_s"] = report.shadow.seconds;
}
BENCHMARK(BM_VerifySmtPlanted)->Arg(400)->Arg(2000)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_VerifySmtAutomatedDriving(benchmark::State& state) {
  prove(state, arb::describe(*arbiter::examples::automatedDrivingGraph()));
}
BENCHMARK(BM_VerifySmtAutomatedDriving)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
