// Conformance of the SMT encoding to the kernel: for random graphs, random states satisfying
// Inv and random input rows, the real kernel's tick and the encoding evaluated on the same
// concrete inputs give the same decision and the same next state. And the kill check: an
// encoding with one kernel rule changed is caught by the same comparison.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <sstream>

#include "arbiter/properties/generators.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace prop = arbiter::properties;
namespace ver = arbiter::verification;

struct Case {
  arb::GraphStructure structure;
  arb::GraphState state;
  arb::AbstractInputs inputs;
  double time = 0.0;
};

void showValue(const Case& c, std::ostream& os) {
  os << "graph:\n" << prop::showStructure(c.structure) << "\nstate: " << prop::showState(c.state)
     << "\ninputs: " << prop::showInputs(c.inputs) << "\ntime: " << c.time << "\n";
}

prop::ShapeConfig defaultShape() {
  prop::ShapeConfig shape;
  shape.maxNodes = 14;
  shape.maxDepth = 4;
  shape.maxWidth = 4;
  return shape;
}

rc::Gen<Case> genCase(prop::ShapeConfig shape = defaultShape()) {
  return rc::gen::exec([shape] {
    Case c;
    c.structure = *prop::genGraphStructure(shape);
    c.state = *prop::genInvState(c.structure);
    c.inputs = *prop::genInputs(c.structure, shape);
    // Arbitrators' entries carry the cost of the arbitrator as an option of a cost parent; give
    // half of the rows spread-out costs, so that hysteresis margins and ties matter.
    const bool spread = *rc::gen::arbitrary<bool>();
    for (std::size_t i = 0; i < c.structure.size(); ++i) {
      if (c.structure[i].kind != arb::NodeKind::Behavior || spread) {
        c.inputs.nodes[i].cost = *rc::gen::element(0.0, 1.0, 2.0, 3.0, -1.0, 0.5);
      }
    }
    // Whole seconds, before and after the states' activeSince, so the dwell test (K4) is exact.
    c.time = static_cast<double>(*rc::gen::inRange(0, 13));
    return c;
  });
}

/// "" when the kernel and the encoding agree, else what differs.
std::string compare(const Case& c, ver::Mutation mutation) {
  arb::AbstractGraph graph(ver::buildReplayGraph(c.structure), arb::abstractVerifier());
  graph.restore(c.state);
  const auto decision = graph.tick(c.inputs, arb::Time{c.time});
  const auto& trace = graph.trace();
  const auto after = graph.state();
  std::vector<std::int32_t> picks(c.structure.size(), -1);
  for (std::size_t i = 0; i < c.structure.size(); ++i) {
    if (trace.nodes[i].selection == arb::Selection::RandomDraw) picks[i] = trace.nodes[i].selectedOption;
  }
  const auto enc = ver::evaluateEncoding(c.structure, c.state, c.inputs, c.time, picks, mutation);
  std::ostringstream diff;
  if (!enc.satisfiable) return "the encoding admits no run with the kernel's random draws";
  if (enc.decided != decision.decided()) diff << "decided: kernel " << decision.decided() << ", encoding " << enc.decided << "; ";
  if (enc.leaf != decision.leaf) diff << "leaf: kernel " << decision.leaf << ", encoding " << enc.leaf << "; ";
  if (enc.next.rootInControl != after.rootInControl) diff << "rootInControl differs; ";
  for (std::size_t i = 0; i < c.structure.size(); ++i) {
    if (c.structure[i].kind == arb::NodeKind::Behavior) continue;
    if (enc.next.activeOption[i] != after.activeOption[i]) {
      diff << "active(" << c.structure[i].name << "): kernel " << after.activeOption[i] << ", encoding "
           << enc.next.activeOption[i] << "; ";
    }
    if (enc.next.activeSince[i] != after.activeSince[i]) {
      diff << "since(" << c.structure[i].name << "): kernel " << after.activeSince[i] << ", encoding "
           << enc.next.activeSince[i] << "; ";
    }
    // The arbitrators on the kernel's path were evaluated: their selections must agree.
    if (after.activeOption[i] >= 0 && enc.selected[i] != trace.nodes[i].selectedOption) {
      diff << "selected(" << c.structure[i].name << ") differs; ";
    }
  }
  return diff.str();
}

RC_GTEST_PROP(Conformance, KernelTickEqualsEncoding, ()) {
  const auto c = *genCase();
  const auto diff = compare(c, ver::Mutation::None);
  RC_ASSERT(diff == std::string());
}

// Wide arbitrators: the encoding's balanced trees (at most one active option, the priority
// prefix "an earlier candidate") over more options than the default shape has.
RC_GTEST_PROP(Conformance, WideArbitratorsTickEqualsEncoding, ()) {
  auto shape = defaultShape();
  shape.maxNodes = 30;
  shape.maxDepth = 3;
  shape.maxWidth = 11;
  const auto c = *genCase(shape);
  const auto diff = compare(c, ver::Mutation::None);
  RC_ASSERT(diff == std::string());
}

// Kill check: each mutant must be told apart from the kernel by the conformance comparison.
class KillCheck : public ::testing::TestWithParam<ver::Mutation> {};

TEST_P(KillCheck, MutatedEncodingIsCaught) {
  const auto mutation = GetParam();
  bool caught = false;
  const auto result = rc::check("mutant agrees with the kernel", [&] {
    // Graphs made mostly of the scheme the mutant concerns, so a few hundred cases suffice.
    auto shape = defaultShape();
    shape.branchPerMille = 800;
    shape.allowRandom = false;
    shape.allowFaults = false;
    if (mutation == ver::Mutation::IgnoreHysteresis) shape.allowSequence = false;
    if (mutation == ver::Mutation::SequenceNoAdvance) shape.allowCost = false;
    auto c = *genCase(shape);
    // After every dwell time (activeSince <= 10, minDwell <= 3), so hysteresis decides.
    if (mutation == ver::Mutation::IgnoreHysteresis) {
      c.time = 13.0;
      // Directed: an active cost arbitrator's option is displaceable (interruptable, invocable,
      // cost 1), and its other options are invocable and cheaper by half the margin.
      for (std::size_t a = 0; a < c.structure.size(); ++a) {
        const auto& info = c.structure[a];
        if (info.kind != arb::NodeKind::Cost || c.state.activeOption[a] < 0) continue;
        for (std::size_t k = 0; k < info.children.size(); ++k) {
          const auto o = static_cast<std::size_t>(info.children[k]);
          const bool active = static_cast<std::int32_t>(k) == c.state.activeOption[a];
          if (active) c.structure[o].flags = arb::OptionFlag::Interruptable;
          if (c.structure[o].kind == arb::NodeKind::Behavior) c.inputs.nodes[o].invocation = true;
          c.inputs.nodes[o].cost = active ? 1.0 : 1.0 - info.hysteresis / 2.0;
        }
      }
    }
    const bool agrees = compare(c, mutation).empty();
    if (!agrees) caught = true;
    RC_ASSERT(agrees);
  });
  EXPECT_FALSE(result);
  EXPECT_TRUE(caught);
}

INSTANTIATE_TEST_SUITE_P(Mutants, KillCheck,
                         ::testing::Values(ver::Mutation::IgnoreCommitment, ver::Mutation::IgnoreHysteresis,
                                           ver::Mutation::SequenceNoAdvance, ver::Mutation::SelectUnverified,
                                           ver::Mutation::NoHold, ver::Mutation::PriorityEveryCandidate));

}  // namespace
