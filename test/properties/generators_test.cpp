// The generators themselves: every structure is valid, every state satisfies Inv (the kernel's
// restore accepts it), inputs respect declared contracts, shapes cover what they promise.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "arbiter/properties/generators.hpp"

namespace arb = arbiter::arbitration;
namespace props = arbiter::properties;

RC_GTEST_PROP(Generators, StructuresAreValid, ()) {
  const auto s = *props::genGraphStructure();
  arb::validateStructure(s);
  RC_ASSERT(!s.empty());
  int maxDepth = 0;
  for (const auto& n : s) maxDepth = std::max(maxDepth, n.depth);
  RC_ASSERT(maxDepth <= 5);
  RC_ASSERT(s.size() <= 40u);
  RC_CLASSIFY(s.size() > 10, "more than 10 nodes");
  RC_CLASSIFY(maxDepth >= 3, "depth >= 3");
}

RC_GTEST_PROP(Generators, WellFormedStructures, ()) {
  props::ShapeConfig shape;
  shape.wellFormed = true;
  const auto s = *props::genGraphStructure(shape);
  arb::validateStructure(s);
  RC_ASSERT(props::isWellFormed(s));
}

RC_GTEST_PROP(Generators, InvStatesAreAcceptedByRestore, ()) {
  const auto s = *props::genGraphStructure();
  const auto state = *props::genInvState(s);
  arb::AbstractGraph graph(arb::buildAbstract(s), arb::abstractVerifier());
  graph.restore(state);
  RC_ASSERT(graph.state() == state);
}

RC_GTEST_PROP(Generators, InputsRespectContracts, ()) {
  const auto s = *props::genGraphStructure();
  const auto ticks = *props::genTicks(s, 5);
  RC_ASSERT(!ticks.empty());
  for (const auto& row : ticks) {
    RC_ASSERT(row.nodes.size() == s.size());
    for (std::size_t i = 0; i < s.size(); ++i) {
      const auto& c = s[i].contracts;
      const auto& v = row.nodes[i];
      if (c.alwaysInvocable) RC_ASSERT(v.invocation);
      if (c.neverCommits) RC_ASSERT(!v.commitment);
      if (c.noThrow) RC_ASSERT(v.fault == arb::Fault::None);
    }
  }
}
