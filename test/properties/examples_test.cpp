// The properties on fixed graphs (the paper's two graphs) with random condition traces: what a
// user does with `arbiter properties --graph`, as GTest properties. Plus documented corner
// cases of the semantics found while writing the properties.
#include <gtest/gtest.h>
#include <rapidcheck/gtest.h>

#include "arbiter/properties/properties.hpp"
#include "arbiter/properties/runner.hpp"
#include "shadowed_fallback.hpp"

namespace arb = arbiter::arbitration;
namespace props = arbiter::properties;

namespace {

void checkAll(const char* graph) {
  props::Scope scope;
  scope.graph = props::builtInGraph(graph);
  RC_ASSERT(scope.graph.has_value());
  scope.maxTicks = 20;
  const auto which = *rc::gen::inRange<std::size_t>(0, props::allProperties().size());
  props::allProperties()[which].check(scope);
}

}  // namespace

RC_GTEST_PROP(ExampleGraphs, ExperimentGraph, ()) { checkAll("experiment"); }
RC_GTEST_PROP(ExampleGraphs, AutomatedDrivingGraph, ()) { checkAll("automated-driving"); }

// docs/semantics.md, I2: an *interruptable* last resort before F shadows F as well, since P1
// takes the first applicable accepted option whatever its flags.
TEST(SemanticsNotes, InterruptableLastResortShadowsTheFallback) {
  const auto s = arbiter::properties::testing::shadowedFallback();
  arb::validateStructure(s);
  arb::AbstractGraph graph(arb::buildAbstract(s), arb::abstractVerifier());
  // The most hostile inputs the contracts allow: b1 is still invocable and trusted.
  arb::LeafInputs rejected;
  rejected.accepted = false;
  arb::AbstractInputs hostile{std::vector<arb::LeafInputs>(3, rejected)};
  props::enforceContracts(s, hostile);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(graph.tick(hostile, arb::Time{static_cast<double>(t)}).leaf, 1);
}
