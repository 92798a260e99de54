#pragma once
// Collision checks of an ego trajectory against predicted objects, time-aligned: at every ego
// trajectory sample the objects' predictions are interpolated to the same time, so two boxes
// are only compared at the same instant. Boxes are oriented rectangles (footprints); bounding
// circles and a 2-D separating-axis test prune pairs before FCL's narrow phase (inside
// geometry/src), which confirms collisions and computes distances.
// Also: gap and time-to-collision to the leading and following objects on a lane, for the
// lane-change gap test of ChangeLane.

#include <optional>
#include <span>
#include <vector>

#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

/// A state of a trajectory or prediction at time t (seconds).
struct TimedPose {
  double t = 0.0;
  Pose2 pose;
  double speed = 0.0;  ///< m/s along the heading
};

/// An object with one predicted (or recorded) trajectory and a box footprint centred on the pose.
struct PredictedObject {
  Id id = 0;
  double length = 0.0;
  double width = 0.0;
  std::vector<TimedPose> prediction;  ///< increasing t; one state = standing still forever
};

/// The object's state at time t, interpolated linearly (yaw along the shorter arc); nullopt
/// outside the prediction's time span (a single state holds for all times).
std::optional<TimedPose> stateAt(const PredictedObject& object, double t);

/// A CommonRoad obstacle as a prediction: its recorded states (initial state first) at
/// timeStep * step seconds. Circles and polygons become their bounding boxes (conservative).
PredictedObject toPredictedObject(const Obstacle& obstacle, double timeStep);

struct VehicleShape {
  double length = 4.8;
  double width = 1.9;
};

struct CollisionReport {
  bool collision = false;
  /// First ego sample time at which a box overlaps an object, and which object.
  std::optional<double> firstCollisionTime;
  std::optional<Id> firstCollisionObject;
  /// 2-D penetration depth at the first collision (minimum translation to separate, metres).
  double penetrationDepth = 0.0;
  /// Smallest distance between the ego box and any object box over the trajectory (0 on
  /// collision), when and to which object; infinity if no object was ever present.
  double minDistance = std::numeric_limits<double>::infinity();
  std::optional<double> minDistanceTime;
  std::optional<Id> minDistanceObject;
  std::size_t narrowPhaseChecks = 0;  ///< FCL calls made (for tuning the broad phase)
};

struct CollisionOptions {
  /// Distances above this are not computed exactly (a distance of "far enough" suffices);
  /// minDistance is then the exact value only if below the limit.
  double distanceLimit = 50.0;
  bool computeDistance = true;
};

class CollisionChecker {
 public:
  explicit CollisionChecker(CollisionOptions options = {});
  CollisionReport check(const VehicleShape& ego, std::span<const TimedPose> egoTrajectory,
                        std::span<const PredictedObject> objects) const;

 private:
  CollisionOptions options_;
};

/// Leader or follower of the ego on a lane.
struct GapInfo {
  Id object = 0;
  double gap = 0.0;         ///< bumper to bumper along the lane's reference line, metres (< 0: overlap)
  double ttc = std::numeric_limits<double>::infinity();  ///< time to collision at current speeds
  double objectSpeed = 0.0;  ///< along the lane
  double objectS = 0.0;      ///< arc length of the object's centre on the lane
};

struct LaneGaps {
  std::optional<GapInfo> leader;
  std::optional<GapInfo> follower;
};

/// The nearest objects ahead of and behind the ego on the lane (objects whose centre at time t
/// lies between the lane's bounds), with gap and TTC. The ego is placed by projecting egoPose
/// onto the lane's reference, so it may be on a neighbouring lane (the lane-change gap test).
LaneGaps laneGaps(const Corridor& lane, const Pose2& egoPose, double egoSpeed,
                  const VehicleShape& ego, std::span<const PredictedObject> objects, double t);

}  // namespace arbiter::geometry
