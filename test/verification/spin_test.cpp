// The Promela model and SPIN (docs/verification.md, "SPIN"): the paper's graphs pass, broken
// graphs fail with the invariant they break and a trail that replays in the real kernel, and a
// deliberately wrong model is caught by comparing it with the kernel.

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include "arbiter/examples/paper_graphs.hpp"
#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/replay.hpp"
#include "graph_text.hpp"

namespace arbiter::verification {
namespace {

namespace arb = arbiter::arbitration;
namespace fs = std::filesystem;

bool haveSpin() { return std::system("command -v spin > /dev/null 2>&1 && command -v cc > /dev/null 2>&1") == 0; }

std::string workDir(const std::string& name) {
  const auto dir = fs::temp_directory_path() / ("arbiter-spin-test-" + std::to_string(::getpid())) / name;
  fs::create_directories(dir);
  return dir.string();
}

arb::GraphStructure experiment() { return arb::describe(*examples::experimentGraph()); }

const SpinResult& result(const SpinVerification& v, const std::string& property, std::int32_t node = 0) {
  for (const auto& m : v.models) {
    if (m.node != node) continue;
    for (const auto& r : m.results) {
      if (r.property == property) return r;
    }
  }
  throw std::runtime_error("no result for " + property);
}

// Removes the root's last option (SafeStop) from a structure.
arb::GraphStructure withoutFallback(arb::GraphStructure s) {
  s[0].children.pop_back();
  s.pop_back();
  return s;
}

void expectTrailReplays(const arb::GraphStructure& s, const SpinResult& r) {
  ASSERT_FALSE(r.trail.empty()) << r.property << ": no trail";
  const auto kernel = replayInKernel(s, r.trail);
  ASSERT_EQ(kernel.size(), r.trail.size());
  for (std::size_t k = 0; k < kernel.size(); ++k) EXPECT_EQ(kernel[k], r.trail[k].winner) << r.property << " tick " << k;
}

class Spin : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!haveSpin()) GTEST_SKIP() << "spin or a C compiler is not installed (Debian packages spin, gcc)";
  }
};

TEST_F(Spin, ExperimentGraphPassesEveryPropertyAsOneModel) {
  const auto v = verifyWithSpin(experiment(), false, {workDir("experiment"), 120, 18});
  ASSERT_EQ(v.models.size(), 1u);
  for (const auto& r : v.models[0].results) {
    EXPECT_TRUE(r.error.empty()) << r.error;
    EXPECT_TRUE(r.passed) << r.property;
    EXPECT_GT(r.states, 0u) << r.property;
  }
  // The fallback witness is a run that ends in SafeStop, and the kernel makes the same choices.
  expectTrailReplays(experiment(), result(v, "I2_fallback_reachable"));
}

TEST_F(Spin, AutomatedDrivingGraphPassesCompositionally) {
  const auto s = arb::describe(*examples::automatedDrivingGraph());
  const auto v = verifyWithSpin(s, true, {workDir("automated-driving"), 120, 18});
  EXPECT_EQ(v.models.size(), 7u);  // one per arbitrator
  EXPECT_TRUE(v.allPassed());
  for (const auto& m : v.models) {
    for (const auto& r : m.results) EXPECT_TRUE(r.passed) << m.name << ": " << r.property << " " << r.error;
  }
}

TEST_F(Spin, NoFallbackFailsI1WithAReplayableTrail) {
  const auto s = withoutFallback(experiment());
  const auto v = verifyWithSpin(s, false, {workDir("no-fallback"), 120, 18});
  const auto& r = result(v, "I1_never_no_decision");
  EXPECT_TRUE(r.violated);
  EXPECT_FALSE(r.passed);
  expectTrailReplays(s, r);
  EXPECT_EQ(r.trail.back().winner, -1);  // the run ends in a tick without a decision
}

TEST_F(Spin, UntrustedFallbackFailsI1) {
  auto s = experiment();
  s.back().contracts.trusted = false;  // SafeStop's command now needs the verifier's approval
  const auto v = verifyWithSpin(s, false, {workDir("untrusted"), 120, 18});
  const auto& r = result(v, "I1_never_no_decision");
  EXPECT_TRUE(r.violated);
  expectTrailReplays(s, r);
}

