// Rules S1-S3 (snapshot), A1-A6 (conditions, applicability, held options), G1-G3 (state), D1-D2.

#include <gtest/gtest.h>

#include "probe.hpp"

namespace arbiter::arbitration::testing {
namespace {

const Time t0{0.0};
const Time t1{0.1};
const Time t2{0.2};
const Time t3{0.3};

TEST(RuleS1, EachConditionAndCommandIsComputedAtMostOncePerTick) {
  Probes p;
  // The cost arbitrator reads its options' applicability for its own commitment (A2) and again
  // for selection (K1); the nested priority is read by both its parent and itself.
  auto a = p.make("A", true, true);
  auto b = p.make("B", true, true);
  auto c = p.make("C", true, true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(b, kInterruptable).addOption(c);
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(a, kInterruptable).addOption(inner, kInterruptable);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(cost, kInterruptable).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  for (int tick = 0; tick < 4; ++tick) {
    a->cost = tick % 2 == 0 ? 1.0 : -1.0;
    for (auto* probe : {a.get(), b.get(), c.get()}) probe->resetCounts();
    g.tick(World{tick}, Time{0.1 * tick});
    for (auto* probe : {a.get(), b.get(), c.get()}) {
      EXPECT_LE(probe->invocationCalls, 1) << probe->name() << " tick " << tick;
      EXPECT_LE(probe->commitmentCalls, 1) << probe->name() << " tick " << tick;
      EXPECT_LE(probe->commandCalls, 1) << probe->name() << " tick " << tick;
    }
  }
}

TEST(RuleS2, CommitmentIsOnlyAskedOfActiveNodes) {
  Probes p;
  auto a = p.make("A", false, true);
  auto b = p.make("B", true, true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(b);
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "B");
  EXPECT_EQ(a->commitmentCalls, 0);  // never active: nothing to commit to
  EXPECT_EQ(b->commitmentCalls, 0);  // not active before this tick
  g.tick({}, t1);
  EXPECT_EQ(b->commitmentCalls, 1);
  EXPECT_EQ(a->commitmentCalls, 0);
}

TEST(RuleS2, ScansStopAtTheFirstWitness) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(b);
  TestGraph g(root, probeVerifier());
  g.tick({}, t0);
  EXPECT_EQ(b->invocationCalls, 0);  // A1 found A; P1 selected A
  EXPECT_EQ(b->commandCalls, 0);
  EXPECT_EQ(g.trace().nodes[2].invocation, Truth::NotEvaluated);
}

TEST(RuleS3, AThrowingConditionCountsAsFalseAndNeverEscapes) {
  Probes p;
  auto a = p.make("A", true);
  a->throwInInvocation = true;
  auto b = p.make("B", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(b);
  TestGraph g(root, probeVerifier());
  Decision<Cmd> d;
  EXPECT_NO_THROW(d = g.tick({}, t0));
  EXPECT_EQ(chosen(d), "B");
  const auto& r = g.trace().nodes[static_cast<std::size_t>(g.indexOf("A"))];
  EXPECT_EQ(r.invocation, Truth::False);
  EXPECT_EQ(r.exception.view(), "A invocation failed");
}

TEST(RuleS3, AThrowingCommitmentCountsAsFalse) {
  Probes p;
  auto a = p.make("A", true, true);
  auto b = p.make("B", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(b).addOption(a);
  TestGraph g(root, probeVerifier());
  b->inv = false;
  EXPECT_EQ(chosen(g.tick({}, t0)), "A");
  a->inv = false;
  a->throwInCommitment = true;
  EXPECT_EQ(chosen(g.tick({}, t1)), "");  // A no longer applicable: com threw, inv false
}

TEST(RuleA1, ArbitratorIsInvocableIffAnOptionIs) {
  Probes p;
  auto a = p.make("A");
  auto b = p.make("B");
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a).addOption(b);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner);
  TestGraph g(root, probeVerifier());
  EXPECT_FALSE(g.tick({}, t0));
  EXPECT_EQ(g.trace().nodes[1].invocation, Truth::False);
  b->inv = true;
  EXPECT_EQ(chosen(g.tick({}, t1)), "B");
  EXPECT_EQ(g.trace().nodes[1].invocation, Truth::True);
}

TEST(RuleA1, SequenceIsInvocableIffItsFirstStepIs) {
  Probes p;
  auto s1 = p.make("S1", false);
  auto s2 = p.make("S2", true);
  auto seq = std::make_shared<Sequence>("Seq");
  seq->addOption(s1).addOption(s2);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(seq).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "SafeStop");
  EXPECT_EQ(g.trace().nodes[1].invocation, Truth::False);
  s1->inv = true;
  EXPECT_EQ(chosen(g.tick({}, t1)), "S1");
}

TEST(RuleA2, ArbitratorStaysCommittedWhileAnOptionIsApplicable) {
  Probes p;
  auto a = p.make("A", true, true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a);
  auto b = p.make("B", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(b).addOption(inner);
  TestGraph g(root, probeVerifier());
  b->inv = false;
  EXPECT_EQ(chosen(g.tick({}, t0)), "A");
  // Inner is committed through A's commitment although nothing is invocable; Inner is not
  // interruptable, so B (higher priority) must wait (A4).
  a->inv = false;
  b->inv = true;
  EXPECT_EQ(chosen(g.tick({}, t1)), "A");
  EXPECT_EQ(g.trace().nodes[static_cast<std::size_t>(g.indexOf("Inner"))].commitment, Truth::True);
  a->com = false;
  EXPECT_EQ(chosen(g.tick({}, t2)), "B");
}

TEST(RuleA3, AnActiveOptionStaysApplicableThroughItsCommitment) {
  Probes p;
  auto a = p.make("A", true, true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "A");
  a->inv = false;  // can no longer start, but may go on
  EXPECT_EQ(chosen(g.tick({}, t1)), "A");
  a->com = false;
  EXPECT_EQ(chosen(g.tick({}, t2)), "SafeStop");
}

TEST(RuleA3, AnInactiveOptionIsNotApplicableThroughCommitment) {
  Probes p;
  auto a = p.make("A", false, true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "SafeStop");
}

TEST(RuleA4, CommittedNonInterruptableOptionIsHeldAgainstHigherPriority) {
  Probes p;
  auto high = p.make("High", false);
  auto low = p.make("Low", true, true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(high).addOption(low);
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "Low");
  high->inv = true;
  EXPECT_EQ(chosen(g.tick({}, t1)), "Low");
  EXPECT_EQ(g.trace().nodes[0].selection, Selection::Held);
  EXPECT_EQ(high->invocationCalls, 2);  // once per tick (S1): by A1, then by A2
}

TEST(RuleA4, InterruptableOptionIsPreemptedAlthoughCommitted) {
  Probes p;
  auto high = p.make("High", false);
  auto low = p.make("Low", true, true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(high).addOption(low, kInterruptable);
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "Low");
  high->inv = true;
  EXPECT_EQ(chosen(g.tick({}, t1)), "High");
  EXPECT_EQ(g.trace().nodes[0].selection, Selection::FirstApplicable);
}

TEST(RuleA5, HeldOptionThatFailsVerificationFallsThrough) {
  Probes p;
  auto a = p.make("A", true, true);
  auto b = p.make("B", true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(b).addOption(a);
  TestGraph g(root, probeVerifier());
  b->inv = false;
  EXPECT_EQ(chosen(g.tick({}, t0)), "A");
  b->inv = true;
  a->accept = false;
  EXPECT_EQ(chosen(g.tick({}, t1)), "B");
  EXPECT_EQ(a->commandCalls, 2);  // once per tick, not again during the fall-through (V1)
  const auto& r = g.trace().nodes[static_cast<std::size_t>(g.indexOf("A"))];
  EXPECT_EQ(r.outcome, Outcome::Rejected);
  EXPECT_EQ(r.reason.view(), "probe says no");
}

TEST(RuleA6, NestedArbitratorYieldsTheCommandOfItsSelectedBehavior) {
  Probes p;
  auto a = p.make("A", true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a);
  auto outer = std::make_shared<Priority>("Outer");
  outer->addOption(inner);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(outer);
  TestGraph g(root, probeVerifier());
  const auto d = g.tick({}, t0);
  EXPECT_EQ(chosen(d), "A");
  EXPECT_EQ(d.leaf, g.indexOf("A"));
  EXPECT_EQ(g.activePath(), (std::vector<std::int32_t>{0, 1, 2, 3}));
}

TEST(RuleA6, FailureAtSeveralLevelsFallsThroughLevelByLevel) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", true);
  auto c = p.make("C", true);
  a->accept = false;
  b->throwInCommand = true;
  auto deep = std::make_shared<Priority>("Deep");
  deep->addOption(a).addOption(b);
  auto mid = std::make_shared<Priority>("Mid");
  mid->addOption(deep).addOption(c);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(mid).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "C");
  const auto& trace = g.trace();
  EXPECT_EQ(trace.nodes[static_cast<std::size_t>(g.indexOf("Deep"))].outcome, Outcome::NoDecision);
  EXPECT_EQ(trace.nodes[static_cast<std::size_t>(g.indexOf("B"))].outcome, Outcome::CommandThrew);
  c->accept = false;
  EXPECT_EQ(chosen(g.tick({}, t1)), "SafeStop");
}

TEST(RuleG1, ActivePathRunsFromRootToABehaviorOrIsEmpty) {
  Probes p;
  auto a = p.make("A", true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner);
  TestGraph g(root, probeVerifier());
  g.tick({}, t0);
  EXPECT_EQ(g.activePath(), (std::vector<std::int32_t>{0, 1, 2}));
  const auto s = g.state();
  EXPECT_TRUE(s.rootInControl);
  EXPECT_EQ(s.activeOption, (std::vector<std::int32_t>{0, 0, -1}));
  a->inv = false;
  EXPECT_FALSE(g.tick({}, t1));
  EXPECT_TRUE(g.activePath().empty());
  EXPECT_EQ(g.state().activeOption, (std::vector<std::int32_t>{-1, -1, -1}));
}

TEST(RuleG1, RestoreRejectsStatesThatBreakTheInvariant) {
  Probes p;
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(p.make("A", true));
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner).addOption(p.make("B", true));
  TestGraph g(root, probeVerifier());
  auto s = g.state();
  s.rootInControl = true;
  s.activeOption = {0, -1, -1, -1};  // Inner in control without an active option
  EXPECT_THROW(g.restore(s), std::invalid_argument);
  s.activeOption = {1, 0, -1, -1};  // Inner has an active option but is not in control
  EXPECT_THROW(g.restore(s), std::invalid_argument);
  s.activeOption = {0, 0, -1, -1};
  EXPECT_NO_THROW(g.restore(s));
  EXPECT_EQ(g.activePath(), (std::vector<std::int32_t>{0, 1, 2}));
  s.activeOption.pop_back();
  EXPECT_THROW(g.restore(s), std::invalid_argument);
}

