#pragma once
// Perception and prediction: objects as the ego sees them, with one predicted trajectory and a
// position covariance per predicted state. The prediction model is one component behind an
// interface, so that another (interaction-aware, learned) can replace it.
//
// ConstantVelocityAlongLane (the default):
//   - vehicles matched to a lanelet (heading within 0.8 rad) keep their speed along the lane's
//     centre line, at their current lateral offset, through the successors (at a fork the one
//     that turns least: a perception system does not know another driver's route);
//   - pedestrians and vehicles off the lanelets keep speed and heading in a straight line;
//   - objects slower than 0.1 m/s stand still (one state).
//   The position's standard deviation grows with the horizon: along the motion
//   sigma_long(t) = sigma0 + 0.5 sigma_a t^2 (white-noise acceleration, as in Bar-Shalom, Li and
//   Kirubarajan, "Estimation with Applications to Tracking and Navigation", 2001, ch. 6), across
//   it sigma_lat(t) = sigma0 + rate t; the covariance is rotated into x/y by the predicted heading.

#include <memory>
#include <string>
#include <vector>

#include "arbiter/behaviors/environment.hpp"
#include "arbiter/simulation/types.hpp"

namespace arbiter::simulation {

/// The ground truth of another road user, as the simulator knows it.
struct ObjectState {
  Id id = 0;
  behaviors::ObjectType type = behaviors::ObjectType::Car;
  double length = 4.5;
  double width = 1.8;
  Pose2 pose;
  double speed = 0.0;
  double acceleration = 0.0;
  /// Scripted and recorded objects may bring their own future (CommonRoad's recorded states).
  std::vector<geometry::TimedPose> knownFuture;
};

class PredictionModel {
 public:
  virtual ~PredictionModel() = default;
  virtual std::string name() const = 0;
  /// Fills object.prediction (absolute times from `time`) and object.covariance.
  virtual void predict(const behaviors::DrivingMap& map, double time, behaviors::Object& object) const = 0;
};

struct ConstantVelocityParameters {
  double horizon = 5.0;   ///< s: the planners' and the verifier's horizon
  double step = 0.25;     ///< s between predicted states
  double sigma0 = 0.2;    ///< m: position noise of the detection itself
  double accelerationNoise = 0.5;  ///< m/s^2 (sigma_a), urban driving
  double lateralRate = 0.1;        ///< m/s of lateral spread
  double maxHeadingError = 0.8;    ///< rad: to be matched to a lanelet
  double standingSpeed = 0.1;      ///< m/s
};

class ConstantVelocityAlongLane final : public PredictionModel {
 public:
  explicit ConstantVelocityAlongLane(ConstantVelocityParameters params = {}) : params_(params) {}
  std::string name() const override { return "constant velocity along the lane"; }
  void predict(const behaviors::DrivingMap& map, double time, behaviors::Object& object) const override;
  const ConstantVelocityParameters& parameters() const { return params_; }

 private:
  ConstantVelocityParameters params_;
};

/// The ego's sensors: every object within `range` of the ego's centre, as an environment object
/// with the model's prediction (or its known future, when it has one and it is not shorter).
struct SensorParameters {
  double range = 150.0;  ///< m
};

std::vector<behaviors::Object> perceive(const std::vector<ObjectState>& truth, const Pose2& ego,
                                        const behaviors::DrivingMap& map, double time, const PredictionModel& model,
                                        const SensorParameters& sensors = {});

/// An environment object from a ground-truth state, without prediction.
behaviors::Object toObject(const ObjectState& state);

}  // namespace arbiter::simulation
