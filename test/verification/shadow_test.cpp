// I2's "not shadowed" clause (docs/semantics.md, section 11) on graphs whose verdict is derived
// by hand from the rules; each case says why. The analysis (shadow.hpp) must match, and its
// witnesses must select the fallback in the real kernel.

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/shadow.hpp"
#include "arbiter/verification/smt.hpp"
#include "adversarial_examples.hpp"
#include "arbiter/verification/format.hpp"
#include "graph_text.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ver = arbiter::verification;
using arbiter::test::graph;
using arbiter::test::nodeNamed;
using Verdict = ver::CheckResult::Verdict;

ver::ShadowVerdict verdictOf(const arb::GraphStructure& s) { return ver::ShadowAnalysis(s, ver::fallbackOf(s)).verdict(); }

/// Every state class that is not shadowed has a witness, and the kernel selects F with it.
void witnessesSelectTheFallbackInTheKernel(const arb::GraphStructure& s) {
  const auto fallback = ver::fallbackOf(s);
  const ver::ShadowAnalysis a(s, fallback);
  std::vector<ver::StateClass> classes{{}};
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i].kind == arb::NodeKind::Behavior) classes.push_back({static_cast<std::int32_t>(i)});
  }
  for (const auto& c : classes) {
    SCOPED_TRACE(a.describe(c));
    const auto w = a.witness(c);
    ASSERT_EQ(w.has_value(), a.canSelectFallback(c));
    if (!w) continue;
    arb::AbstractGraph g(ver::buildReplayGraph(s), arb::abstractVerifier());
    g.restore(a.stateOf(c));
    const auto d = g.tick(w->inputs, arb::Time{w->time});
    EXPECT_EQ(d.leaf, fallback);
    EXPECT_FALSE(g.trace().anyContractViolation()) << "a witness must keep the declared contracts";
  }
}

struct Case {
  const char* graph;
  bool shadowed;
  const char* why;
};

void PrintTo(const Case& c, std::ostream* os) { *os << c.graph; }

class HandDerived : public ::testing::TestWithParam<Case> {};

TEST_P(HandDerived, VerdictAndWitnesses) {
  const auto s = graph(GetParam().graph);
  const auto v = verdictOf(s);
  EXPECT_EQ(v.shadowed, GetParam().shadowed) << GetParam().why << "\n" << v.why;
  witnessesSelectTheFallbackInTheKernel(s);
}

TEST_P(HandDerived, TheSmtEngineAgreesAndItsCounterexampleReplays) {
  const auto s = graph(GetParam().graph);
  const auto report = ver::verifySmt(s);
  EXPECT_EQ(report.shadow.verdict, GetParam().shadowed ? Verdict::Violated : Verdict::Holds)
      << GetParam().why << "\n" << report.shadow.detail;
  const auto i2 = std::find_if(report.results.begin(), report.results.end(), [](const auto& r) { return r.id == "I2"; });
  ASSERT_NE(i2, report.results.end());
  if (!GetParam().shadowed || i2->verdict != Verdict::Violated) return;
  // The counterexample's state is one from which no inputs select F; the kernel, run on the
  // recorded (hostile) inputs, shows the option that decides instead, and the run-time check
  // names I2.
  ASSERT_TRUE(i2->counterexample);
  const auto run = ver::runReplay(ver::replayOf(s, *i2));
  ASSERT_EQ(run.size(), 1u);
  EXPECT_NE(run[0].trace.selectedLeaf, ver::fallbackOf(s));
  bool shown = false;
  for (const auto& x : run[0].violations) shown = shown || x.invariant == "I2";
  EXPECT_TRUE(shown) << run[0].trace.summary.str();
}