TEST(RuleG1, RestoredStateContinuesExactlyLikeTheOriginal) {
  const auto run = [](TestGraph& g, std::vector<ProbePtr>& probes, int from, int to, std::vector<std::string>& out) {
    for (int k = from; k < to; ++k) {
      for (std::size_t i = 0; i < probes.size(); ++i) {
        probes[i]->inv = ((k + static_cast<int>(i)) % 3) != 0;
        probes[i]->com = ((k * 7 + static_cast<int>(i)) % 4) != 0;
        probes[i]->cost = static_cast<double>((k * 5 + static_cast<int>(i) * 3) % 7);
      }
      out.push_back(chosen(g.tick({}, Time{0.1 * k})));
    }
  };
  const auto make = [](Probes& p, std::vector<ProbePtr>& probes) {
    for (const char* n : {"A", "B", "C", "D"}) probes.push_back(p.make(n));
    auto cost = std::make_shared<Cost>("Cost", probeCost(), CostSettings{0.5, Time{0.0}});
    cost->addOption(probes[0], kInterruptable).addOption(probes[1]);
    auto random = std::make_shared<Random>("Random", 42);
    random->addOption(probes[2], 1.0, kInterruptable).addOption(probes[3], 2.0, kInterruptable);
    auto root = std::make_shared<Priority>("Root");
    root->addOption(cost, kInterruptable).addOption(random, kInterruptable).addOption(p.fallback());
    return root;
  };
  Probes p1, p2;
  std::vector<ProbePtr> probes1, probes2;
  TestGraph g1(make(p1, probes1), probeVerifier());
  TestGraph g2(make(p2, probes2), probeVerifier());
  std::vector<std::string> a, b, ignored;
  run(g1, probes1, 0, 20, a);
  run(g2, probes2, 0, 10, ignored);
  TestGraph g3(make(p2, probes2 = {}), probeVerifier());
  g3.restore(g2.state());
  b.assign(ignored.begin(), ignored.end());
  run(g3, probes2, 10, 20, b);
  EXPECT_EQ(a, b);
}

