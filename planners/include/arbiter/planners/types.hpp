#pragma once
// Plain input and output types of the planners module. The corridor is given in the
// planner's own terms (polylines of Eigen::Vector2d), so the planners do not depend on how the
// geometry module represents lanelets; an adapter from geometry's Corridor fills these.

#include <string>
#include <vector>

#include <Eigen/Core>

namespace arbiter::planners {

/// Vehicle shape and limits. The trajectory's reference point is the centre of the vehicle's
/// bounding box; the footprint is covered by `coveringCircles` equal circles along its axis.
struct VehicleParameters {
  double length = 4.8;              ///< m
  double width = 1.9;               ///< m
  int coveringCircles = 3;          ///< circles covering the footprint rectangle
  double maxSpeed = 40.0;           ///< m/s, hard bound
  double maxAcceleration = 2.5;     ///< m/s^2, hard bound of the corridor planner
  double minAcceleration = -6.0;    ///< m/s^2 (negative), hard bound of the corridor planner
  double maxJerk = 4.0;             ///< m/s^3, longitudinal
  double maxLateralJerk = 4.0;      ///< m/s^3, of the lateral offset
  double maxCurvature = 0.2;        ///< 1/m (turning radius 5 m)
  double maxLateralAcceleration = 3.0;  ///< m/s^2, hard bound (speed in curves)
  double maxRelativeHeading = 0.6;      ///< rad, heading against the reference line
  double emergencyDeceleration = 8.0;   ///< m/s^2 (positive), EmergencyStop
  double emergencyJerk = 40.0;          ///< m/s^3, brake build-up of EmergencyStop
};

/// Motion state of the ego vehicle (Cartesian, at the reference point).
struct EgoState {
  Eigen::Vector2d position{0.0, 0.0};
  double heading = 0.0;       ///< rad
  double speed = 0.0;         ///< m/s, >= 0
  double acceleration = 0.0;  ///< m/s^2, along the heading
  double curvature = 0.0;     ///< 1/m
  double time = 0.0;          ///< s
};

/// One pose of a predicted object, `time` relative to the ego state's time.
struct PredictedPose {
  double time = 0.0;
  Eigen::Vector2d position{0.0, 0.0};  ///< centre of the object's box
  double heading = 0.0;
  double speed = 0.0;
};

/// An object with a (decoupled) prediction, e.g. a leader the ego follows with a time gap.
/// Beyond the last predicted pose the object is extrapolated at constant speed and heading.
struct ObjectPrediction {
  std::string id;
  double length = 4.5;
  double width = 1.8;
  std::vector<PredictedPose> poses;  ///< sorted by time, at least one
};

/// A virtual stop object (stop line, end of a lane): the ego's front must stay behind the
/// line through `position` perpendicular to `heading` (the direction of travel).
struct StopObject {
  std::string id;
  Eigen::Vector2d position{0.0, 0.0};
  double heading = 0.0;
};

/// The corridor planner's input. Bounds and reference line run in the direction of travel;
/// `speedObjective` has one value per reference vertex (speed limit and similar, m/s).
struct CorridorProblem {
  std::vector<Eigen::Vector2d> leftBound;
  std::vector<Eigen::Vector2d> rightBound;
  std::vector<Eigen::Vector2d> reference;
  std::vector<double> speedObjective;
  std::vector<ObjectPrediction> leaders;  ///< ACC objects, followed at the time gap
  std::vector<StopObject> stops;          ///< virtual stop objects
  EgoState ego;
};

/// A trajectory sample; `time` is absolute (ego time plus offset).
struct TrajectoryPoint {
  double time = 0.0;
  Eigen::Vector2d position{0.0, 0.0};
  double heading = 0.0;
  double speed = 0.0;
  double acceleration = 0.0;
  double curvature = 0.0;
};

struct Trajectory {
  std::vector<TrajectoryPoint> points;  ///< equidistant in time
};

}  // namespace arbiter::planners
