// The ego's vehicle model against analytic solutions, and its actuator limits.

#include <gtest/gtest.h>

#include <cmath>

#include "arbiter/simulation/vehicle_model.hpp"

namespace arbiter::simulation {
namespace {

// Constant speed and steering: the rear axle runs on a circle of radius L / tan(delta) about
// (0, R) from the origin heading east: x = R sin(w t), y = R (1 - cos(w t)), w = v / R.
TEST(KinematicBicycle, ConstantSteeringFollowsTheAnalyticCircle) {
  VehicleLimits limits;
  limits.maxSteeringRate = 1e9;  // the steering is at its value from the start
  const double delta = 0.2, v = 10.0;
  VehicleState s;
  s.speed = v;
  s.steering = delta;
  KinematicBicycle car(limits, s);
  const double dt = 0.02;
  const double radius = limits.wheelbase / std::tan(delta);
  const double omega = v / radius;
  for (int k = 1; k <= 1000; ++k) {
    car.step({.acceleration = 0.0, .steering = delta}, dt);
    const double t = k * dt;
    ASSERT_NEAR(car.state().x, radius * std::sin(omega * t), 1e-6) << t;
    ASSERT_NEAR(car.state().y, radius * (1.0 - std::cos(omega * t)), 1e-6) << t;
  }
  EXPECT_NEAR(car.state().speed, v, 1e-12);
  EXPECT_NEAR(car.centreCurvature(), 1.0 / std::hypot(radius, 0.5 * limits.wheelbase), 1e-9);
}

// Constant acceleration straight ahead: x = v0 t + a t^2 / 2 once the jerk-limited ramp is done.
TEST(KinematicBicycle, StraightAccelerationMatchesTheKinematicsWithTheJerkRamp) {
  VehicleLimits limits;
  KinematicBicycle car(limits, VehicleState{.speed = 5.0});
  const double a = 2.0, dt = 0.01;
  const double ramp = a / limits.maxJerk;  // s to reach a
  for (int k = 0; k < 500; ++k) car.step({.acceleration = a, .steering = 0.0}, dt);
  const double t = 5.0;
  // The ramp costs a * ramp / 2 of speed and a * ramp^2 / 6 ... relative to an instant step:
  // v = v0 + a (t - ramp / 2); x = v0 t + a (t - ramp / 2)^2 / 2 + a ramp^2 / 24.
  EXPECT_NEAR(car.state().speed, 5.0 + a * (t - 0.5 * ramp), 1e-6);
  EXPECT_NEAR(car.state().x, 5.0 * t + 0.5 * a * (t - 0.5 * ramp) * (t - 0.5 * ramp) + a * ramp * ramp / 24.0, 1e-4);
  EXPECT_NEAR(car.state().y, 0.0, 1e-12);
}

TEST(KinematicBicycle, ActuatorsStayWithinTheirLimits) {
  VehicleLimits limits;
  KinematicBicycle car(limits, VehicleState{.speed = 20.0});
  double lastA = 0.0, lastDelta = 0.0;
  for (int k = 0; k < 300; ++k) {
    const bool brake = k < 150;
    car.step({.acceleration = brake ? -50.0 : 50.0, .steering = brake ? 2.0 : -2.0}, 0.02);
    const auto& s = car.state();
    EXPECT_GE(s.acceleration, limits.minAcceleration - 1e-12);
    EXPECT_LE(s.acceleration, limits.maxAcceleration + 1e-12);
    EXPECT_LE(std::abs(s.steering), limits.maxSteeringAngle + 1e-12);
    EXPECT_LE(std::abs(s.acceleration - lastA), limits.maxJerk * 0.02 + 1e-9);
    EXPECT_LE(std::abs(s.steering - lastDelta), limits.maxSteeringRate * 0.02 + 1e-9);
    EXPECT_GE(s.speed, 0.0);  // braking stops at zero, it does not reverse
    lastA = s.acceleration;
    lastDelta = s.steering;
  }
}

}  // namespace
}  // namespace arbiter::simulation
