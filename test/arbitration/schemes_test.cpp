// Rules P1 (priority), Q1-Q4 (sequence), R1-R3 (random), K1-K4 (cost), V1-V3 (verification).

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>

#include "probe.hpp"

namespace arbiter::arbitration::testing {
namespace {

Time at(int tick) { return Time{0.1 * tick}; }

GraphStructure structureWithInterruptableStep() {
  Probes p;
  auto seq = std::make_shared<Sequence>("Seq");
  seq->addOption(p.make("S1")).addOption(p.make("S2"));
  auto s = describe(*seq);
  s[2].flags = OptionFlag::Interruptable;
  return s;
}

// ----- priority ------------------------------------------------------------------------------

TEST(RuleP1, FirstApplicableAcceptedOptionWins) {
  Probes p;
  auto a = p.make("A", false);
  auto b = p.make("B", true);
  auto c = p.make("C", true);
  b->accept = false;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(b).addOption(c).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, at(0))), "C");
  EXPECT_EQ(g.trace().nodes[0].selection, Selection::FirstApplicable);
  EXPECT_EQ(g.trace().nodes[0].selectedOption, 2);
  EXPECT_EQ(a->commandCalls, 0);  // not applicable: never evaluated
}

TEST(RuleP1, NoApplicableAcceptedOptionFails) {
  Probes p;
  auto a = p.make("A", true);
  a->throwInCommand = true;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a);
  TestGraph g(root, probeVerifier());
  EXPECT_FALSE(g.tick({}, at(0)));
  EXPECT_EQ(g.trace().nodes[1].outcome, Outcome::CommandThrew);
  EXPECT_EQ(g.trace().nodes[1].exception.view(), "A command failed");
}

// ----- sequence ------------------------------------------------------------------------------

struct SequenceFixture {
  Probes p;
  ProbePtr s1 = p.make("S1", true, true);
  ProbePtr s2 = p.make("S2", false, true);
  ProbePtr s3 = p.make("S3", false, true);
  std::shared_ptr<Sequence> seq = std::make_shared<Sequence>("Seq");
  ProbePtr other = p.make("Other", false);
  std::unique_ptr<TestGraph> g;
  SequenceFixture() {
    seq->addOption(s1).addOption(s2).addOption(s3);
    auto root = std::make_shared<Priority>("Root");
    root->addOption(seq).addOption(other).addOption(p.fallback());
    g = std::make_unique<TestGraph>(root, probeVerifier());
  }
  Selection why() const { return g->trace().nodes[1].selection; }
};

TEST(RuleQ1, SequenceIsCommittedWhileItsStepIsOrTheNextStepIsReady) {
  Probes p;
  auto high = p.make("High", false);
  auto s1 = p.make("S1", true, true);
  auto s2 = p.make("S2", false, false);
  auto seq = std::make_shared<Sequence>("Seq");
  seq->addOption(s1).addOption(s2);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(high).addOption(seq).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, at(0))), "S1");
  high->inv = true;  // the sequence is committed through S1: held against High
  s1->inv = false;
  EXPECT_EQ(chosen(g.tick({}, at(1))), "S1");
  s1->com = false;
  s2->inv = true;  // committed through "S1 done and S2 ready"
  EXPECT_EQ(chosen(g.tick({}, at(2))), "S2");
  EXPECT_EQ(g.trace().nodes[static_cast<std::size_t>(g.indexOf("Seq"))].commitment, Truth::True);
  EXPECT_EQ(chosen(g.tick({}, at(3))), "High");  // S2 never committed: the sequence ends
}

TEST(RuleQ1, SequenceStepsTakeNoFlags) {
  auto s = structureWithInterruptableStep();
  EXPECT_THROW(validateStructure(s), std::invalid_argument);
}

TEST(RuleQ2, EntersThroughTheFirstStepOnly) {
  SequenceFixture f;
  f.s1->inv = false;
  f.s2->inv = true;  // a later step being invocable does not let the sequence start there
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "SafeStop");
  f.s1->inv = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "S1");
  EXPECT_EQ(f.why(), Selection::SequenceEnter);
}

