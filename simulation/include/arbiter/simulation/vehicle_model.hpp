#pragma once
// The ego's motion: a kinematic single-track (bicycle) model with actuator limits (STYLE.md:
// highway-env's layering, kinematics first). The state lives at the rear axle, where the model
// is exact without slip angles:
//   x' = v cos(yaw),  y' = v sin(yaw),  yaw' = v tan(delta) / wheelbase,  v' = a
// The actuators follow their commands within limits: the acceleration within [-9, 3] m/s^2 and
// a jerk bound, the steering angle within its bound and a steering-rate bound. Integration is
// RK4 over a step with the actuator values held constant (fourth order: on the circle of
// constant speed and steering, the analytic case of test/simulation/vehicle_test.cpp, 20 s at a
// 20 ms step stay within a micrometre).
//
// The speed is signed (negative when reversing). A speed that would change sign within a step
// stops at zero instead: leaving standstill in the other direction is a new command.

#include "arbiter/behaviors/environment.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::simulation {

/// Actuator limits. Defaults: a mid-size car; acceleration -9 to 3 m/s^2 (full braking on dry
/// asphalt, about 0.9 g; issue #13), a jerk of 20 m/s^3 (a brake system reaches full pressure in
/// about 0.4 s), steering as behaviors::Vehicle (0.51 rad, 0.6 rad/s at the wheels).
struct VehicleLimits {
  double minAcceleration = -9.0;  ///< m/s^2
  double maxAcceleration = 3.0;   ///< m/s^2
  double maxJerk = 20.0;          ///< m/s^3, both ways
  double holdDeceleration = 4.0;  ///< m/s^2: a held brake stops a still creeping vehicle with this
  double maxSteeringAngle = 0.51; ///< rad at the wheels
  double maxSteeringRate = 0.6;   ///< rad/s
  double wheelbase = 2.8;         ///< m
  double length = 4.8;            ///< m (the footprint's centre is wheelbase/2 ahead of the rear axle)
  double width = 1.9;
  double maxSpeed = 40.0;         ///< m/s forward
  double maxReverseSpeed = 5.0;   ///< m/s

  /// The limits of behaviors' vehicle description, with the simulator's actuator bounds.
  static VehicleLimits from(const behaviors::Vehicle& vehicle);
};

struct VehicleState {
  double x = 0.0;  ///< rear axle, m
  double y = 0.0;
  double yaw = 0.0;           ///< rad
  double speed = 0.0;         ///< m/s, signed
  double acceleration = 0.0;  ///< m/s^2, signed (dv/dt)
  double steering = 0.0;      ///< rad at the wheels
};

/// What the controller asks of the actuators.
struct ActuatorCommand {
  double acceleration = 0.0;  ///< m/s^2, signed (dv/dt)
  double steering = 0.0;      ///< rad
  bool hold = false;          ///< brake held: brings a creeping vehicle to rest, then keeps it there
};

class KinematicBicycle {
 public:
  explicit KinematicBicycle(VehicleLimits limits = {}, VehicleState state = {});

  /// Places the vehicle with its footprint centred on `pose` (rear axle wheelbase/2 behind).
  static VehicleState stateAt(const geometry::Pose2& centre, double speed, const VehicleLimits& limits);

  /// Advances by dt: the actuators move towards the command within their rate limits, then the
  /// kinematics integrate.
  void step(const ActuatorCommand& command, double dt);

  const VehicleState& state() const { return state_; }
  const VehicleLimits& limits() const { return limits_; }
  /// The centre of the footprint (the pose behaviors and planners use).
  geometry::Pose2 centre() const;
  /// Curvature of the path of the footprint's centre, 1/m (signed along the heading).
  double centreCurvature() const;
  geometry::OrientedBox footprint() const;
  /// The state as the behaviors' environment holds it.
  behaviors::EgoState egoState() const;

 private:
  VehicleLimits limits_;
  VehicleState state_;
};

}  // namespace arbiter::simulation
