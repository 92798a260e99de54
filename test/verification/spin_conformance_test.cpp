// Conformance of the Promela model to the kernel (docs/verification.md, "SPIN"): for random
// graphs, random states satisfying Inv and random input tables, SPIN's simulation of the model
// with the table makes the same decision and reaches the same state as the real kernel, tick
// by tick. Random arbitrators are replaced by priority ones (the model does not implement the
// generator, R1) and dwell times are zero (a table carries no time, K4).

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <limits>

#include "arbiter/properties/generators.hpp"
#include "arbiter/verification/promela.hpp"

namespace arbiter::verification {
namespace {

namespace arb = arbiter::arbitration;
namespace fs = std::filesystem;

// Values both sides compare exactly: quarters, and no infinities (the model clamps them).
double exact(double cost) {
  if (std::isnan(cost)) return cost;
  if (std::isinf(cost)) return cost > 0 ? 1000.0 : -1000.0;
  return std::round(cost * 4.0) / 4.0;
}

arb::GraphStructure simulable(arb::GraphStructure s) {
  for (auto& n : s) {
    if (n.kind == arb::NodeKind::Random) n.kind = arb::NodeKind::Priority;
    n.minDwell = 0.0;
    n.hysteresis = exact(n.hysteresis);
  }
  return s;
}

RC_GTEST_PROP(SpinConformance, SimulationMatchesTheKernelTickByTick, ()) {
  if (std::system("command -v spin > /dev/null 2>&1") != 0) RC_DISCARD("spin is not installed");
  properties::ShapeConfig shape;
  shape.maxDepth = 3;
  shape.maxWidth = 4;
  shape.maxNodes = 14;
  shape.allowRandom = false;
  const auto structure = simulable(*properties::genGraphStructure(shape));
  auto state = *properties::genInvState(structure);
  auto table = *properties::genTicks(structure, 6);
  for (auto& row : table) {
    for (auto& v : row.nodes) {
      // A throwing estimator and a NaN estimate are one input to the model (K2: the option
      // fails either way); the table has no column for the throw.
      if (v.costThrows) v.cost = std::numeric_limits<double>::quiet_NaN();
      v.costThrows = false;
      v.cost = exact(v.cost);
    }
  }

  PromelaOptions options;
  options.table = table;
  options.initialState = state;
  const auto model = toPromela(structure, options);
  const auto dir = fs::temp_directory_path() / ("arbiter-spin-conformance-" + std::to_string(::getpid()));
  const auto ticks = simulate(model, dir.string());
  RC_ASSERT(ticks.size() == table.size());

  arb::AbstractGraph graph(arb::buildAbstract(structure), arb::abstractVerifier());
  graph.restore(state);
  for (std::size_t k = 0; k < table.size(); ++k) {
    const auto before = graph.state();
    RC_ASSERT(ticks[k].before.rootInControl == before.rootInControl);
    RC_ASSERT(ticks[k].before.activeOption == before.activeOption);
    const auto decision = graph.tick(table[k], arb::Time{properties::tickTime(k, properties::kRestoredStart)});
    RC_ASSERT(ticks[k].winner == decision.leaf);
  }
}

}  // namespace
}  // namespace arbiter::verification
