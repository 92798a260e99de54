#pragma once
// Independent constraint checker of trajectories: works on the Cartesian trajectory and the
// corridor polylines only (no reference grid, no Frenet model, nothing of the solver), so it
// catches errors of the optimizer's model as well as of its implementation. Behaviors can use
// it as their command verifier.

#include <string>
#include <vector>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

struct CheckTolerances {
  double position = 0.02;       ///< m, footprint against bounds, stops
  double speed = 0.05;          ///< m/s
  double acceleration = 0.3;    ///< m/s^2 (finite differences of speed)
  double jerk = 0.5;            ///< m/s^3 (finite differences of acceleration)
  double curvature = 0.01;      ///< 1/m
  double lateralAcceleration = 0.15;  ///< m/s^2
};

struct CheckReport {
  bool ok() const { return violations.empty(); }
  std::vector<std::string> violations;  ///< one line each: what, at which time, by how much
  double minBoundClearance = 0.0;       ///< m, smallest distance of a footprint corner to a bound
  double minLeaderDistance = 0.0;       ///< m, bumper to bumper (infinity without leaders)
  double maxLateralAcceleration = 0.0;
};

/// Checks time steps, kinematic consistency (positions against heading and speed), speed,
/// acceleration, jerk, curvature and lateral acceleration limits, the footprint rectangle
/// inside the corridor, the standstill distance to leaders and the stop objects.
CheckReport checkTrajectory(const CorridorProblem& problem, const VehicleParameters& vehicle,
                            const PlannerOptions& options, const Trajectory& trajectory,
                            const CheckTolerances& tolerances = {});

}  // namespace arbiter::planners
