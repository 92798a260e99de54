// The paper's graphs (PAPER.md) on scripted worlds: the experiment's decisions, the full
// automated-driving graph's nesting, printing, and determinism of traces.

#include <gtest/gtest.h>

#include <sstream>

#include "arbiter/examples/paper_graphs.hpp"

namespace arbiter::examples {
namespace {

using arb::Time;

std::string chosen(const arb::Decision<ManeuverCommand>& d) { return d ? d.command->behavior : ""; }

TEST(PaperExperiment, DecisionsFollowThePaperRun) {
  ScriptedGraph g(experimentGraph(), scriptedVerifier());
  std::vector<std::string> perPhase;
  Time now{0.0};
  for (const auto& phase : experimentScript()) {
    std::string last;
    for (int k = 0; k < phase.ticks; ++k, now += Time{0.1}) {
      const auto d = g.tick(phase.world, now);
      ASSERT_TRUE(d) << phase.description;  // I1 on the experiment graph
      last = chosen(d);
    }
    perPhase.push_back(last);
  }
  const std::vector<std::string> expected{
      "FollowEgoLane",   "ChangeLaneLeft",  "ChangeLaneLeft", "FollowEgoLane", "ChangeLaneRight",
      "ChangeLaneRight", "FollowEgoLane",   "ChangeLaneRight", "ChangeLaneRight", "FollowEgoLane",
      "ChangeLaneRight", "ChangeLaneRight", "FollowEgoLane",   "ParkNearGoal",   "ParkNearGoal",
      "SafeStop"};
  EXPECT_EQ(perPhase, expected);
}

TEST(PaperExperiment, PointECostsAreThePapersFigures) {
  ScriptedGraph g(experimentGraph(), scriptedVerifier());
  const auto script = experimentScript();
  const auto pointE = std::find_if(script.begin(), script.end(), [](const ScriptPhase& p) {
    return std::string_view(p.description).starts_with("point E");
  });
  ASSERT_NE(pointE, script.end());
  g.tick(script.front().world, Time{0.0});  // FollowEgoLane active
  g.tick(pointE->world, Time{0.1});
  const auto& trace = g.trace();
  const auto& follow = trace.nodes[static_cast<std::size_t>(g.indexOf("FollowEgoLane"))];
  const auto& right = trace.nodes[static_cast<std::size_t>(g.indexOf("ChangeLaneRight"))];
  EXPECT_NEAR(follow.cost, -15.0, 1e-9);
  EXPECT_NEAR(right.cost, -28.4, 1e-9);
  EXPECT_EQ(g.node(trace.selectedLeaf).name(), "ChangeLaneRight");
}

TEST(PaperAutomatedDriving, HasTwentyBehaviorsUnderSevenArbitrators) {
  ScriptedGraph g(automatedDrivingGraph(), scriptedVerifier());
  int behaviors = 0;
  int arbitrators = 0;
  for (const auto& n : g.structure()) (n.kind == arb::NodeKind::Behavior ? behaviors : arbitrators)++;
  EXPECT_EQ(behaviors, 20);
  EXPECT_EQ(arbitrators, 7);
}

TEST(PaperAutomatedDriving, EmergencyPreemptsUrbanDrivingAndMergeRunsAsASequence) {
  ScriptedGraph g(automatedDrivingGraph(), scriptedVerifier());
  ScriptedWorld w;
  w.values["FollowEgoLane"] = {true, true, 30.0, 1, true};
  w.values["ApproachGapLeft"] = {true, true, 40.0, 0, true};
  EXPECT_EQ(chosen(g.tick(w, Time{0.0})), "ApproachGapLeft");  // -40 < -20
  w.values["ApproachGapLeft"].commitment = false;
  w.values["IndicateIntentionLeft"] = {true, true, 40.0, 0, true};
  EXPECT_EQ(chosen(g.tick(w, Time{0.1})), "IndicateIntentionLeft");
  w.values["EvadeObject"] = {true, false, 10.0, 0, true};
  w.values["EmergencyStop"] = {true, false, 5.0, 0, true};
  EXPECT_EQ(chosen(g.tick(w, Time{0.2})), "EvadeObject");  // higher priority, lower cost
  w.values["EvadeObject"].accepted = false;
  EXPECT_EQ(chosen(g.tick(w, Time{0.3})), "EmergencyStop");
  w.values["EmergencyStop"].accepted = false;
  // Emergency fails: back to urban driving, where the merge sequence re-enters at its first step.
  EXPECT_EQ(chosen(g.tick(w, Time{0.4})), "ApproachGapLeft");
  for (auto& [name, v] : w.values) v.accepted = false;
  EXPECT_EQ(chosen(g.tick(w, Time{0.5})), "SafeStop");
}

TEST(PaperAutomatedDriving, SameInputsGiveTheSameTraces) {
  ScriptedGraph a(automatedDrivingGraph(), scriptedVerifier());
  ScriptedGraph b(automatedDrivingGraph(), scriptedVerifier());
  for (const auto& phase : experimentScript()) {
    for (int k = 0; k < phase.ticks; ++k) {
      a.tick(phase.world, Time{0.1 * k});
      b.tick(phase.world, Time{0.1 * k});
      std::ostringstream ta, tb;
      arb::printTrace(ta, a.structure(), a.trace());
      arb::printTrace(tb, b.structure(), b.trace());
      ASSERT_EQ(ta.str(), tb.str());
    }
  }
}

TEST(Print, TraceTreeMarksTheActivePathAndReasons) {
  ScriptedGraph g(experimentGraph(), scriptedVerifier());
  const auto script = experimentScript();
  g.tick(script[0].world, Time{0.0});
  g.tick(script[1].world, Time{0.1});
  std::ostringstream out;
  arb::printTrace(out, g.structure(), g.trace());
  const auto text = out.str();
  EXPECT_NE(text.find("tick 2  t=0.10s  decision: ChangeLaneLeft"), std::string::npos) << text;
  EXPECT_NE(text.find(">   UrbanDriving [cost]"), std::string::npos) << text;
  EXPECT_NE(text.find("+     ChangeLaneLeft"), std::string::npos) << text;
  EXPECT_NE(text.find("-     FollowEgoLane"), std::string::npos) << text;
  EXPECT_NE(text.find("cost=-35.00 effective=-36.00"), std::string::npos) << text;
  EXPECT_NE(text.find("lowest cost: ChangeLaneLeft"), std::string::npos) << text;
  EXPECT_NE(text.find("SafeStop  (not evaluated)"), std::string::npos) << text;
}

TEST(Print, StructureListsKindsFlagsAndContracts) {
  ScriptedGraph g(experimentGraph(), scriptedVerifier());
  std::ostringstream out;
  arb::printStructure(out, g.structure());
  EXPECT_NE(out.str().find("  UrbanDriving [cost]  interruptable  hysteresis=1 min-dwell=0s"), std::string::npos);
  EXPECT_NE(out.str().find("SafeStop  {always-invocable,trusted,no-throw}"), std::string::npos);
}

TEST(Trace, TracingOffKeepsDecisionsIdentical) {
  ScriptedGraph on(automatedDrivingGraph(), scriptedVerifier());
  ScriptedGraph off(automatedDrivingGraph(), scriptedVerifier(), arb::GraphOptions{.trace = false});
  EXPECT_FALSE(off.tracing());
  Time now{0.0};
  for (const auto& phase : experimentScript()) {
    for (int k = 0; k < phase.ticks; ++k, now += Time{0.1}) {
      const auto a = on.tick(phase.world, now);
      const auto b = off.tick(phase.world, now);
      EXPECT_EQ(chosen(a), chosen(b));
      EXPECT_EQ(a.leaf, b.leaf);
    }
  }
  EXPECT_EQ(off.trace().nodes[0].outcome, arb::Outcome::NotEvaluated);  // records not filled
  EXPECT_TRUE(off.trace().decided);
}

TEST(Structure, DescribeMatchesTheGraphAndRebuildsTheSameGraph) {
  auto root = automatedDrivingGraph();
  const auto described = arb::describe(*root);
  ScriptedGraph g(root, scriptedVerifier());
  ASSERT_EQ(described.size(), g.structure().size());
  for (std::size_t i = 0; i < described.size(); ++i) {
    EXPECT_EQ(described[i].name, g.structure()[i].name);
    EXPECT_EQ(described[i].children, g.structure()[i].children);
  }
  EXPECT_NO_THROW(arb::validateStructure(described));
  auto rebuilt = arb::buildAbstract(described);
  EXPECT_EQ(arb::describe(*rebuilt).size(), described.size());
}

TEST(Structure, ValidationNamesTheNodeAndTheProblem) {
  auto s = arb::describe(*experimentGraph());
  s[3].parent = 0;  // FollowEgoLane (UrbanDriving's first option) claims the wrong parent
  try {
    arb::validateStructure(s);
    FAIL() << "accepted a broken structure";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("'UrbanDriving'"), std::string::npos) << e.what();
  }
  s = arb::describe(*experimentGraph());
  s[1].children.push_back(1);
  EXPECT_THROW(arb::validateStructure(s), std::invalid_argument);
}

}  // namespace
}  // namespace arbiter::examples