TEST(RuleQ3, StaysWhileTheStepIsCommittedThenAdvancesInOrder) {
  SequenceFixture f;
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "S1");
  f.s2->inv = true;  // next step ready, but S1 still committed
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "S1");
  EXPECT_EQ(f.why(), Selection::SequenceContinue);
  f.s1->com = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "S2");
  EXPECT_EQ(f.why(), Selection::SequenceAdvance);
  f.s2->com = false;
  f.s3->inv = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(3))), "S3");
  EXPECT_EQ(f.why(), Selection::SequenceAdvance);
}

TEST(RuleQ3, WaitsForTheNextStepOnlyWhileTheCurrentOneIsCommitted) {
  SequenceFixture f;
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "S1");
  f.s1->com = false;  // commitment ended, S2 not invocable: the sequence is no longer committed
  f.s1->inv = false;
  f.s3->inv = true;   // and it never skips to S3
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "SafeStop");
}

TEST(RuleQ3, NeverGoesBack) {
  SequenceFixture f;
  f.g->tick({}, at(0));
  f.s1->com = false;
  f.s2->inv = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "S2");
  f.s1->com = true;  // the earlier step would go on: irrelevant, it is not active
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "S2");
}

TEST(RuleQ4, AFailingCommittedStepAbortsTheSequence) {
  SequenceFixture f;
  f.g->tick({}, at(0));
  f.s1->com = false;
  f.s2->inv = true;
  f.g->tick({}, at(1));  // at S2
  f.s2->accept = false;
  f.other->inv = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "Other");
  EXPECT_EQ(f.g->trace().nodes[1].outcome, Outcome::NoDecision);
  EXPECT_EQ(f.s2->losses, 1);
  // Re-entry starts again at the first step.
  f.other->inv = false;
  f.s2->accept = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(3))), "S1");
}

TEST(RuleQ4, AFailingNextStepAbortsTheSequence) {
  SequenceFixture f;
  f.g->tick({}, at(0));
  f.s1->com = false;
  f.s1->inv = false;
  f.s2->inv = true;
  f.s2->accept = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "SafeStop");
  EXPECT_EQ(f.s1->losses, 1);
  EXPECT_EQ(f.s2->gains, 0);
}

TEST(RuleQ4, TheRunEndsAfterTheLastStepAndANewRunCanStart) {
  SequenceFixture f;
  f.g->tick({}, at(0));
  f.s1->com = false;
  f.s2->inv = true;
  f.g->tick({}, at(1));
  f.s2->com = false;
  f.s3->inv = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "S3");
  f.s3->com = false;  // last step done; S1 is invocable, so a new run starts
  EXPECT_EQ(chosen(f.g->tick({}, at(3))), "S1");
  EXPECT_EQ(f.why(), Selection::SequenceEnter);
  EXPECT_EQ(f.s3->losses, 1);
  EXPECT_EQ(f.s1->gains, 2);
  f.s1->inv = false;
  f.s1->com = false;
  f.s2->inv = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(4))), "SafeStop");
}

// ----- random --------------------------------------------------------------------------------

TEST(RuleR1, GeneratorIsSplitmix64BitForBit) {
  std::uint64_t state = 0;
  EXPECT_EQ(splitmix64(state), 0xE220A8397B1DCDAFull);
  EXPECT_EQ(splitmix64(state), 0x6E789E6AA1B965F4ull);
  EXPECT_EQ(splitmix64(state), 0x06C45D188009454Full);
  EXPECT_EQ(unitInterval(0), 0.0);
  EXPECT_LT(unitInterval(~0ull), 1.0);
}

struct RandomFixture {
  Probes p;
  ProbePtr a = p.make("A", true);
  ProbePtr b = p.make("B", true);
  ProbePtr c = p.make("C", true);
  std::unique_ptr<TestGraph> g;
  explicit RandomFixture(std::uint64_t seed, double wa = 1.0, double wb = 1.0, double wc = 1.0) {
    auto random = std::make_shared<Random>("Random", seed);
    random->addOption(a, wa, kInterruptable).addOption(b, wb, kInterruptable).addOption(c, wc, kInterruptable);
    auto root = std::make_shared<Priority>("Root");
    root->addOption(random).addOption(p.fallback());
    g = std::make_unique<TestGraph>(root, probeVerifier());
  }
  std::vector<std::string> run(int ticks) {
    std::vector<std::string> out;
    for (int k = 0; k < ticks; ++k) out.push_back(chosen(g->tick({}, at(k))));
    return out;
  }
};

