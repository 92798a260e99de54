#pragma once
// The two graphs of PAPER.md, built from table-driven behaviors that stand in for the real
// driving behaviors: the experiment graph and the full automated-driving graph. The behaviors
// read their conditions and command from a `ScriptedWorld`, so a test, the demo and the
// benchmarks can drive every branch of the graphs without a map.

#include <array>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "arbiter/arbitration/arbitration.hpp"

namespace arbiter::examples {

namespace arb = arbiter::arbitration;

/// What one scripted behavior says in the current tick.
struct ScriptedValues {
  bool invocation = false;
  bool commitment = false;
  /// Expected speed on the behavior's corridor (PAPER.md's v_hat), km/h.
  double vHatKmh = 0.0;
  /// Lane changes still needed to follow the route from the end of the corridor.
  int laneChangesNeeded = 0;
  bool accepted = true;  ///< the verifier's verdict on its command
};

/// The environment of the scripted graphs: the values of each behavior, by name. A behavior
/// missing from the map is neither invocable nor committed.
struct ScriptedWorld {
  std::map<std::string, ScriptedValues, std::less<>> values;

  [[nodiscard]] const ScriptedValues& of(std::string_view name) const {
    static const ScriptedValues none{};
    const auto it = values.find(name);
    return it == values.end() ? none : it->second;
  }
};

/// The command of the scripted behaviors: a maneuver with what the UrbanDriving cost needs.
struct ManeuverCommand {
  const char* behavior = "";  ///< points to the behavior's name (stable for the graph's life)
  double vHatKmh = 0.0;
  int laneChangesNeeded = 0;
  bool laneChange = false;
  bool accepted = true;
};

/// PAPER.md's UrbanDriving cost: J = -v_hat + n_LCNeeded * J_LCNeeded (+ J_LCManeuver for a
/// lane change), with J_LCNeeded = 10 km/h and J_LCManeuver = 5 km/h.
inline constexpr double kLaneChangeNeededCost = 10.0;
inline constexpr double kLaneChangeManeuverCost = 5.0;
inline double urbanDrivingCost(const ManeuverCommand& c) {
  return -c.vHatKmh + c.laneChangesNeeded * kLaneChangeNeededCost + (c.laneChange ? kLaneChangeManeuverCost : 0.0);
}

using ScriptedGraph = arb::Graph<ScriptedWorld, ManeuverCommand>;
using ScriptedNode = arb::Node<ScriptedWorld, ManeuverCommand>;

/// A behavior that reads its conditions and command from the world by its own name.
class ScriptedBehavior final : public arb::Behavior<ScriptedWorld, ManeuverCommand> {
 public:
  ScriptedBehavior(std::string name, bool laneChange, arb::Contracts contracts = {})
      : Behavior(std::move(name), contracts), laneChange_(laneChange) {}

  bool invocation(const ScriptedWorld& w, arb::Time) override {
    return contracts().alwaysInvocable || w.of(name()).invocation;
  }
  bool commitment(const ScriptedWorld& w, arb::Time) override { return w.of(name()).commitment; }
  ManeuverCommand command(const ScriptedWorld& w, arb::Time) override {
    const auto& v = w.of(name());
    return ManeuverCommand{name().c_str(), v.vHatKmh, v.laneChangesNeeded, laneChange_, v.accepted};
  }