TEST_F(Spin, ShadowedFallbackHasNoWitness) {
  auto s = experiment();
  s[1].contracts = arb::Contracts::lastResort();  // ParkNearGoal: always invocable, never fails
  const auto v = verifyWithSpin(s, false, {workDir("shadowed"), 120, 18});
  const auto& r = result(v, "I2_fallback_reachable");
  EXPECT_FALSE(r.violated);  // no run reaches SafeStop
  EXPECT_FALSE(r.passed);
  EXPECT_TRUE(result(v, "I1_never_no_decision").passed);
}

TEST_F(Spin, CostChoicesOfATrailAreRealizedByRealCosts) {
  // Nested cost arbitrators share behaviors' costs; the replay solves for costs that make each
  // arbitrator choose as the model did (K3 with hysteresis).
  const auto s = arb::describe(*examples::automatedDrivingGraph());
  PromelaOptions o;
  const auto model = toPromela(s, o);
  EXPECT_NE(model.text.find("K3: with free costs every costed candidate can be the cheapest"), std::string::npos);
  const auto ticks = simulate(model, workDir("simulate-ad"), 7);
  ASSERT_GT(ticks.size(), 50u);
  std::vector<ModelTick> first(ticks.begin(), ticks.begin() + 50);
  const auto kernel = replayInKernel(s, first);
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(kernel[k], first[k].winner) << "tick " << k;
}

