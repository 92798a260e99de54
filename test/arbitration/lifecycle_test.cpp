// Rules L1-L4 (lifecycle) and C1-C5 (contract monitors).

#include <gtest/gtest.h>

#include <limits>

#include "probe.hpp"

namespace arbiter::arbitration::testing {
namespace {

Time at(int tick) { return Time{0.1 * tick}; }

TEST(RuleL1, GainControlOnceWhenSelectedRootFirst) {
  Probes p;
  auto a = p.make("A", true, true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner);
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  g.tick({}, at(1));
  g.tick({}, at(2));
  EXPECT_EQ(*p.events, (Events{"+A"}));  // probes log only themselves; arbitrators are silent
  EXPECT_EQ(a->gains, 1);
  EXPECT_TRUE(g.trace().nodes[2].activeBefore);
  EXPECT_TRUE(g.trace().nodes[2].activeAfter);
  EXPECT_FALSE(g.trace().nodes[2].gainedControl);
}

TEST(RuleL2, LoseBeforeGainDeepestFirst) {
  Probes p;
  auto a = p.make("A", true);
  auto b = p.make("B", false);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(b, kInterruptable).addOption(a, kInterruptable);
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  b->inv = true;
  g.tick({}, at(1));
  EXPECT_EQ(*p.events, (Events{"+A", "-A", "+B"}));
  EXPECT_TRUE(g.trace().nodes[2].lostControl);
  EXPECT_TRUE(g.trace().nodes[1].gainedControl);
}

TEST(RuleL2, FailingActiveOptionLosesControlExactlyOnce) {
  // The reference library notified loss twice on one failure path and could hand a command to
  // an option that never gained control again. Here: one loss, and a fresh gain on re-entry.
  Probes p;
  auto a = p.make("A", true, true);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  a->accept = false;
  EXPECT_EQ(chosen(g.tick({}, at(1))), "SafeStop");
  EXPECT_EQ(chosen(g.tick({}, at(2))), "SafeStop");
  a->accept = true;
  EXPECT_EQ(chosen(g.tick({}, at(3))), "A");
  EXPECT_EQ(*p.events, (Events{"+A", "-A", "+SafeStop", "-SafeStop", "+A"}));
}

TEST(RuleL2, NoDecisionReleasesEveryNode) {
  Probes p;
  auto a = p.make("A", true);
  auto inner = std::make_shared<Sequence>("Inner");
  inner->addOption(a);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner);
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  a->inv = false;
  EXPECT_FALSE(g.tick({}, at(1)));
  EXPECT_EQ(*p.events, (Events{"+A", "-A"}));
  for (std::size_t i = 0; i < g.size(); ++i) EXPECT_FALSE(g.inControl(static_cast<std::int32_t>(i)));
}

TEST(RuleL3, StayingInControlGivesNoNotification) {
  Probes p;
  auto a = p.make("A", true);
  auto cost = std::make_shared<Cost>("Cost", probeCost());
  cost->addOption(a, kInterruptable).addOption(p.make("B", true), kInterruptable);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(cost);
  TestGraph g(root, probeVerifier());
  for (int k = 0; k < 5; ++k) g.tick({}, at(k));
  EXPECT_EQ(*p.events, (Events{"+A"}));
}

TEST(RuleL4, LifecycleExceptionsAreRecordedAndDoNotChangeTheDecision) {
  Probes p;
  auto a = p.make("A", true);
  a->throwInGain = true;
  a->throwInLose = true;
  auto b = p.make("B", false);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(b, kInterruptable).addOption(a, kInterruptable);
  TestGraph g(root, probeVerifier());
  Decision<Cmd> d;
  EXPECT_NO_THROW(d = g.tick({}, at(0)));
  EXPECT_EQ(chosen(d), "A");
  EXPECT_EQ(g.trace().nodes[2].exception.view(), "A gain failed");
  EXPECT_TRUE(g.inControl(2));
  b->inv = true;
  EXPECT_NO_THROW(d = g.tick({}, at(1)));
  EXPECT_EQ(chosen(d), "B");
  EXPECT_FALSE(g.inControl(2));
  EXPECT_EQ(g.trace().nodes[2].exception.view(), "A lose failed");
}

TEST(RuleL4, ResetReleasesThePathDeepestFirst) {
  Probes p;
  auto a = p.make("A", true);
  auto inner = std::make_shared<Priority>("Inner");
  inner->addOption(a);
  auto root = std::make_shared<Priority>("Root");
  root->addOption(inner);
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  g.reset({}, at(1));
  EXPECT_EQ(*p.events, (Events{"+A", "-A"}));
  EXPECT_TRUE(g.activePath().empty());
  EXPECT_EQ(g.state().tick, 0u);
  g.tick({}, at(2));
  EXPECT_EQ(a->gains, 2);
}

TEST(RuleC1, AlwaysInvocableBreachIsRecorded) {
  Probes p;
  auto a = p.make("A", false, false, Contracts{.alwaysInvocable = true});
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  EXPECT_TRUE(has(g.trace().nodes[1].violations, ContractViolation::NotInvocable));
  EXPECT_TRUE(g.trace().anyContractViolation());
  a->inv = true;
  g.tick({}, at(1));
  EXPECT_FALSE(g.trace().anyContractViolation());
}

TEST(RuleC2, NeverCommitsBreachIsRecorded) {
  Probes p;
  auto a = p.make("A", true, true, Contracts{.neverCommits = true});
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a);
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  EXPECT_FALSE(g.trace().anyContractViolation());  // commitment not asked yet (S2)
  g.tick({}, at(1));
  EXPECT_TRUE(has(g.trace().nodes[1].violations, ContractViolation::Committed));
}

