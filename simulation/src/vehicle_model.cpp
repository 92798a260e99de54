#include "arbiter/simulation/vehicle_model.hpp"

#include <algorithm>
#include <cmath>

namespace arbiter::simulation {

VehicleLimits VehicleLimits::from(const behaviors::Vehicle& vehicle) {
  VehicleLimits l;
  l.maxSteeringAngle = vehicle.maxSteeringAngle;
  l.maxSteeringRate = vehicle.maxSteeringRate;
  l.wheelbase = vehicle.wheelbase;
  l.length = vehicle.length();
  l.width = vehicle.width();
  l.maxSpeed = vehicle.limits.maxSpeed;
  return l;
}

KinematicBicycle::KinematicBicycle(VehicleLimits limits, VehicleState state) : limits_(limits), state_(state) {}

VehicleState KinematicBicycle::stateAt(const geometry::Pose2& centre, double speed, const VehicleLimits& limits) {
  VehicleState s;
  s.x = centre.position.x - 0.5 * limits.wheelbase * std::cos(centre.yaw);
  s.y = centre.position.y - 0.5 * limits.wheelbase * std::sin(centre.yaw);
  s.yaw = centre.yaw;
  s.speed = speed;
  return s;
}

namespace {

struct Derivative {
  double dx, dy, dyaw, dv;
};

Derivative derive(double yaw, double v, double a, double steering, double wheelbase) {
  return {v * std::cos(yaw), v * std::sin(yaw), v * std::tan(steering) / wheelbase, a};
}

double approach(double value, double target, double maxStep) {
  return value + std::clamp(target - value, -maxStep, maxStep);
}

}  // namespace

void KinematicBicycle::step(const ActuatorCommand& command, double dt) {
  if (!(dt > 0.0)) return;
  VehicleState& s = state_;
  // Actuators: steering within its rate and angle limits, acceleration within jerk and range.
  const double steerTarget = std::clamp(std::isfinite(command.steering) ? command.steering : s.steering,
                                        -limits_.maxSteeringAngle, limits_.maxSteeringAngle);
  s.steering = approach(s.steering, steerTarget, limits_.maxSteeringRate * dt);
  if (command.hold && std::abs(s.speed) < 1e-9) {
    s.speed = 0.0;
    s.acceleration = 0.0;
    return;  // the brake holds; the wheels may still be steered
  }
  double wanted = std::isfinite(command.acceleration) ? command.acceleration : 0.0;
  // A held brake on a vehicle that still creeps brakes it to rest (below) instead of leaving it
  // rolling at the few cm/s under the controller's standstill threshold.
  if (command.hold) wanted = s.speed > 0.0 ? -limits_.holdDeceleration : limits_.holdDeceleration;
  const double accelTarget = std::clamp(wanted, limits_.minAcceleration, limits_.maxAcceleration);
  s.acceleration = approach(s.acceleration, accelTarget, limits_.maxJerk * dt);
  double a = s.acceleration;
  // The speed limits act like the engine's: no acceleration beyond them.
  if ((s.speed >= limits_.maxSpeed && a > 0.0) || (s.speed <= -limits_.maxReverseSpeed && a < 0.0)) a = 0.0;

  const double v0 = s.speed;
  const double L = limits_.wheelbase;
  const double d = s.steering;
  const Derivative k1 = derive(s.yaw, v0, a, d, L);
  const Derivative k2 = derive(s.yaw + 0.5 * dt * k1.dyaw, v0 + 0.5 * dt * k1.dv, a, d, L);
  const Derivative k3 = derive(s.yaw + 0.5 * dt * k2.dyaw, v0 + 0.5 * dt * k2.dv, a, d, L);
  const Derivative k4 = derive(s.yaw + dt * k3.dyaw, v0 + dt * k3.dv, a, d, L);
  double v1 = v0 + dt * a;
  double h = dt;
  if (v0 != 0.0 && (v1 > 0.0) != (v0 > 0.0)) {
    // Stops at zero within the step: integrate only up to the stop (constant acceleration).
    h = -v0 / a;
    v1 = 0.0;
    const Derivative m1 = derive(s.yaw, v0, a, d, L);
    const Derivative m2 = derive(s.yaw + 0.5 * h * m1.dyaw, v0 + 0.5 * h * a, a, d, L);
    const Derivative m3 = derive(s.yaw + 0.5 * h * m2.dyaw, v0 + 0.5 * h * a, a, d, L);
    const Derivative m4 = derive(s.yaw + h * m3.dyaw, 0.0, a, d, L);
    s.x += h / 6.0 * (m1.dx + 2 * m2.dx + 2 * m3.dx + m4.dx);
    s.y += h / 6.0 * (m1.dy + 2 * m2.dy + 2 * m3.dy + m4.dy);
    s.yaw = geometry::normalizeAngle(s.yaw + h / 6.0 * (m1.dyaw + 2 * m2.dyaw + 2 * m3.dyaw + m4.dyaw));
    s.speed = 0.0;
    return;
  }
  s.x += dt / 6.0 * (k1.dx + 2 * k2.dx + 2 * k3.dx + k4.dx);
  s.y += dt / 6.0 * (k1.dy + 2 * k2.dy + 2 * k3.dy + k4.dy);
  s.yaw = geometry::normalizeAngle(s.yaw + dt / 6.0 * (k1.dyaw + 2 * k2.dyaw + 2 * k3.dyaw + k4.dyaw));
  s.speed = std::clamp(v1, -limits_.maxReverseSpeed, limits_.maxSpeed);
}

geometry::Pose2 KinematicBicycle::centre() const {
  const double half = 0.5 * limits_.wheelbase;
  return {{state_.x + half * std::cos(state_.yaw), state_.y + half * std::sin(state_.yaw)}, state_.yaw};
}

double KinematicBicycle::centreCurvature() const {
  // The rear axle turns on radius R = L / tan(delta); the centre, L/2 ahead, on sqrt(R^2 + L^2/4).
  const double k = std::tan(state_.steering) / limits_.wheelbase;
  if (std::abs(k) < 1e-12) return 0.0;
  const double r = 1.0 / k;
  const double half = 0.5 * limits_.wheelbase;
  return (k > 0 ? 1.0 : -1.0) / std::sqrt(r * r + half * half);
}

geometry::OrientedBox KinematicBicycle::footprint() const {
  const auto c = centre();
  return {c.position, c.yaw, limits_.length, limits_.width};
}

behaviors::EgoState KinematicBicycle::egoState() const {
  behaviors::EgoState e;
  e.pose = centre();
  e.speed = state_.speed;
  e.acceleration = state_.acceleration;
  e.curvature = centreCurvature();
  e.steeringAngle = state_.steering;
  return e;
}

}  // namespace arbiter::simulation