 private:
  bool laneChange_;
};

/// The verifier of the scripted graphs: the world says which commands pass.
inline arb::Verifier<ScriptedWorld, ManeuverCommand> scriptedVerifier() {
  return [](const ScriptedWorld&, const ManeuverCommand& c, arb::Time) {
    return c.accepted ? arb::Verdict::accept() : arb::Verdict::reject("scripted rejection");
  };
}

inline std::shared_ptr<ScriptedBehavior> scripted(std::string name, bool laneChange = false) {
  return std::make_shared<ScriptedBehavior>(std::move(name), laneChange);
}
inline std::shared_ptr<ScriptedBehavior> safeStop() {
  return std::make_shared<ScriptedBehavior>("SafeStop", false, arb::Contracts::lastResort());
}

inline arb::CostEstimator<ScriptedWorld, ManeuverCommand> urbanCostEstimator() {
  return [](const ScriptedWorld&, const ManeuverCommand& c, arb::Time) { return urbanDrivingCost(c); };
}

/// Hysteresis of the UrbanDriving cost arbitrator, km/h of cost.
inline constexpr double kUrbanHysteresis = 1.0;

/// Following a lane, and the driving modes under the root, give way to a better option at any
/// tick; lane changes, merges and parking keep control while committed.
inline constexpr arb::OptionFlags kInterruptable{arb::OptionFlag::Interruptable};

/// PAPER.md's experiment graph:
/// AutomatedDriving = priority(ParkNearGoal, UrbanDriving = cost{FollowEgoLane, ChangeLaneLeft,
/// ChangeLaneRight}, SafeStop).
inline std::shared_ptr<ScriptedNode> experimentGraph() {
  auto urban = std::make_shared<arb::CostArbitrator<ScriptedWorld, ManeuverCommand>>(
      "UrbanDriving", urbanCostEstimator(), arb::CostSettings{kUrbanHysteresis, arb::Time{0.0}});
  urban->addOption(scripted("FollowEgoLane"), kInterruptable)
      .addOption(scripted("ChangeLaneLeft", true))
      .addOption(scripted("ChangeLaneRight", true));
  auto root = std::make_shared<arb::PriorityArbitrator<ScriptedWorld, ManeuverCommand>>("AutomatedDriving");
  root->addOption(scripted("ParkNearGoal"), kInterruptable).addOption(urban, kInterruptable).addOption(safeStop());
  return root;
}

/// PAPER.md's full automated-driving graph (20 behaviors under 7 arbitrators):
/// AutomatedDriving = priority(AvoidCollisionInLastResort, Parking, CrossIntersection,
/// UrbanDriving, HighwayDriving, SafeStop).
inline std::shared_ptr<ScriptedNode> automatedDrivingGraph() {
  using Cost = arb::CostArbitrator<ScriptedWorld, ManeuverCommand>;
  using Priority = arb::PriorityArbitrator<ScriptedWorld, ManeuverCommand>;
  using Sequence = arb::SequenceArbitrator<ScriptedWorld, ManeuverCommand>;

  // Expected damage stands in as the scripted v_hat (higher v_hat, lower cost).
  auto avoid = std::make_shared<Cost>("AvoidCollisionInLastResort", urbanCostEstimator());
  avoid->addOption(scripted("EmergencyStop")).addOption(scripted("EvadeObject"));

  auto parking = std::make_shared<Priority>("Parking");
  parking->addOption(scripted("LeaveGarage")).addOption(scripted("ParkNearGoal"));

  const auto merge = [](const std::string& side) {
    auto seq = std::make_shared<Sequence>("MergeIntoLane" + side);
    seq->addOption(scripted("ApproachGap" + side))
        .addOption(scripted("IndicateIntention" + side))
        .addOption(scripted("MergeIntoGap" + side, true));
    return seq;
  };
  auto urban = std::make_shared<Cost>("UrbanDriving", urbanCostEstimator(),
                                      arb::CostSettings{kUrbanHysteresis, arb::Time{0.0}});
  urban->addOption(scripted("FollowEgoLane"), kInterruptable)
      .addOption(scripted("ChangeLaneLeft", true))
      .addOption(scripted("ChangeLaneRight", true))
      .addOption(merge("Left"))
      .addOption(merge("Right"));

  auto highway = std::make_shared<Cost>("HighwayDriving", urbanCostEstimator(),
                                        arb::CostSettings{kUrbanHysteresis, arb::Time{0.0}});
  highway->addOption(scripted("MergeOntoHighway"))
      .addOption(scripted("FollowHighwayLane"), kInterruptable)
      .addOption(scripted("ChangeHighwayLaneLeft", true))
      .addOption(scripted("ChangeHighwayLaneRight", true))
      .addOption(scripted("ExitFromHighway"));

  auto root = std::make_shared<Priority>("AutomatedDriving");
  root->addOption(avoid, kInterruptable)
      .addOption(parking, kInterruptable)
      .addOption(scripted("CrossIntersection"), kInterruptable)
      .addOption(urban, kInterruptable)
      .addOption(highway, kInterruptable)
      .addOption(safeStop());
  return root;
}

/// One phase of the experiment's script: what each behavior says for `ticks` ticks.
struct ScriptPhase {
  const char* description;
  int ticks;
  ScriptedWorld world;
};

/// The experiment of PAPER.md as a script over the experiment graph: leaving the parking lot,
/// a lane change before a turn, point E (FollowEgoLane's corridor ends after 74 m: J = -15.0;
/// ChangeLaneRight's is 243 m: J = -28.4), two consecutive lane changes emerging from the route
/// cost, stopping in the last lanelet, parking, and SafeStop at standstill.
inline std::vector<ScriptPhase> experimentScript() {
  const auto v = [](bool inv, bool com, double vHat, int needed) { return ScriptedValues{inv, com, vHat, needed, true}; };
  std::vector<ScriptPhase> phases;
  const auto phase = [&](const char* what, int ticks, std::map<std::string, ScriptedValues, std::less<>> values) {
    phases.push_back({what, ticks, ScriptedWorld{std::move(values)}});
  };
  phase("leaving the campus parking lot onto the road", 3, {{"FollowEgoLane", v(true, true, 40.0, 0)}});
  phase("a left turn ahead: the route needs the left lane", 2,
        {{"FollowEgoLane", v(true, true, 45.0, 1)}, {"ChangeLaneLeft", v(true, false, 42.0, 0)}});
  phase("changing to the left lane (committed)", 3,
        {{"FollowEgoLane", v(true, true, 45.0, 1)}, {"ChangeLaneLeft", v(false, true, 42.0, 0)}});
  phase("turning left", 2, {{"FollowEgoLane", v(true, true, 30.0, 0)}});
  phase("point E: on the leftmost lane, the route turns right", 2,
        {{"FollowEgoLane", v(true, true, 25.0, 1)}, {"ChangeLaneRight", v(true, false, 33.4, 0)}});
  phase("changing right (committed)", 3,
        {{"FollowEgoLane", v(true, true, 25.0, 1)}, {"ChangeLaneRight", v(false, true, 33.4, 0)}});
  phase("turning right", 2, {{"FollowEgoLane", v(true, true, 30.0, 0)}});
  phase("after the turn: the route needs two lane changes to the right", 2,
        {{"FollowEgoLane", v(true, true, 50.0, 2)}, {"ChangeLaneRight", v(true, false, 50.0, 1)}});
  phase("first lane change (committed)", 2,
        {{"FollowEgoLane", v(true, true, 50.0, 2)}, {"ChangeLaneRight", v(false, true, 50.0, 1)}});
  phase("on the middle lane, the gap to the right not yet safe", 2, {{"FollowEgoLane", v(true, true, 50.0, 1)}});
  phase("the gap is safe", 1,
        {{"FollowEgoLane", v(true, true, 50.0, 1)}, {"ChangeLaneRight", v(true, false, 50.0, 0)}});
  phase("second lane change (committed)", 2,
        {{"FollowEgoLane", v(true, true, 50.0, 1)}, {"ChangeLaneRight", v(false, true, 50.0, 0)}});
  phase("following the route to the goal", 3, {{"FollowEgoLane", v(true, true, 50.0, 0)}});
  phase("stopped in the last lanelet, the parking lot is near", 2,
        {{"FollowEgoLane", v(true, true, 0.0, 0)}, {"ParkNearGoal", v(true, false, 5.0, 0)}});
  phase("parking (committed until the parking pose is reached)", 3,
        {{"FollowEgoLane", v(false, false, 0.0, 0)}, {"ParkNearGoal", v(false, true, 5.0, 0)}});
  phase("parked: nothing else is applicable, SafeStop holds the standstill", 3, {});
  return phases;
}

}  // namespace arbiter::examples