TEST(RuleG2, StateFollowsTheNewPathAndSinceOnlyMovesOnAChange) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", true);
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(a, kInterruptable).addOption(b, kInterruptable);
  auto c = p.make("C", false);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(c, kInterruptable).addOption(cost, kInterruptable);
  TestGraph g(root, probeVerifier());
  a->cost = 1.0;
  b->cost = 2.0;
  g.tick({}, t0);
  EXPECT_EQ(g.state().activeOption, (std::vector<std::int32_t>{1, -1, 0, -1, -1}));
  EXPECT_EQ(g.state().activeSince[2], 0.0);
  g.tick({}, t1);  // same option: since stays
  EXPECT_EQ(g.state().activeSince[2], 0.0);
  b->cost = 0.0;
  g.tick({}, t2);  // switch: since moves
  EXPECT_EQ(g.state().activeOption[2], 1);
  EXPECT_DOUBLE_EQ(g.state().activeSince[2], 0.2);
  c->inv = true;
  g.tick({}, t3);  // the cost arbitrator leaves the path: its active option and time are cleared
  EXPECT_EQ(g.state().activeOption, (std::vector<std::int32_t>{0, -1, -1, -1, -1}));
  EXPECT_EQ(g.state().activeSince[2], 0.0);
}

TEST(RuleG1, RestoreDropsTheTimeOfNodesWithoutAnActiveOption) {
  Probes p;
  auto inner = std::make_shared<Cost>("Inner", probeCost());
  inner->addOption(p.make("A", true));
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner).addOption(p.make("B", true));
  TestGraph g(root, probeVerifier());
  auto s = g.state();
  s.activeSince = {1.0, 2.0, 3.0, 4.0};
  g.restore(s);
  EXPECT_EQ(g.state().activeSince, (std::vector<double>{0.0, 0.0, 0.0, 0.0}));
}

