// I2's "not shadowed" clause, exact: on random small graphs (adversarial_graphs.hpp), for every
// class of states satisfying Inv, the analysis (shadow.hpp) and the SMT engine must say what
// an exhaustive search through the real kernel says (properties/fallback_search.hpp): some
// inputs select the fallback, or none do.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include "adversarial_graphs.hpp"
#include "arbiter/properties/properties.hpp"
#include "graph_text.hpp"
#include "arbiter/properties/fallback_search.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/shadow.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ver = arbiter::verification;
namespace props = arbiter::properties;
using Result = props::FallbackSearch::Result;

/// The brute-force verdict per class; states of a class get random `since` values (the
/// verdict must not depend on them: time is an input).
std::vector<bool> bruteForce(const arb::GraphStructure& s, const ver::ShadowAnalysis& a, std::int32_t fallback) {
  std::vector<bool> selectable;
  for (const auto& c : ver::stateClasses(s)) {
    auto state = a.stateOf(c);
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (state.activeOption[i] >= 0) state.activeSince[i] = 0.5 * *rc::gen::inRange(0, 7);
    }
    const auto r = props::searchFallbackInputs(s, state, fallback, 400000);
    RC_PRE(r.result != Result::TooLarge);
    selectable.push_back(r.result == Result::Found);
  }
  return selectable;
}

RC_GTEST_PROP(ShadowExact, AnalysisEqualsBruteForceInEveryStateClass, ()) {
  const auto s = *arbiter::test::genAdversarialGraph();
  const auto fallback = ver::fallbackOf(s);
  RC_PRE(fallback >= 0);
  const ver::ShadowAnalysis a(s, fallback);
  const auto classes = ver::stateClasses(s);
  const auto brute = bruteForce(s, a, fallback);
  for (std::size_t k = 0; k < classes.size(); ++k) {
    RC_ASSERT_FALSE(a.canSelectFallback(classes[k]) != brute[k]);
  }
  RC_ASSERT(a.verdict().shadowed == (std::find(brute.begin(), brute.end(), false) != brute.end()));
  RC_TAG(a.verdict().shadowed ? "shadowed" : "not shadowed", classes.size() - 1);
}

RC_GTEST_PROP(ShadowExact, SmtVerdictEqualsBruteForce, ()) {
  const auto s = *arbiter::test::genAdversarialGraph();
  const auto fallback = ver::fallbackOf(s);
  RC_PRE(fallback >= 0);
  const ver::ShadowAnalysis a(s, fallback);
  const auto brute = bruteForce(s, a, fallback);
  const bool notShadowed = std::find(brute.begin(), brute.end(), false) == brute.end();
  const auto report = ver::verifySmt(s, {.shrink = false});
  RC_ASSERT(report.shadow.verdict == (notShadowed ? ver::CheckResult::Verdict::Holds : ver::CheckResult::Verdict::Violated));
  RC_TAG(notShadowed ? "not shadowed" : "shadowed");
}

/// The property I2_FallbackNotShadowed of `arbiter properties --graph` on one graph.
bool notShadowedProperty(const arb::GraphStructure& s) {
  props::Scope scope;
  scope.graph = s;
  const auto* property = props::findProperty("I2_FallbackNotShadowed");
  return rc::check("I2_FallbackNotShadowed", [&] { property->check(scope); });
}

TEST(ShadowExact, ThePropertyAcceptsInputsThatAbortASequence) {
  // From the state "sequence at B", B committed and rejected aborts the sequence (Q4) and
  // SafeStop is selected; the hostile inputs (nothing committed) would advance it to LR.
  EXPECT_TRUE(notShadowedProperty(arbiter::test::graph("P(A, S(B, LR!), SafeStop!)")));
  EXPECT_TRUE(notShadowedProperty(arbiter::test::graph("P(A, C(c1, LR!), SafeStop!)")));  // NaN is an input
}

TEST(ShadowExact, ThePropertyFindsATrapBehindASequence) {
  EXPECT_FALSE(notShadowedProperty(arbiter::test::graph("P(A, S(Enter, P(X, LR!)), SafeStop!)")));
  EXPECT_FALSE(notShadowedProperty(arbiter::test::graph("P(A, C[finite](c1, LR!), SafeStop!)")));
}

}  // namespace
