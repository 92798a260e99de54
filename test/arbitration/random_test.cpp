// Rules R1-R3 (random arbitrator) in detail: how many draws a tick makes, the weights of a
// redraw, a failed held option (A5), and draws whose result the parent does not use.
//
// Two ways to know the draws exactly, both from R1 alone:
// - splitmix64 adds its gamma to the state once per draw, so the number of draws in a tick is
//   (state after - state before) / gamma, in 64-bit wrapping arithmetic;
// - the output mix is invertible, so restore() can start a tick from the state whose next draw
//   gives a chosen u (an injected draw).

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>

#include "probe.hpp"

namespace arbiter::arbitration::testing {
namespace {

constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;

// The inverse of an odd number modulo 2^64 (Newton's iteration doubles the correct bits).
constexpr std::uint64_t inverseOdd(std::uint64_t a) {
  std::uint64_t x = a;  // correct to 3 bits for odd a
  for (int k = 0; k < 5; ++k) x *= 2 - a * x;
  return x;
}
static_assert(kGamma * inverseOdd(kGamma) == 1);

// Draws a tick made, from the generator states before and after it (R1).
std::uint64_t drawsBetween(std::uint64_t before, std::uint64_t after) { return (after - before) * inverseOdd(kGamma); }

// Undoes z ^= z >> s.
constexpr std::uint64_t unshiftXor(std::uint64_t y, int s) {
  std::uint64_t x = y;
  for (int k = s; k < 64; k += s) x = y ^ (x >> s);
  return x;
}

// The generator state whose next draw gives u = k / 2^53 exactly (k < 2^53): R1's mix, run
// backwards, minus the gamma the draw adds first.
std::uint64_t stateDrawing(std::uint64_t k) {
  std::uint64_t z = k << 11;
  z = unshiftXor(z, 31);
  z *= inverseOdd(0x94D049BB133111EBull);
  z = unshiftXor(z, 27);
  z *= inverseOdd(0xBF58476D1CE4E5B9ull);
  z = unshiftXor(z, 30);
  return z - kGamma;
}
std::uint64_t stateDrawing(double u) { return stateDrawing(static_cast<std::uint64_t>(u * 0x1.0p53)); }

TEST(RuleR1, TheInjectedDrawIsTheOneR1Gives) {
  for (const double u : {0.0, 0.2, 0.25, 0.6, 0.999}) {
    std::uint64_t state = stateDrawing(u);
    const double exact = static_cast<double>(static_cast<std::uint64_t>(u * 0x1.0p53)) * 0x1.0p-53;  // u to 53 bits
    EXPECT_EQ(unitInterval(splitmix64(state)), exact);
    EXPECT_EQ(drawsBetween(stateDrawing(u), state), 1u);
  }
}

// Root = priority(Random{A, B, C}, SafeStop); node indices 0 root, 1 Random, 2 A, 3 B, 4 C.
struct Fixture {
  Probes p;
  ProbePtr a, b, c;
  std::unique_ptr<TestGraph> g;
  Fixture(double wa, double wb, double wc, OptionFlags flagsOfA = kInterruptable) {
    a = p.make("A", true, true);
    b = p.make("B", true, true);
    c = p.make("C", true, true);
    auto random = std::make_shared<Random>("Random", 1);
    random->addOption(a, wa, flagsOfA).addOption(b, wb, kInterruptable).addOption(c, wc, kInterruptable);
    auto root = std::make_shared<Priority>("Root");
    root->addOption(random).addOption(p.fallback());
    g = std::make_unique<TestGraph>(root, probeVerifier());
  }
  // The state in which the next tick's first draw gives u; `active` is the Random's active
  // option (-1: the graph not in control).
  void startAt(double u, std::int32_t active = -1) {
    GraphState s = g->state();
    s.rootInControl = active >= 0;
    s.activeOption = {active >= 0 ? 0 : -1, active, -1, -1, -1, -1};
    s.activeSince = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
    s.rng[1] = stateDrawing(u);
    g->restore(s);
  }
  std::string tick(int k = 0) { return chosen(g->tick({}, Time{0.1 * k})); }
  std::uint64_t rng() const { return g->state().rng[1]; }
};

// R2: the pick is the first candidate with u * W < w_1 + ... + w_j, strictly.
TEST(RuleR2, TheInjectedDrawPicksByCumulativeWeightsStrictly) {
  Fixture f(1.0, 2.0, 1.0);  // W = 4: A below 1, B below 3, C below 4
  const std::map<double, std::string> expected = {{0.0, "A"}, {0.2499, "A"}, {0.25, "B"}, {0.7499, "B"}, {0.75, "C"}, {0.9999, "C"}};
  for (const auto& [u, who] : expected) {
    f.startAt(u);
    EXPECT_EQ(f.tick(), who) << "u = " << u;
  }
}

// R2: the candidates are the applicable options in option order; an inapplicable one takes no
// share of W.
TEST(RuleR2, InapplicableOptionsTakeNoShareOfTheWeights) {
  Fixture f(1.0, 2.0, 1.0);
  f.b->inv = false;
  f.b->com = false;  // W = 2: A below 1, C below 2
  f.startAt(0.49);
  EXPECT_EQ(f.tick(), "A");
  f.startAt(0.5);
  EXPECT_EQ(f.tick(), "C");
  EXPECT_EQ(f.b->commandCalls, 0);
}

// R2/R3: a tick whose first pick is accepted draws once; the number is exact over many ticks.
TEST(RuleR2, OneDrawPerTickWhenThePickIsAccepted) {
  Fixture f(1.0, 3.0, 1.0);
  for (int k = 0; k < 200; ++k) {
    const auto before = f.rng();
    ASSERT_NE(f.tick(k), "SafeStop");
    EXPECT_EQ(drawsBetween(before, f.rng()), 1u) << "tick " << k;
  }
}

// R3: a failed pick is removed and the next draw is over the rest, with the weights
// renormalised to their sum. A weighs 1000 (so the first draw picks it) and is rejected; the
// redraw is over B (1) and C (2), W = 3: u = 0.2 gives 0.6 < 1, so B. Keeping A's weight in W
// would give 200.6, beyond every cumulative weight, so C.
TEST(RuleR3, TheRedrawIsOverTheRemainingCandidatesWithTheirOwnWeights) {
  Fixture f(1000.0, 1.0, 2.0);
  f.a->accept = false;
  // The first draw comes from a state chosen so that the second gives exactly u = 0.2.
  std::uint64_t state = stateDrawing(0.2) - kGamma;
  const std::uint64_t start = state;
  ASSERT_LT(unitInterval(splitmix64(state)) * 1003.0, 1000.0);  // the first draw picks A
  GraphState s = f.g->state();
  s.rng[1] = start;
  f.g->restore(s);
  EXPECT_EQ(f.tick(), "B");
  EXPECT_EQ(drawsBetween(start, f.rng()), 2u);
  EXPECT_EQ(f.a->commandCalls, 1);  // evaluated once (S1), not again after the redraw
  EXPECT_EQ(f.g->trace().nodes[2].outcome, Outcome::Rejected);
  EXPECT_EQ(f.g->trace().nodes[1].selection, Selection::RandomDraw);
}

// R1-R3 over many ticks with a fixed seed, exactly and statistically: A is always rejected.
// Each tick draws once if the first pick is B or C, twice if it is A (then the redraw is over
// B and C with weights 1 : 2). Exactly: every tick's draws and pick follow from its state
// before the tick. Statistically: a quarter of the ticks draw twice, and their redraws give
// B : C = 1 : 2.
TEST(RuleR3, EachFailedPickCostsOneMoreDrawAndTheRedrawWeightsFollowTheRest) {
  Fixture f(1.0, 1.0, 2.0);
  f.a->accept = false;
  std::map<std::string, int> picks;
  int twice = 0;
  int redrawnToB = 0;
  const int n = 4000;
  for (int k = 0; k < n; ++k) {
    const auto before = f.rng();
    const auto who = f.tick(k);
    std::uint64_t state = before;
    const double first = unitInterval(splitmix64(state)) * 4.0;
    std::string expected = first < 1.0 ? "" : first < 2.0 ? "B" : "C";
    if (expected.empty()) {  // A picked and rejected: redraw over B, C
      expected = unitInterval(splitmix64(state)) * 3.0 < 1.0 ? "B" : "C";
      ++twice;
      if (who == "B") ++redrawnToB;
    }
    ASSERT_EQ(who, expected) << "tick " << k;
    ASSERT_EQ(f.rng(), state) << "tick " << k << ": the generator made another number of draws";
    ++picks[who];
  }
  EXPECT_EQ(picks.count("A"), 0u);
  // Expected about 1000 double draws, a third of whose redraws give B. The bounds are 4 to 5
  // standard deviations, so a correct kernel passes with any seed, and a redraw that keeps A's
  // weight in W (B in a quarter of the redraws: 6 standard deviations off) does not.
  EXPECT_NEAR(twice, n / 4.0, 140.0);
  EXPECT_NEAR(redrawnToB, twice / 3.0, 60.0);
  EXPECT_NEAR(picks["B"], n / 3.0, 150.0);
}

// A5, R2: a held option that fails is not a candidate of the draw in the same tick. A is
// active, committed and not interruptable, so it is held and evaluated first; it is rejected.
// The draw is then over B and C only (W = 2): u = 0.1 gives B with one draw. Offering A
// again (W = 3) would pick A, find it failed and draw a second time.
TEST(RuleR2, AFailedHeldOptionIsNotACandidateInTheSameTick) {
  Fixture f(1.0, 1.0, 1.0, OptionFlags{});
  f.a->accept = false;
  f.startAt(0.1, 0);
  const auto before = f.rng();
  EXPECT_EQ(f.tick(), "B");
  EXPECT_EQ(drawsBetween(before, f.rng()), 1u);
  EXPECT_EQ(f.a->commandCalls, 1);
  f.startAt(0.6, 0);  // 0.6 * 2 = 1.2: C
  EXPECT_EQ(f.tick(1), "C");
  // Statistically over restored ticks (A held and failing each time): B and C alike, never A,
  // always one draw.
  std::map<std::string, int> picks;
  std::uint64_t state = 77;
  for (int k = 0; k < 2000; ++k) {
    GraphState s = f.g->state();
    s.rootInControl = true;
    s.activeOption = {0, 0, -1, -1, -1, -1};
    s.rng[1] = state;
    f.g->restore(s);
    ++picks[f.tick(k)];
    ASSERT_EQ(drawsBetween(state, f.rng()), 1u);
    state = f.rng();
  }
  EXPECT_EQ(picks.count("A"), 0u);
  EXPECT_NEAR(picks["B"], 1000, 120);
}

// R1: the generator advances with every draw, also when the parent does not use the random
// arbitrator's result (here a cost parent prefers the cheaper X).
TEST(RuleR1, TheGeneratorAdvancesWhenTheParentDiscardsTheResult) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", true);
  auto x = p.make("X", true);
  a->cost = b->cost = 5.0;
  x->cost = 1.0;
  auto random = std::make_shared<Random>("Random", 31);
  random->addOption(a, 1.0, kInterruptable).addOption(b, 1.0, kInterruptable);
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(random, kInterruptable).addOption(x, kInterruptable);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(cost).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  const auto index = g.indexOf("Random");
  std::uint64_t expected = 31;
  for (int k = 0; k < 20; ++k) {
    EXPECT_EQ(chosen(g.tick({}, Time{0.1 * k})), "X");
    splitmix64(expected);
    EXPECT_EQ(g.state().rng[static_cast<std::size_t>(index)], expected) << "tick " << k;
  }
}

}  // namespace
}  // namespace arbiter::arbitration::testing