TEST(RuleR1, SameSeedSameChoicesOtherSeedOtherChoices) {
  RandomFixture x(7), y(7), z(8);
  const auto rx = x.run(50);
  EXPECT_EQ(rx, y.run(50));
  EXPECT_NE(rx, z.run(50));
}

TEST(RuleR1, ResetReseedsTheGenerator) {
  RandomFixture x(99);
  const auto first = x.run(30);
  x.g->reset({}, at(30));
  EXPECT_EQ(x.run(30), first);
}

TEST(RuleR2, DrawsOnlyAmongApplicableOptionsInProportionToWeight) {
  RandomFixture f(12345, 1.0, 3.0, 1.0);
  f.c->inv = false;
  std::map<std::string, int> counts;
  for (const auto& who : f.run(4000)) ++counts[who];
  EXPECT_EQ(counts.count("C"), 0u);
  EXPECT_EQ(counts["A"] + counts["B"], 4000);
  // Expected 1000 : 3000. The seed is fixed, so this is deterministic; the bounds are loose
  // (over 10 standard deviations) so that any correct weighted draw passes.
  EXPECT_NEAR(counts["B"], 3000, 300);
}

TEST(RuleR2, TheDrawFollowsTheSpecifiedArithmetic) {
  // Reproduce R1-R2 by hand for the first tick: all three applicable with weights 1, 3, 1.
  RandomFixture f(2024, 1.0, 3.0, 1.0);
  std::uint64_t state = 2024;
  const double u = unitInterval(splitmix64(state)) * 5.0;
  const char* expected = u < 1.0 ? "A" : u < 4.0 ? "B" : "C";
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), expected);
  EXPECT_EQ(f.g->state().rng[1], state);
}

TEST(RuleR3, RedrawsAfterARejectedCandidate) {
  RandomFixture f(5);
  f.a->accept = false;
  f.b->accept = false;
  for (const auto& who : f.run(20)) EXPECT_EQ(who, "C");
  f.c->accept = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(21))), "SafeStop");
}

TEST(RuleR2, CommittedNonInterruptableOptionIsHeldWithoutADraw) {
  Probes p;
  auto a = p.make("A", true, true);
  auto b = p.make("B", true, true);
  auto random = std::make_shared<Random>("Random", 1);
  random->addOption(a).addOption(b);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(random);
  TestGraph g(root, probeVerifier());
  const auto first = chosen(g.tick({}, at(0)));
  const auto rngAfterFirst = g.state().rng[1];
  for (int k = 1; k < 10; ++k) EXPECT_EQ(chosen(g.tick({}, at(k))), first);
  EXPECT_EQ(g.state().rng[1], rngAfterFirst);
  EXPECT_EQ(g.trace().nodes[1].selection, Selection::Held);
}

// ----- cost ----------------------------------------------------------------------------------

struct CostFixture {
  Probes p;
  ProbePtr a = p.make("A", true);
  ProbePtr b = p.make("B", true);
  ProbePtr c = p.make("C", true);
  std::unique_ptr<TestGraph> g;
  explicit CostFixture(CostSettings settings = {}, OptionFlags flags = kInterruptable) {
    auto cost = std::make_shared<Cost>("Cost", probeCost(), settings);
    cost->addOption(a, flags).addOption(b, flags).addOption(c, flags);
    auto root = std::make_shared<Priority>("Root");
    root->addOption(cost).addOption(p.fallback());
    g = std::make_unique<TestGraph>(root, probeVerifier());
  }
  void costs(double ca, double cb, double cc) {
    a->cost = ca;
    b->cost = cb;
    c->cost = cc;
  }
  const NodeRecord& record(const char* name) const {
    return g->trace().nodes[static_cast<std::size_t>(g->indexOf(name))];
  }
};

TEST(RuleK1, CheapestAcceptedApplicableOptionWins) {
  CostFixture f;
  f.costs(3.0, 1.0, 2.0);
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "B");
  EXPECT_EQ(f.g->trace().nodes[1].selection, Selection::LowestCost);
  f.b->accept = false;
  f.costs(3.0, 1.0, 2.0);
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "C");
  f.c->inv = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "A");
  EXPECT_EQ(f.record("C").outcome, Outcome::NotEvaluated);
}

