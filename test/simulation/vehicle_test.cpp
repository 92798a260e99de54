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

// Straight ahead the model is exact for the acceleration it holds over each step: the
// jerk-limited ramp gives a_k = min(a, k J dt) in step k, and then v_k = v_{k-1} + a_k dt,
// x_k = x_{k-1} + v_{k-1} dt + a_k dt^2 / 2 in closed form; after the ramp the speed grows
// linearly at a.
TEST(KinematicBicycle, StraightAccelerationMatchesTheKinematicsWithTheJerkRamp) {
  VehicleLimits limits;
  KinematicBicycle car(limits, VehicleState{.speed = 5.0});
  const double a = 2.0, dt = 0.01;
  double v = 5.0, x = 0.0;
  for (int k = 1; k <= 500; ++k) {
    car.step({.acceleration = a, .steering = 0.0}, dt);
    const double ak = std::min(a, k * limits.maxJerk * dt);
    x += v * dt + 0.5 * ak * dt * dt;
    v += ak * dt;
    ASSERT_NEAR(car.state().acceleration, ak, 1e-12) << k;
    ASSERT_NEAR(car.state().speed, v, 1e-9) << k;
    ASSERT_NEAR(car.state().x, x, 1e-9) << k;
  }
  // The ramp costs half its duration of acceleration: v = v0 + a (t - ramp / 2) up to one step.
  EXPECT_NEAR(car.state().speed, 5.0 + a * (5.0 - 0.5 * a / limits.maxJerk), a * dt);
  EXPECT_NEAR(car.state().y, 0.0, 1e-12);
}

TEST(KinematicBicycle, ActuatorsStayWithinTheirLimits) {
  VehicleLimits limits;
  KinematicBicycle car(limits, VehicleState{.speed = 20.0});
  double lastA = 0.0, lastDelta = 0.0, lastSpeed = 20.0;
  for (int k = 0; k < 300; ++k) {
    const bool brake = k < 150;
    car.step({.acceleration = brake ? -50.0 : 50.0, .steering = brake ? 2.0 : -2.0}, 0.02);
    const auto& s = car.state();
    EXPECT_GE(s.acceleration, limits.minAcceleration - 1e-12);
    EXPECT_LE(s.acceleration, limits.maxAcceleration + 1e-12);
    EXPECT_LE(std::abs(s.steering), limits.maxSteeringAngle + 1e-12);
    EXPECT_LE(std::abs(s.acceleration - lastA), limits.maxJerk * 0.02 + 1e-9);
    EXPECT_LE(std::abs(s.steering - lastDelta), limits.maxSteeringRate * 0.02 + 1e-9);
    // Braking stops at zero within the step; it does not reverse in the same step.
    if (lastSpeed > 0.0) {
      EXPECT_GE(s.speed, 0.0);
    }
    lastSpeed = s.speed;
    lastA = s.acceleration;
    lastDelta = s.steering;
  }
}

// A held brake brings a creeping vehicle to rest; it must not hold a small speed forever (the
// controller asks for the hold below 0.05 m/s: the ego crept 6 m in two minutes of SafeStop,
// past stop lines and into the standstill distance of the car ahead).
TEST(KinematicBicycle, AHeldBrakeStopsACreepingVehicle) {
  for (const double creep : {0.049, -0.03, 0.2}) {
    KinematicBicycle car(VehicleLimits{}, VehicleState{.speed = creep});
    const double x0 = car.state().x;
    for (int k = 0; k < 50; ++k) car.step({.acceleration = 0.0, .steering = 0.0, .hold = true}, 0.01);
    EXPECT_EQ(car.state().speed, 0.0) << "creeping at " << creep << " m/s";
    EXPECT_LT(std::abs(car.state().x - x0), 0.05) << "creeping at " << creep << " m/s";
    const double x1 = car.state().x;
    for (int k = 0; k < 1000; ++k) car.step({.acceleration = 0.0, .steering = 0.0, .hold = true}, 0.01);
    EXPECT_EQ(car.state().x, x1);
  }
}

}  // namespace
}  // namespace arbiter::simulation
