#pragma once
// Graphs and inputs for the kernel's benchmark and its allocation test: the paper's full
// automated-driving graph and random graphs of 200 and 2,000 behaviors, all as abstract graphs
// (behaviors that only read their answers from the tick's input row, the cheapest possible
// behaviors).

#include <cstdint>
#include <random>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/examples/paper_graphs.hpp"

namespace arbiter::bench {

namespace arb = arbiter::arbitration;

inline arb::GraphStructure paperStructure() { return arb::describe(*examples::automatedDrivingGraph()); }

/// Root priority over `groups` groups, each an arbitrator of a random kind over `mids`
/// arbitrators of random kinds over `leaves` behaviors each, then a last-resort fallback. The
/// defaults give 8 x 5 x 5 = 200 behaviors.
inline arb::GraphStructure randomStructure(std::uint32_t seed, int groups = 8, int mids = 5, int leaves = 5) {
  std::mt19937 rng(seed);
  const auto pickKind = [&] {
    constexpr arb::NodeKind kinds[] = {arb::NodeKind::Priority, arb::NodeKind::Sequence, arb::NodeKind::Random,
                                       arb::NodeKind::Cost};
    return kinds[rng() % 4];
  };
  arb::GraphStructure s;
  const auto add = [&](std::string name, arb::NodeKind kind, std::int32_t parent) {
    arb::NodeInfo n;
    n.name = std::move(name);
    n.kind = kind;
    n.parent = parent;
    n.depth = parent < 0 ? 0 : s[static_cast<std::size_t>(parent)].depth + 1;
    if (parent >= 0) {
      auto& p = s[static_cast<std::size_t>(parent)];
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      p.children.push_back(static_cast<std::int32_t>(s.size()));
      if (p.kind != arb::NodeKind::Sequence && rng() % 2 == 0) n.flags = arb::OptionFlag::Interruptable;
      n.weight = 1.0 + static_cast<double>(rng() % 4);
    }
    if (kind == arb::NodeKind::Cost) n.hysteresis = 0.5;
    if (kind == arb::NodeKind::Random) n.seed = rng();
    s.push_back(std::move(n));
    return static_cast<std::int32_t>(s.size() - 1);
  };
  const auto root = add("Root", arb::NodeKind::Priority, -1);
  int leaf = 0;
  for (int g = 0; g < groups; ++g) {
    const auto group = add("G" + std::to_string(g), pickKind(), root);
    for (int m = 0; m < mids; ++m) {
      const auto mid = add("G" + std::to_string(g) + "M" + std::to_string(m), pickKind(), group);
      for (int b = 0; b < leaves; ++b) add("B" + std::to_string(leaf++), arb::NodeKind::Behavior, mid);
    }
  }
  const auto fallback = add("SafeStop", arb::NodeKind::Behavior, root);
  s[static_cast<std::size_t>(fallback)].contracts = arb::Contracts::lastResort();
  return s;
}

/// 2,000 behaviors: 20 groups of 10 arbitrators over 10 behaviors each (2,222 nodes).
inline arb::GraphStructure randomStructure2000(std::uint32_t seed) { return randomStructure(seed, 20, 10, 10); }

/// `count` input rows with random conditions, verdicts and costs (seeded).
inline std::vector<arb::AbstractInputs> randomInputs(const arb::GraphStructure& s, std::size_t count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::vector<arb::AbstractInputs> rows(count);
  for (auto& row : rows) {
    row.nodes.resize(s.size());
    for (auto& v : row.nodes) {
      v.invocation = rng() % 3 != 0;
      v.commitment = rng() % 2 == 0;
      v.accepted = rng() % 8 != 0;
      v.cost = static_cast<double>(rng() % 100) / 10.0;
    }
  }
  return rows;
}

}  // namespace arbiter::bench
