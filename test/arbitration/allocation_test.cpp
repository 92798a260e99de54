// The hot-path promise of graph.hpp: after the first ticks, a tick of a graph with trivially
// copyable commands performs no heap allocation, trace on or off. (Figures: bench/arbitration.)

#include <gtest/gtest.h>

#include "alloc_counter.hpp"
#include "bench_graphs.hpp"

namespace arbiter::bench {
namespace {

void expectNoAllocations(const arb::GraphStructure& structure, bool trace) {
  arb::AbstractGraph graph(arb::buildAbstract(structure), arb::abstractVerifier(), arb::GraphOptions{.trace = trace});
  const auto rows = randomInputs(structure, 32, 11);
  for (std::size_t k = 0; k < rows.size(); ++k) graph.tick(rows[k], arb::Time{0.1 * static_cast<double>(k)});
  int decided = 0;
  const auto before = allocationCount();
  for (int round = 0; round < 10; ++round) {
    for (std::size_t k = 0; k < rows.size(); ++k) {
      decided += graph.tick(rows[k], arb::Time{10.0 + 0.1 * static_cast<double>(round * 32 + static_cast<int>(k))}) ? 1 : 0;
    }
  }
  const auto allocated = allocationCount() - before;
  EXPECT_EQ(allocated, 0u);
  EXPECT_EQ(decided, 320);  // well-formed: every tick decides (I1)
}

TEST(HotPath, PaperGraphTickAllocatesNothing) {
  expectNoAllocations(paperStructure(), true);
  expectNoAllocations(paperStructure(), false);
}

TEST(HotPath, RandomGraphTickAllocatesNothing) {
  expectNoAllocations(randomStructure(7), true);
  expectNoAllocations(randomStructure(7), false);
}

int* volatile keep = nullptr;  // volatile: the compiler may not elide the allocation below

TEST(HotPath, TheCounterCounts) {
  const auto before = allocationCount();
  keep = new int(3);
  EXPECT_EQ(allocationCount() - before, 1u);
  delete keep;
}

}  // namespace
}  // namespace arbiter::bench