TEST(RuleK1, OptionsCostedButNotChosenDoNotGainControl) {
  CostFixture f;
  f.costs(3.0, 1.0, 2.0);
  f.g->tick({}, at(0));
  EXPECT_EQ(f.a->commandCalls, 1);
  EXPECT_EQ(f.c->commandCalls, 1);
  EXPECT_EQ(f.a->gains, 0);
  EXPECT_EQ(f.c->gains, 0);
  EXPECT_EQ(f.b->gains, 1);
  EXPECT_TRUE(f.record("A").hasCost);
  EXPECT_DOUBLE_EQ(f.record("A").cost, 3.0);
}

TEST(RuleK2, NanCostOrThrowingEstimatorMakesTheOptionFail) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", true);
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(a).addOption(b, {}, [](const World&, const Cmd&, Time) -> double {
    throw std::runtime_error("no estimate");
  });
  auto root = std::make_shared<Priority>("Root");
  root->addOption(cost).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  a->cost = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(chosen(g.tick({}, at(0))), "SafeStop");
  EXPECT_EQ(g.trace().nodes[2].outcome, Outcome::CostFailed);
  EXPECT_EQ(g.trace().nodes[3].outcome, Outcome::CostFailed);
  EXPECT_EQ(g.trace().nodes[3].exception.view(), "no estimate");
  a->cost = std::numeric_limits<double>::infinity();  // infinite costs are ordinary costs
  EXPECT_EQ(chosen(g.tick({}, at(1))), "A");
}

// Found by the property suite's throwing estimators (C_ContractMonitors): the estimator is not a
// call of the behavior, so its exception is no breach of the behavior's noThrow (C4).
TEST(RuleK2, ThrowingEstimatorIsNoContractBreachOfTheOption) {
  Probes p;
  auto a = p.make("A", true, false, Contracts{.noThrow = true});
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(a, {}, [](const World&, const Cmd&, Time) -> double { throw std::runtime_error("no estimate"); });
  auto root = std::make_shared<Priority>("Root");
  root->addOption(cost).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, at(0))), "SafeStop");
  EXPECT_EQ(g.trace().nodes[2].outcome, Outcome::CostFailed);
  EXPECT_EQ(g.trace().nodes[2].exception.view(), "no estimate");
  EXPECT_EQ(g.trace().nodes[2].violations, ContractViolation::None);
}

TEST(RuleK3, SwitchingNeedsAnImprovementLargerThanTheHysteresis) {
  CostFixture f(CostSettings{2.0, Time{0.0}});
  f.costs(0.0, 1.0, 1.0);
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "A");
  f.costs(0.0, -1.9, 5.0);  // better by 1.9 < 2
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "A");
  EXPECT_DOUBLE_EQ(f.record("A").effectiveCost, -2.0);
  f.costs(0.0, -2.0, 5.0);  // better by exactly 2: not larger, the active option stays
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "A");
  f.costs(0.0, -2.5, 5.0);  // better by 2.5 > 2
  EXPECT_EQ(chosen(f.g->tick({}, at(3))), "B");
  f.costs(-0.4, 0.0, 5.0);  // now B is active: A must beat B by more than 2
  EXPECT_EQ(chosen(f.g->tick({}, at(4))), "B");
}

TEST(RuleK3, TiesGoToTheActiveOptionThenToTheEarlierOne) {
  CostFixture f;
  f.costs(1.0, 1.0, 1.0);
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "A");  // no active option: the earlier one
  f.a->inv = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "B");
  f.a->inv = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "B");  // tie with A: the active one stays
}

TEST(RuleK3, CommittedNonInterruptableOptionIsHeldWhateverTheCosts) {
  CostFixture f(CostSettings{}, OptionFlags{});
  f.costs(0.0, 1.0, 1.0);
  f.a->com = true;
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "A");
  f.costs(0.0, -100.0, 5.0);
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "A");
  EXPECT_EQ(f.g->trace().nodes[1].selection, Selection::Held);
  EXPECT_EQ(f.b->commandCalls, 1);  // held: the others are not even evaluated
}

