// A fixed number of kernel ticks, for callgrind: instruction counts do not depend on what else
// runs on the machine, so they compare versions of the kernel where timings are noisy.
//
//   valgrind --tool=callgrind --toggle-collect='arbiter::arbitration::Graph*::tick*'
//            build/bin/arbitration_tick_profile paper off 10000
//
// Instructions per tick = the collected Ir / the tick count. Same graphs and input rows as
// tick_bench.cpp (64 rows, seed 7, 64 warm-up ticks, 0.1 s apart).

#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "bench_graphs.hpp"

namespace {

namespace arb = arbiter::arbitration;

int usage() {
  std::fputs("usage: arbitration_tick_profile paper|random200|random2000 on|off TICKS\n", stderr);
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) return usage();
  const std::string_view which = argv[1];
  const std::string_view trace = argv[2];
  char* end = nullptr;
  const long ticks = std::strtol(argv[3], &end, 10);
  if (*end != '\0' || ticks <= 0 || (trace != "on" && trace != "off")) return usage();
  arb::GraphStructure structure;
  if (which == "paper") structure = arbiter::bench::paperStructure();
  else if (which == "random200") structure = arbiter::bench::randomStructure(2026);
  else if (which == "random2000") structure = arbiter::bench::randomStructure2000(2026);
  else return usage();

  arb::AbstractGraph graph(arb::buildAbstract(structure), arb::abstractVerifier(), arb::GraphOptions{.trace = trace == "on"});
  const auto rows = arbiter::bench::randomInputs(structure, 64, 7);
  for (std::size_t k = 0; k < rows.size(); ++k) graph.tick(rows[k], arb::Time{0.1 * static_cast<double>(k)});
  long decided = 0;
  double now = 10.0;
  for (long n = 0; n < ticks; ++n) {
    decided += graph.tick(rows[static_cast<std::size_t>(n) % rows.size()], arb::Time{now}) ? 1 : 0;
    now += 0.1;
  }
  std::printf("%ld ticks, %ld decided\n", ticks, decided);
  return decided == ticks ? 0 : 1;
}
