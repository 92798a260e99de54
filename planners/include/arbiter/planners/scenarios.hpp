#pragma once
// Synthetic road scenarios for tests, benchmarks and `arbiter plan`: a road of one or more
// lanes along straight pieces and circular arcs, with the ego and optional leaders and stops.

#include <vector>

#include <Eigen/Core>

#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

struct RoadScenarioOptions {
  double leadIn = 40.0;         ///< m of straight road before the arc (ego at 10 m)
  double radius = 0.0;          ///< m of the arc, 0 for a straight road; > 0 turns left
  double arcLength = 150.0;     ///< m
  double leadOut = 80.0;        ///< m of straight road after the arc
  double laneWidth = 3.5;
  int lanes = 2;                ///< lanes of the road, the ego drives on the rightmost
  bool corridorAllLanes = false;  ///< corridor over every lane (else only the ego lane)
  double speedLimit = 50.0 / 3.6;
  double egoSpeed = 50.0 / 3.6;
  double egoOffset = 0.0;       ///< m, lateral offset of the ego from its lane centre
  bool leader = false;
  double leaderGap = 40.0;      ///< m between the centres of ego and leader
  double leaderSpeed = 30.0 / 3.6;
  double stopAt = -1.0;         ///< m along the lane from the ego, < 0 for no stop object
  double corridorWidth = -1.0;  ///< > 0 overrides the corridor's width (tests of narrow ones)
};

struct RoadScenario {
  CorridorProblem problem;
  std::vector<std::vector<Eigen::Vector2d>> laneMarkings;  ///< every lane border, for drawing
};

RoadScenario makeRoadScenario(const RoadScenarioOptions& options);

/// The benchmark and `arbiter plan` example: a curved two-lane road (radius 120 m) at
/// 50 km/h with a leader at 30 km/h ahead.
RoadScenarioOptions curvedTwoLaneWithLeader();

/// Moves the scenario's time forward by dt: the ego to `ego` and the leaders along their
/// prediction (a receding-horizon step for warm-start benchmarks and closed-loop examples).
void advanceScenario(CorridorProblem& problem, const EgoState& ego);

}  // namespace arbiter::planners