TEST(RuleC3, TrustedIsAPermissionNotAPromise) {
  Probes p;
  auto stop = p.make("Stop", true, false, Contracts{.trusted = true});
  stop->throwInCommand = true;  // trusted does not make a throwing command succeed
  auto root = std::make_shared<Priority>("Root");
  root->addOption(stop);
  TestGraph g(root, [](const World&, const Cmd&, Time) { return Verdict::reject("never"); });
  EXPECT_FALSE(g.tick({}, at(0)));
  EXPECT_EQ(g.trace().nodes[1].outcome, Outcome::CommandThrew);
  EXPECT_FALSE(g.trace().anyContractViolation());  // no promise was broken
  stop->throwInCommand = false;
  EXPECT_EQ(chosen(g.tick({}, at(1))), "Stop");  // exempt from the verifier that rejects all
}

TEST(RuleC4, NoThrowBreachIsRecordedForEveryKindOfCall) {
  Probes p;
  auto a = p.make("A", true, false, Contracts{.noThrow = true});
  a->throwInCommand = true;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  EXPECT_TRUE(has(g.trace().nodes[1].violations, ContractViolation::Threw));
  a->throwInCommand = false;
  a->throwInInvocation = true;
  g.tick({}, at(1));
  EXPECT_TRUE(has(g.trace().nodes[1].violations, ContractViolation::Threw));
}

TEST(RuleC4, UndeclaredContractsAreNotBreached) {
  Probes p;
  auto a = p.make("A", false, true);
  a->throwInCommand = true;
  auto root = std::make_shared<Priority>("Root");
  root->addOption(a).addOption(p.fallback());
  TestGraph g(root, probeVerifier());
  g.tick({}, at(0));
  g.tick({}, at(1));
  EXPECT_FALSE(g.trace().anyContractViolation());
}

TEST(RuleC5, FiniteCostBreachIsRecordedOnTheCostArbitratorAndChangesNothing) {
  // C5 is a promise of the estimators; a NaN estimate or a throwing estimator breaks it. The
  // option still fails (K2): monitors only record.
  for (const bool declared : {false, true}) {
    Probes p;
    auto a = p.make("A", true);
    auto b = p.make("B", true);
    auto cost = std::make_shared<Cost>("Cost", probeCost(), CostSettings{.finiteCost = declared});
    cost->addOption(a).addOption(b, {}, [](const World&, const Cmd&, Time) -> double { throw std::runtime_error("none"); });
    auto root = std::make_shared<Priority>("Root");
    root->addOption(cost).addOption(p.fallback());
    TestGraph g(root, probeVerifier());
    a->cost = std::numeric_limits<double>::quiet_NaN();
    EXPECT_EQ(chosen(g.tick({}, at(0))), "SafeStop");
    EXPECT_EQ(has(g.trace().nodes[1].violations, ContractViolation::CostNotFinite), declared);
    EXPECT_EQ(g.trace().nodes[2].outcome, Outcome::CostFailed);
    a->cost = 1.0;  // finite costs keep the promise
    b->inv = false;
    EXPECT_EQ(chosen(g.tick({}, at(1))), "A");
    EXPECT_FALSE(g.trace().anyContractViolation());
    EXPECT_EQ(describe(*root)[1].finiteCost, declared);
  }
}

}  // namespace
}  // namespace arbiter::arbitration::testing
