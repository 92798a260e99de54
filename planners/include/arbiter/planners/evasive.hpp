#pragma once
// EvadeObject: lateral evasive trajectories (quintic lateral offsets over a few durations and
// offsets, optionally while braking), each checked against the predicted objects with the
// geometry module's time-aligned collision checks (arbiter::geometry::CollisionChecker).

#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

struct EvasiveOptions {
  std::vector<double> offsets{-3.5, -2.5, -1.5, 1.5, 2.5, 3.5};  ///< m, left > 0
  std::vector<double> durations{1.5, 2.5, 3.5};                  ///< s of the lateral move
  std::vector<double> decelerations{0.0, 4.0};                   ///< m/s^2 while evading
  double horizon = 5.0;     ///< s
  double stepTime = 0.1;    ///< s
  double maxLateralAcceleration = 6.0;  ///< m/s^2, limit of an evasive manoeuvre
};

struct EvasiveCandidate {
  double lateralOffset = 0.0;  ///< m relative to the ego's current offset, left > 0
  double duration = 0.0;
  double deceleration = 0.0;
  Trajectory trajectory;
  bool collisionFree = false;
  std::optional<double> collisionTime;   ///< absolute time of the first overlap
  std::string collisionObject;           ///< id of the object hit first
  double minDistance = 0.0;              ///< m, box to box over the trajectory (0 on collision)
  std::string closestObject;
  double maxLateralAcceleration = 0.0;  ///< m/s^2 over the trajectory
  bool withinLimits = false;  ///< lateral acceleration and curvature within the limits
};

/// Every combination of offset, duration and deceleration, in that order. The ego follows
/// `path` (its lane's centre line) at its current offset plus the quintic offset, which starts
/// and ends with zero lateral speed and acceleration.
std::vector<EvasiveCandidate> evasiveCandidates(const EgoState& ego,
                                                const std::vector<Eigen::Vector2d>& path,
                                                const std::vector<ObjectPrediction>& objects,
                                                const VehicleParameters& vehicle,
                                                const EvasiveOptions& options = {});

/// The collision-free candidate within limits with the largest minimum distance (ties: the
/// smaller offset, then the shorter duration); nullopt when there is none.
std::optional<std::size_t> bestEvasiveCandidate(const std::vector<EvasiveCandidate>& candidates);

}  // namespace arbiter::planners