TEST(RuleK4, ActiveOptionIsKeptDuringTheDwellTime) {
  CostFixture f(CostSettings{0.0, Time{0.25}});
  f.costs(0.0, 1.0, 1.0);
  EXPECT_EQ(chosen(f.g->tick({}, Time{0.0})), "A");
  f.costs(0.0, -5.0, 5.0);
  EXPECT_EQ(chosen(f.g->tick({}, Time{0.1})), "A");
  EXPECT_EQ(f.g->trace().nodes[1].selection, Selection::Dwell);
  EXPECT_EQ(chosen(f.g->tick({}, Time{0.2})), "A");
  EXPECT_EQ(chosen(f.g->tick({}, Time{0.25})), "B");  // 0.25 s elapsed: no longer < dwell
  f.costs(-9.0, -5.0, 5.0);
  EXPECT_EQ(chosen(f.g->tick({}, Time{0.3})), "B");  // B's own dwell time started at 0.25
  EXPECT_EQ(chosen(f.g->tick({}, Time{0.5})), "A");
}

TEST(RuleK4, NoDwellTimeHoldsNothingEvenIfTimeGoesBack) {
  CostFixture f;  // minDwell 0
  f.costs(0.0, 1.0, 1.0);
  EXPECT_EQ(chosen(f.g->tick({}, Time{5.0})), "A");
  f.costs(0.0, -5.0, 5.0);
  EXPECT_EQ(chosen(f.g->tick({}, Time{1.0})), "B");  // t - since < 0, but d = 0: no dwell
  EXPECT_EQ(f.g->trace().nodes[1].selection, Selection::LowestCost);
}

TEST(RuleK4, DwellDoesNotKeepAnInapplicableOrFailingOption) {
  CostFixture f(CostSettings{0.0, Time{10.0}});
  f.costs(0.0, 1.0, 2.0);
  EXPECT_EQ(chosen(f.g->tick({}, at(0))), "A");
  f.a->inv = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(1))), "B");
  f.b->accept = false;
  EXPECT_EQ(chosen(f.g->tick({}, at(2))), "C");
}

// ----- verification --------------------------------------------------------------------------

TEST(RuleV1, EachCommandIsComputedAndVerifiedOncePerTick) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", true);
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(a, kInterruptable).addOption(b, kInterruptable);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(cost, kInterruptable).addOption(p.fallback());
  int verifications = 0;
  TestGraph g(root, [&](const World&, const Cmd& c, Time) {
    ++verifications;
    return c.accept ? Verdict::accept() : Verdict::reject("no");
  });
  for (int k = 0; k < 5; ++k) {
    verifications = 0;
    a->resetCounts();
    b->resetCounts();
    a->cost = k % 2;
    g.tick({}, at(k));
    EXPECT_EQ(a->commandCalls, 1);
    EXPECT_EQ(b->commandCalls, 1);
    EXPECT_EQ(verifications, 2);  // A and B; SafeStop is trusted (V2) and not reached
  }
}

TEST(RuleV2, TrustedBehaviorsAreNotVerified) {
  Probes p;
  auto stop = p.fallback();
  stop->accept = false;  // the verifier would reject it, but it is never asked
  auto root = std::make_shared<Priority>("Root");
  root->addOption(stop);
  int verifications = 0;
  TestGraph g(root, [&](const World&, const Cmd&, Time) {
    ++verifications;
    return Verdict::reject("nothing passes");
  });
  EXPECT_EQ(chosen(g.tick({}, at(0))), "SafeStop");
  EXPECT_EQ(verifications, 0);
  EXPECT_EQ(g.trace().nodes[1].reason.view(), "trusted: exempt from verification");
}

TEST(RuleV3, AThrowingVerifierRejectsTheCommand) {
  Probes p;
  auto a = p.make("A", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, [](const World&, const Cmd& c, Time) -> Verdict {
    if (std::string_view(c.who) == "A") throw std::runtime_error("verifier broke");
    return Verdict::accept();
  });
  EXPECT_EQ(chosen(g.tick({}, at(0))), "SafeStop");
  EXPECT_EQ(g.trace().nodes[1].outcome, Outcome::VerifierThrew);
  EXPECT_EQ(g.trace().nodes[1].exception.view(), "verifier broke");
}

TEST(RuleV1, VerdictReasonsAreKeptAndTruncatedSafely) {
  Probes p;
  auto a = p.make("A", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a);
  const std::string longReason(300, 'x');
  TestGraph g(root, [&](const World&, const Cmd&, Time) { return Verdict::reject(longReason); });
  g.tick({}, at(0));
  const auto reason = g.trace().nodes[1].reason.view();
  EXPECT_EQ(reason.size(), Reason::kCapacity);
  EXPECT_EQ(reason.substr(reason.size() - 3), "...");
}

}  // namespace
}  // namespace arbiter::arbitration::testing