TEST(RuleG3, ANodeMayHaveOnlyOnePlace) {
  Probes p;
  auto a = p.make("A", true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner).addOption(a);
  EXPECT_THROW(TestGraph(root, probeVerifier()), std::invalid_argument);
}

TEST(RuleG3, OptionsAreFrozenOnceAGraphRunsTheArbitrator) {
  Probes p;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(p.make("A", true));
  TestGraph g(root, probeVerifier());
  EXPECT_TRUE(root->frozen());
  EXPECT_THROW(root->addOption(p.make("B")), std::logic_error);
}

TEST(RuleG3, InvalidConstructionIsRejectedWithAClearError) {
  Probes p;
  auto root = std::make_shared<Priority>("Root");
  EXPECT_THROW(root->addOption(nullptr), std::invalid_argument);
  EXPECT_THROW(Random("R", 1).addOption(p.make("A"), 0.0), std::invalid_argument);
  EXPECT_THROW(Random("R", 1).addOption(p.make("A"), std::nan("")), std::invalid_argument);
  EXPECT_THROW(Cost("C", probeCost(), CostSettings{-1.0, Time{0.0}}), std::invalid_argument);
  EXPECT_THROW(Cost("C", probeCost(), CostSettings{0.0, Time{-1.0}}), std::invalid_argument);
  EXPECT_THROW(Cost("C", nullptr).addOption(p.make("A")), std::invalid_argument);
  EXPECT_THROW(p.make(""), std::invalid_argument);
}

TEST(RuleD1, ALeafCanBeTheRoot) {
  Probes p;
  auto a = p.make("A", true, true);
  TestGraph g(a, probeVerifier());
  EXPECT_EQ(chosen(g.tick({}, t0)), "A");
  EXPECT_EQ(a->gains, 1);
  a->inv = false;
  EXPECT_EQ(chosen(g.tick({}, t1)), "A");  // committed
  a->com = false;
  EXPECT_FALSE(g.tick({}, t2));
  EXPECT_EQ(a->losses, 1);
}

TEST(RuleD2, NoDecisionIsAValueWithItsReason) {
  Probes p;
  auto a = p.make("A", true);
  a->accept = false;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.make("B", false));
  TestGraph g(root, probeVerifier());
  const auto d = g.tick({}, t0);
  EXPECT_FALSE(d.decided());
  EXPECT_FALSE(d.command.has_value());
  EXPECT_EQ(d.leaf, -1);
  EXPECT_EQ(d.reason.view(), "no decision: no option applicable and accepted");
  EXPECT_FALSE(g.trace().decided);
  EXPECT_EQ(g.trace().nodes[1].outcome, Outcome::Rejected);
}

TEST(RuleD2, RootNotApplicableIsNoDecision) {
  Probes p;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(p.make("A"));
  TestGraph g(root, probeVerifier());
  const auto d = g.tick({}, t3);
  EXPECT_FALSE(d);
  EXPECT_EQ(d.reason.view(), "no decision: the root is not applicable");
}

TEST(RuleD2, EmptyArbitratorNeverDecides) {
  auto root = std::make_shared<Priority>("Root");
  TestGraph g(root, probeVerifier());
  EXPECT_FALSE(g.tick({}, t0));
}

}  // namespace
}  // namespace arbiter::arbitration::testing
