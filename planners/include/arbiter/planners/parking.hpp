#pragma once
// Parking paths for ParkNearGoal and LeaveGarage: a sampling-based planner (OMPL's RRT-Connect
// on a Reeds-Shepp state space with the vehicle's minimum turning radius, forward and reverse),
// then a curvature smoothing and a speed profile that keeps the steering rate within its limit.
// OMPL stays inside planners/src; docs/planners.md describes the method and why it was chosen.
//
// Determinism: every random number comes from generators seeded with ParkingProblem::seed (the
// state sampler, the planner's own generator) and the search stops after a number of
// iterations, not after a time, so one problem gives one path.

#include <functional>
#include <string>
#include <vector>

#include "arbiter/planners/failure_hook.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

struct PathPose {
  double x = 0.0;
  double y = 0.0;
  double heading = 0.0;    ///< rad, the vehicle's heading (also when reversing)
  double curvature = 0.0;  ///< 1/m, signed along the heading (left > 0)
  int direction = 1;       ///< +1 forward, -1 reverse
  double s = 0.0;          ///< m, arc length from the path's start
};

struct ParkingProblem {
  EgoState start;
  double goalX = 0.0;
  double goalY = 0.0;
  double goalHeading = 0.0;
  double turningRadius = 5.0;  ///< m, the vehicle's minimum (1 / VehicleParameters::maxCurvature)
  /// Validity of a pose (the vehicle's footprint at x, y, heading): inside the free space and
  /// clear of obstacles. Called many times: keep it cheap.
  std::function<bool(double x, double y, double heading)> valid;
  /// The planner samples poses within these bounds (m, map frame).
  double minX = 0.0, maxX = 0.0, minY = 0.0, maxY = 0.0;
  int iterations = 3000;  ///< OMPL iterations at most (deterministic termination)
  unsigned seed = 1;
  double resolution = 0.1;  ///< m between poses of the path and its validity checks
  // Smoothing and speed profile.
  double smoothingWindow = 2.0;   ///< m: curvature is averaged over this length (0: no smoothing)
  double wheelbase = 2.8;         ///< m
  double maxSteeringRate = 0.6;   ///< rad/s
  double maxSpeed = 1.5;          ///< m/s
  double acceleration = 0.5;      ///< m/s^2, also the deceleration into cusps and the goal
  double stepTime = 0.1;          ///< s between trajectory samples
  /// Fault injection (failure_hook.hpp): empty, the default, is off.
  FailureHook failureHook;
};

struct ParkingResult {
  bool ok = false;
  std::string message;          ///< why it failed
  std::string method;           ///< "direct reeds-shepp" or "ompl rrt-connect + shortcuts"
  std::vector<PathPose> path;   ///< smoothed, at `resolution`
  double length = 0.0;          ///< m
  int cusps = 0;                ///< direction changes
  int plannerIterations = 0;    ///< OMPL iterations used (0: the direct path was valid)
  double maxCurvatureRate = 0.0;  ///< 1/m^2, |dkappa/ds| of the smoothed path
  Trajectory trajectory;        ///< time-parametrized from start.time; speed < 0 when reversing
};

/// Plans the path and its trajectory. Never throws for an infeasible problem (ok = false, with
/// the reason); throws std::invalid_argument for malformed input (no validity function, empty
/// bounds, non-finite poses).
ParkingResult planParking(const ParkingProblem& problem);

/// The time-parametrized trajectory along a path (used by planParking; public for tests): each
/// direction segment accelerates to the allowed speed and stops at its end; at a cusp the vehicle
/// stands while it steers to the next segment's curvature at the steering rate.
Trajectory parkingTrajectory(const std::vector<PathPose>& path, const ParkingProblem& problem);

}  // namespace arbiter::planners