INSTANTIATE_TEST_SUITE_P(
    Shadow, HandDerived,
    ::testing::Values(
        Case{"P(A, LR!, F!)", true, "a last resort before F is applicable and accepted in every tick (P1)"},
        Case{"P(A, ~LR!, F!)", true, "flags do not matter: P1 scans in order"},
        Case{"P(A, P(s1, LR!), F!)", true, "a sub-priority with a last resort always decides"},
        Case{"P(A, R(X, LR!), F!)", true, "a random arbitrator redraws until LR (R3): it always decides"},
        Case{"P(A, S(LR!, B), F!)", true, "from the initial state the sequence is entered through LR (Q2)"},
        Case{"P(A, S(B, LR!), F!)", false,
             "at step B: B committed and rejected makes the sequence abort (Q4); elsewhere it is not entered"},
        Case{"P(A, S(Enter, P(X, LR!)), F!)", true,
             "at step 2 the step's commitment (A2: LR applicable) holds, so the sequence stays (Q3)"},
        Case{"P(A, C(c1, LR!), F!)", false, "LR's estimate may be NaN (K2): costs are inputs"},
        Case{"P(A, C[finite](c1, LR!), F!)", true, "with C5 every candidate is costed: LR decides"},
        Case{"P(A, C[d=2](c1, LR!), F!)", false, "a later tick ends the dwell (K4), then LR's estimate may be NaN"},
        Case{"P(A, C[d=2,finite](c1, LR!), F!)", true, "finite costs: LR is always costed"},
        Case{"P(A, X{inv,trusted}, F!)", false, "X may throw (no noThrow): its command fails"},
        Case{"P(A, X{inv,nothrow}, F!)", false, "X is verified (not trusted): the verifier may reject"},
        Case{"P(A, X{trusted,nothrow}, F!)", false, "X need not be invocable"},
        Case{"P(A, P(X{inv}, Y{trusted,nothrow}), F!)", false, "no single option is both sure to apply and to be accepted"},
        Case{"P(LR!, F!)", true, "from the initial state LR decides"},
        Case{"P(A, B, F!)", false, "nothing can hold F off"},
        Case{"P(A, R(C1, F!))", false, "the nested F is drawn when C1 fails: the only candidate"},
        Case{"P(A, R(LR!, F!))", true, "the random arbitrator may draw LR (every draw counts)"},
        Case{"P(A, P(C1, F!))", false, "C1 not invocable: the nested priority selects F"},
        Case{"P(A, P(LR!, F!))", true, "the nested priority prefers LR"},
        Case{"P(A, S(X, P(Y, LR!)), S(Z, W), F!)", true, "trap at the second step of the first sequence"},
        Case{"P(A, S(X, S(Y, P(Z, LR!))), F!)", true, "a trap two steps deep"},
        Case{"P(A, ~S(X, P(Y, LR!)), F!)", true, "interruptable or not, the sequence decides from step 2"},
        Case{"P(A, C(P(X, LR!), Y), F!)", true,
             "the priority in control is committed (A2) and held (A4): its cost is never asked"},
        Case{"P(A, C(~P(X, LR!), Y), F!)", false, "interruptable: not held, so its estimate may be NaN"},
        Case{"P(A, R(~P(X, LR!), Y), F!)", true, "random: a candidate that cannot fail is drawn eventually (R3)"},
        Case{"P(A, S(X, P(Y, LR{inv,trusted})), F!)", false, "near miss: LR may throw"},
        Case{"P(~A, S(B{never}, LR!), F!)", true,
             "B never commits: at step B the sequence advances to LR (A2: next step invocable)"},
        Case{"P(A, S(B, LR!, C), F!)", false,
             "at step LR: LR not committed and C invocable, C rejected, aborts (Q4); at B or C: the step committed "
             "and rejected aborts; not in control: B not invocable"},
        Case{"P(S(LR!), F!)", true, "a one-step sequence of a last resort"},
        Case{"P(A, F{inv,trusted,nothrow,never})", false, "a fallback that never commits is still selected"}));

}  // namespace

namespace {

const std::filesystem::path kGraphs = std::filesystem::path(ARBITER_SOURCE_DIR) / "examples" / "graphs";

TEST(AdversarialExamples, FilesAreTheGraphsAndTheVerdictsHold) {
  const bool update = std::getenv("ARBITER_UPDATE_EXAMPLES") != nullptr;
  for (const auto& g : arbiter::test::adversarialExamples()) {
    SCOPED_TRACE(g.file + ": " + g.why);
    const auto path = kGraphs / g.file;
    const auto text = ver::writeGraph(g.structure);
    if (update) std::ofstream(path, std::ios::binary) << text;
    ASSERT_TRUE(std::filesystem::exists(path)) << "run with ARBITER_UPDATE_EXAMPLES=1 to write it";
    EXPECT_EQ(ver::readText(path), text) << "regenerate with ARBITER_UPDATE_EXAMPLES=1";
    const auto report = ver::verifySmt(g.structure);
    EXPECT_EQ(report.shadow.verdict, g.shadowed ? Verdict::Violated : Verdict::Holds) << report.shadow.detail;
    std::vector<std::string> found;
    for (const auto& f : ver::lint(g.structure)) found.push_back(f.id);
    for (const auto& id : g.lint) EXPECT_NE(std::find(found.begin(), found.end(), id), found.end()) << id;
    if (!g.shadowed) {
      EXPECT_EQ(std::find(found.begin(), found.end(), "L002"), found.end());
    }
  }
}

}  // namespace