TEST_F(Spin, AWrongModelIsCaughtByTheKernel) {
  // Kill check: a model that ignores commitment (it reads the invocation table for it) is
  // refuted by the kernel on a table where commitment matters.
  const auto s = experiment();
  std::vector<arb::AbstractInputs> rows(3);
  for (auto& row : rows) row.nodes.resize(s.size());
  rows[0].nodes[1].invocation = true;   // ParkNearGoal starts
  rows[1].nodes[1].commitment = true;   // and goes on, although no longer invocable
  rows[2].nodes[1].commitment = true;
  PromelaOptions o;
  o.table = rows;
  auto model = toPromela(s, o);
  const auto right = simulate(model, workDir("right-model"));
  model.text = std::regex_replace(model.text, std::regex(R"(com\[1\] = \(tCom)"), "com[1] = (tInv");
  const auto wrong = simulate(model, workDir("wrong-model"));
  std::vector<std::int32_t> kernel;
  arb::AbstractGraph g(arb::buildAbstract(s), arb::abstractVerifier());
  for (std::size_t k = 0; k < rows.size(); ++k) kernel.push_back(g.tick(rows[k], arb::Time{static_cast<double>(k)}).leaf);
  ASSERT_EQ(right.size(), 3u);
  ASSERT_EQ(wrong.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(right[k].winner, kernel[k]) << "tick " << k;
  EXPECT_NE(wrong[1].winner, kernel[1]);
}

TEST_F(Spin, TrailsThroughRandomArbitratorsReplayInTheKernel) {
  // SafeStop under a random arbitrator: SPIN's trail draws the other option; the replay must
  // find generator states under which the kernel draws the same (seed 1 draws SafeStop first).
  for (const std::uint64_t seed : {1u, 2u}) {
    SCOPED_TRACE("seed " + std::to_string(seed));
    arb::GraphStructure s(4);
    s[0] = {"Root", arb::NodeKind::Priority, -1, -1, 0, {1}, {}, 1.0, {}, 0.0, 0.0, 0};
    s[1] = {"Draw", arb::NodeKind::Random, 0, 0, 1, {2, 3}, {}, 1.0, {}, 0.0, 0.0, seed};
    s[2] = {"Cruise", arb::NodeKind::Behavior, 1, 0, 2, {}, {}, 1.0, {.noThrow = true}, 0.0, 0.0, 0};
    s[3] = {"SafeStop", arb::NodeKind::Behavior, 1, 1, 2, {}, {}, 1.0, arb::Contracts::lastResort(), 0.0, 0.0, 0};
    const auto v = verifyWithSpin(s, false, {workDir("drawn-" + std::to_string(seed)), 120, 18});
    const auto& r = result(v, "I2_fallback_when_all_else_fails");
    ASSERT_TRUE(r.violated);
    const auto run = runReplay(replayOfTrail(s, r));
    bool shown = false;
    for (const auto& tick : run) {
      for (const auto& violation : tick.violations) shown = shown || violation.invariant == "I2";
    }
    EXPECT_TRUE(shown) << "the kernel drew differently";
  }
}

TEST_F(Spin, TrailsWithDwellTimesReplayInTheKernel) {
  // A cost arbitrator with a dwell time (K4): the model lets the dwell run or expire freely;
  // the replay must pick tick times under which the kernel's dwell clock agrees, tick by tick.
  // (With ticks one second apart this run's tick 17 differed: the model's dwell had expired.)
  auto s = experiment();
  s[2].minDwell = 2.5;  // UrbanDriving
  const auto ticks = simulate(toPromela(s), workDir("simulate-dwell"), 11);
  ASSERT_GT(ticks.size(), 60u);
  SpinResult trail;
  trail.property = "simulation";
  trail.trail.assign(ticks.begin(), ticks.begin() + 60);
  const auto run = runReplay(replayOfTrail(s, trail));
  ASSERT_EQ(run.size(), trail.trail.size());
  std::size_t dwellDecisions = 0;  // ticks where the kernel consults UrbanDriving's dwell clock
  for (std::size_t k = 0; k < run.size(); ++k) {
    EXPECT_EQ(run[k].trace.selectedLeaf, trail.trail[k].winner) << "tick " << k;
    const auto option = trail.trail[k].before.activeOption[2];
    if (option < 0) continue;
    const auto o = static_cast<std::size_t>(s[2].children[static_cast<std::size_t>(option)]);
    const auto& in = trail.trail[k].inputs[o];
    const bool heldByCommitment = !s[o].flags.interruptable() && in.commitment;
    if (!heldByCommitment && (in.invocation || in.commitment)) ++dwellDecisions;
  }
  EXPECT_GT(dwellDecisions, 0u);
}

// A hand-made trail of Root = priority(C = cost{A, B} with a dwell time, SafeStop): C selects A
// in tick 0; in the ticks after it, A is applicable and held by the dwell (`held`) or not
// because the dwell has expired. Returns the replay's times and the since of C's activation.
std::vector<double> dwellReplayTimes(double minDwell, const std::vector<bool>& held) {
  arb::GraphStructure s(5);
  s[0] = {"Root", arb::NodeKind::Priority, -1, -1, 0, {1, 4}, {}, 1.0, {}, 0.0, 0.0, 0};
  s[1] = {"C", arb::NodeKind::Cost, 0, 0, 1, {2, 3}, arb::OptionFlag::Interruptable, 1.0, {}, 0.0, minDwell, 0};
  s[2] = {"A", arb::NodeKind::Behavior, 1, 0, 2, {}, arb::OptionFlag::Interruptable, 1.0, {}, 0.0, 0.0, 0};
  s[3] = {"B", arb::NodeKind::Behavior, 1, 1, 2, {}, arb::OptionFlag::Interruptable, 1.0, {}, 0.0, 0.0, 0};
  s[4] = {"SafeStop", arb::NodeKind::Behavior, 0, 1, 1, {}, {}, 1.0, arb::Contracts::lastResort(), 0.0, 0.0, 0};
  SpinResult trail;
  trail.property = "hand-made";
  for (std::size_t k = 0; k <= held.size(); ++k) {
    ModelTick t;
    t.before.rootInControl = k > 0;
    t.before.activeOption = {k > 0 ? 0 : -1, k > 0 ? 0 : -1, -1, -1, -1};
    t.inputs.assign(5, arb::LeafInputs{});
    t.inputs[2].invocation = true;
    t.selected = {0, 0, -1, -1, -1};
    t.evaluated = {true, true, true, k == 0 || !held[k - 1], false};
    t.dwell.assign(5, false);
    t.dwell[1] = k > 0 && held[k - 1];
    t.winner = 2;
    trail.trail.push_back(t);
  }
  const auto replay = replayOfTrail(s, trail);
  std::vector<double> times;
  for (const auto& tick : replay.ticks) times.push_back(tick.time);
  return times;
}

// Bugs in the dwell timing of trail replays: a fixed gap between ticks allowed at most 15 held
// ticks after an activation, and "expired" (t - since >= minDwell) was met only up to rounding.
TEST(SpinReplay, DwellTimesHoldForLongRunsAndExpireExactly) {
  const auto longRun = dwellReplayTimes(0.5, std::vector<bool>(17, true));
  ASSERT_EQ(longRun.size(), 18u);
  for (std::size_t k = 1; k < longRun.size(); ++k) {
    EXPECT_LE(longRun[k - 1], longRun[k]);
    EXPECT_LT(longRun[k] - longRun[0], 0.5) << "tick " << k;  // still within the dwell
  }
  const auto expired = dwellReplayTimes(0.9, {false, false, false});
  for (std::size_t k = 1; k < expired.size(); ++k) EXPECT_GE(expired[k] - expired[0], 0.9) << "tick " << k;
}

TEST(SpinOutput, MalformedLinesAreNamed) {
  const auto s = experiment();
  EXPECT_THROW(parseModelOutput("ARBITER tick=0;root=0;winner=x", s), std::invalid_argument);
  EXPECT_THROW(parseModelOutput("ARBITER tick=0;root=0;winner=1;pre=1,2", s), std::invalid_argument);
  EXPECT_THROW(parseModelOutput("ARBITER drop", s), std::invalid_argument);
  EXPECT_TRUE(parseModelOutput("spin: trail ends after 3 steps\n", s).empty());
}

TEST(SpinModelText, IsReadableAndNamesTheRules) {
  const auto model = toPromela(experiment());
  EXPECT_NE(model.text.find("0  AutomatedDriving [priority]"), std::string::npos);
  EXPECT_NE(model.text.find("/* A4: held option */"), std::string::npos);
  EXPECT_NE(model.text.find("ltl I3_commitment_respected"), std::string::npos);
  EXPECT_EQ(model.text.find("d_step"), std::string::npos);  // never for nondeterministic choices
  ASSERT_EQ(model.properties.size(), 6u);
}

TEST(SpinCompositional, IsolatedOptionsKeepFlagsAndGuaranteedContracts) {
  const auto s = arb::describe(*examples::automatedDrivingGraph());
  const auto root = isolateArbitrator(s, 0);
  ASSERT_EQ(root.size(), 7u);
  EXPECT_EQ(root.back().name, "SafeStop");
  EXPECT_EQ(root.back().contracts, arb::Contracts::lastResort());
  EXPECT_TRUE(root[1].flags.interruptable());
  EXPECT_FALSE(root[1].contracts.alwaysInvocable);  // AvoidCollisionInLastResort guarantees nothing
  EXPECT_THROW(isolateArbitrator(s, static_cast<std::int32_t>(s.size() - 1)), std::invalid_argument);
}

// Bug: SPIN reported "holds" for I2 on graphs whose fallback is shadowed. It checks runs from the
// initial state; "not shadowed" asks, for every state satisfying Inv, for *some* inputs: no LTL
// property over runs says that. SPIN must say "not checked" (or, when no run ever selects the
// fallback, that it is violated), never "holds".
TEST_F(Spin, NeverClaimsNotShadowed) {
  for (const char* text : {"P(A, S(Enter, P(X, LR!)), F!)", "P(a1, a2, a3, a4, a5, a6, a7, a8, P(s1, LR!), F!)"}) {
    SCOPED_TRACE(text);
    const auto s = arbiter::test::graph(text);
    const bool small = std::string(text).size() < 40;
    for (const bool compositional : {false, true}) {
      if (!compositional && !small) continue;
      const auto v = verifyWithSpin(s, compositional, {workDir(std::string("claims-") + (compositional ? "c" : "m")), 120, 18});
      EXPECT_NE(v.notShadowed, SpinClaim::Holds);
      bool listed = false;
      for (const auto& c : v.notChecked) listed = listed || c.invariant == "I2";
      EXPECT_EQ(listed, v.notShadowed == SpinClaim::NotChecked);
      if (compositional) {
        // A run of the root's model with free options is no run of the graph: no witness there.
        for (const auto& m : v.models) {
          for (const auto& r : m.results) EXPECT_FALSE(r.expectViolation) << m.name << " " << r.property;
        }
      }
    }
  }
}

TEST_F(Spin, ASearchCutShortIsBoundedNotHolds) {
  SpinOptions o{workDir("bounded"), 120, 18};
  o.maxDepth = 3;
  const auto v = verifyWithSpin(experiment(), false, o);
  bool bounded = false;
  for (const auto& r : v.models[0].results) {
    if (r.expectViolation) continue;
    EXPECT_FALSE(r.passed && !r.violated && r.bounded) << r.property;
    bounded = bounded || r.bounded;
  }
  EXPECT_TRUE(bounded);
  EXPECT_FALSE(v.allPassed());
}

TEST(SpinLimits, WholeGraphModelsTooLargeOrTooDeepAreNamed) {
  // SPIN nests one Promela inline per level of the graph and accepts only a few levels; the
  // model's node indices are bytes. Both are checked before SPIN runs, with what to do instead.
  std::string deep = "F!";
  for (int k = 0; k < 12; ++k) deep = "P(b" + std::to_string(k) + ", " + deep + ")";
  const auto s = arbiter::test::graph("P(A, " + deep + ", SafeStop!)");
  EXPECT_NE(spinLimitProblem(s, false).find("--compositional"), std::string::npos) << spinLimitProblem(s, false);
  EXPECT_EQ(spinLimitProblem(s, true), "");
  EXPECT_EQ(spinLimitProblem(experiment(), false), "");
  std::string wide = "P(";
  for (int k = 0; k < 260; ++k) wide += "b" + std::to_string(k) + ", ";
  wide += "F!)";
  const auto w = arbiter::test::graph(wide);
  EXPECT_NE(spinLimitProblem(w, true).find("--engine smt"), std::string::npos) << spinLimitProblem(w, true);
}

// Bug: an arbitrator whose options all never commit was given neverCommits in its
// compositional model, but its commitment is "some option applicable" (A2), which includes
// invocable options: the kernel says it commits.
TEST(SpinCompositional, GuaranteedContractsHoldInTheKernel) {
  const auto s = arbiter::test::graph("P:Root(P:Inner(B1{never}, B2{never}), F!)");
  const auto inner = arbiter::test::nodeNamed(s, "Inner");
  EXPECT_FALSE(guaranteedContracts(s, inner).neverCommits);
  arb::AbstractGraph g(arb::buildAbstract(s), arb::abstractVerifier());
  auto state = initialState(s);
  state.rootInControl = true;
  state.activeOption[0] = 0;
  state.activeOption[static_cast<std::size_t>(inner)] = 0;
  g.restore(state);
  arb::AbstractInputs in;
  in.nodes.resize(s.size());
  in.nodes[2].invocation = true;
  g.tick(in, arb::Time{1.0});
  EXPECT_EQ(g.trace().nodes[static_cast<std::size_t>(inner)].commitment, arb::Truth::True);
}

TEST_F(Spin, IdenticalCompositionalModelsRunOnce) {
  std::string deep = "LR!";
  for (int k = 0; k < 40; ++k) deep = "P(b" + std::to_string(k) + ", " + deep + ")";
  const auto s = arbiter::test::graph("P(A, " + deep + ", SafeStop!)");
  const auto v = verifyWithSpin(s, true, {workDir("identical"), 120, 18});
  EXPECT_EQ(v.models.size(), 41u);  // the root and the 40 levels
  std::size_t ran = 0;
  for (const auto& m : v.models) ran += m.sameAs < 0 ? 1 : 0;
  EXPECT_LE(ran, 4u);
  EXPECT_TRUE(v.allPassed());
}

}  // namespace
}  // namespace arbiter::verification
