#pragma once
// Internal: the parking path of ParkNearGoal / LeaveGarage, planned once per goal (PAPER.md:
// static environment assumed) and followed from the ego's progress along it afterwards.

#include <optional>
#include <vector>

#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"
#include "arbiter/planners/parking.hpp"

namespace arbiter::behaviors::detail {

class ParkingPlanning {
 public:
  /// The trajectory command towards `goal`: plans a new path when there is none for this goal or
  /// the ego left the path (> 1 m); otherwise continues along the planned one.
  Command command(const Environment& env, const Pose2& goal, const ParkingParameters& params);
  void forget() { plan_.reset(); }

 private:
  struct Plan {
    Pose2 goal;
    std::vector<planners::PathPose> path;
    std::string method;
    int iterations = 0;
    std::size_t progress = 0;  ///< index of the path pose the ego reached
  };
  std::optional<Plan> plan_;
};

/// The validity test of parking poses: the footprint (with a margin) inside parking areas or
/// vehicle lanelets, outside keep-out areas and buildings, clear of static or standing objects.
bool parkingPoseFree(const Environment& env, double x, double y, double yaw, const ParkingParameters& params);

}  // namespace arbiter::behaviors::detail
