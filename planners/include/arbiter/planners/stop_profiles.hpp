#pragma once
// Stop trajectories for the fallback behaviors. Both never fail: whatever the input, they
// return a finite trajectory that ends at standstill (degenerate paths fall back to a straight
// line along the ego heading; non-finite ego values are sanitized).

#include <vector>

#include <Eigen/Core>

#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

struct StopProfileOptions {
  double deceleration = 3.0;   ///< m/s^2 (positive), target deceleration of SafeStop
  double jerk = 2.0;           ///< m/s^3, bound of SafeStop's jerk (build-up and release)
  double stepTime = 0.1;       ///< s
  double minDuration = 5.0;    ///< s, the trajectory covers at least this long
  double hold = 1.0;           ///< s at standstill after stopping
  double maxDuration = 60.0;   ///< s, cap of the trajectory length
};

/// SafeStop: comfortable stop along `path` (the current lane's centre line, in the direction of
/// travel) at the ego's current lateral offset, with deceleration and jerk bounded by the
/// options; the deceleration is released before standstill so the stop is jerk-limited too.
Trajectory safeStop(const EgoState& ego, const std::vector<Eigen::Vector2d>& path,
                    const StopProfileOptions& options = {});

/// EmergencyStop: the vehicle's maximum deceleration (VehicleParameters::emergency*), built
/// up with the emergency jerk and held until standstill.
Trajectory emergencyStop(const EgoState& ego, const std::vector<Eigen::Vector2d>& path,
                         const VehicleParameters& vehicle, const StopProfileOptions& options = {});

/// Distance to standstill of a stop profile (for verifiers: does it end before an obstacle?).
double stoppingDistance(const Trajectory& trajectory);

}  // namespace arbiter::planners
