#pragma once
// The graphs of examples/graphs/: PAPER.md's two graphs, described from the code of
// examples/paper_graphs.hpp, and broken variants of the experiment graph, each with the
// invariant it must violate and the lint findings it must raise.

#include <string>
#include <vector>

#include "arbiter/arbitration/arbitration.hpp"
#include "arbiter/examples/paper_graphs.hpp"

namespace arbiter::test {

namespace arb = arbiter::arbitration;
namespace ex = arbiter::examples;

struct ExampleGraph {
  std::string file;                     ///< under examples/graphs/
  arb::GraphStructure structure;
  std::vector<std::string> violated;    ///< invariants the proof must reject (empty: all hold)
  std::vector<std::string> lint;        ///< lint ids expected
};

inline std::shared_ptr<ex::ScriptedNode> urbanDriving() {
  auto urban = std::make_shared<arb::CostArbitrator<ex::ScriptedWorld, ex::ManeuverCommand>>(
      "UrbanDriving", ex::urbanCostEstimator(), arb::CostSettings{ex::kUrbanHysteresis, arb::Time{0.0}});
  urban->addOption(ex::scripted("FollowEgoLane"), ex::kInterruptable)
      .addOption(ex::scripted("ChangeLaneLeft", true))
      .addOption(ex::scripted("ChangeLaneRight", true));
  return urban;
}

inline std::vector<ExampleGraph> exampleGraphs() {
  using Priority = arb::PriorityArbitrator<ex::ScriptedWorld, ex::ManeuverCommand>;
  std::vector<ExampleGraph> out;
  out.push_back({"paper-automated-driving.json", arb::describe(*ex::automatedDrivingGraph()), {}, {}});
  out.push_back({"paper-experiment.json", arb::describe(*ex::experimentGraph()), {}, {}});

  {  // no SafeStop: the root ends in UrbanDriving
    auto root = std::make_shared<Priority>("AutomatedDriving");
    root->addOption(ex::scripted("ParkNearGoal"), ex::kInterruptable).addOption(urbanDriving(), ex::kInterruptable);
    out.push_back({"broken-no-safestop.json", arb::describe(*root), {"I1", "I2"}, {"L001"}});
  }
  {  // SafeStop not trusted: the verifier may reject it
    auto root = std::make_shared<Priority>("AutomatedDriving");
    root->addOption(ex::scripted("ParkNearGoal"), ex::kInterruptable)
        .addOption(urbanDriving(), ex::kInterruptable)
        .addOption(std::make_shared<ex::ScriptedBehavior>(
            "SafeStop", false, arb::Contracts{.alwaysInvocable = true, .neverCommits = false, .trusted = false, .noThrow = true}));
    out.push_back({"broken-safestop-untrusted.json", arb::describe(*root), {"I1", "I2"}, {"L001"}});
  }
  {  // SafeStop may throw
    auto root = std::make_shared<Priority>("AutomatedDriving");
    root->addOption(ex::scripted("ParkNearGoal"), ex::kInterruptable)
        .addOption(urbanDriving(), ex::kInterruptable)
        .addOption(std::make_shared<ex::ScriptedBehavior>(
            "SafeStop", false, arb::Contracts{.alwaysInvocable = true, .neverCommits = false, .trusted = true, .noThrow = false}));
    out.push_back({"broken-safestop-may-throw.json", arb::describe(*root), {"I1", "I2"}, {"L001"}});
  }
  {  // SafeStop nested under a sub-arbitrator that prefers ComfortStop
    auto fallbacks = std::make_shared<Priority>("Fallbacks");
    fallbacks->addOption(ex::scripted("ComfortStop")).addOption(ex::safeStop());
    auto root = std::make_shared<Priority>("AutomatedDriving");
    root->addOption(ex::scripted("ParkNearGoal"), ex::kInterruptable)
        .addOption(urbanDriving(), ex::kInterruptable)
        .addOption(fallbacks);
    out.push_back({"broken-safestop-nested.json", arb::describe(*root), {"I2"}, {"L001"}});
  }
  {  // SafeStop drawn at random: Fallbacks = random{ComfortStop, SafeStop} may draw ComfortStop
    auto fallbacks = std::make_shared<arb::RandomArbitrator<ex::ScriptedWorld, ex::ManeuverCommand>>("Fallbacks", 7);
    fallbacks->addOption(ex::scripted("ComfortStop")).addOption(ex::safeStop());
    auto root = std::make_shared<Priority>("AutomatedDriving");
    root->addOption(ex::scripted("ParkNearGoal"), ex::kInterruptable)
        .addOption(urbanDriving(), ex::kInterruptable)
        .addOption(fallbacks);
    out.push_back({"broken-safestop-drawn.json", arb::describe(*root), {"I2"}, {"L001"}});
  }
  {  // a shadowed fallback: StandStill, a last resort, comes before SafeStop
    auto root = std::make_shared<Priority>("AutomatedDriving");
    root->addOption(ex::scripted("ParkNearGoal"), ex::kInterruptable)
        .addOption(urbanDriving(), ex::kInterruptable)
        .addOption(std::make_shared<ex::ScriptedBehavior>("StandStill", false, arb::Contracts::lastResort()))
        .addOption(ex::safeStop());
    out.push_back({"broken-shadowed-fallback.json", arb::describe(*root), {"I2"}, {"L002"}});
  }
  return out;
}

}  // namespace arbiter::test
