#pragma once
// The tracking controller: follows the decided command's trajectory (absolute times, speeds
// negative where the vehicle reverses) with the kinematic bicycle of vehicle_model.hpp.
//   - Lateral, forward: Stanley (Hoffmann, Tomlin, Montemerlo, Thrun, "Autonomous Automobile
//     Trajectory Tracking for Off-Road Driving", ACC 2007) on the front axle, with the path's
//     curvature as feed-forward (as in Snider, "Automatic Steering Methods for Autonomous
//     Automobile Path Tracking", CMU-RI-TR-09-08, 2009):
//       delta = atan(L kappa) + heading error + atan(k e / (v_soft + |v|))
//     where e is the front axle's distance to the path (left > 0). Pure pursuit, tried first,
//     cut the town's 10 m corners by up to 3 m and left the corridor.
//   - Lateral, reverse: pure pursuit on the rear axle (Coulter, "Implementation of the Pure
//     Pursuit Path Tracking Algorithm", CMU-RI-TR-92-01, 1992): the look-ahead point lies ld
//     behind along the path in the direction of motion, never past a cusp; curvature
//     2 sin(alpha) / ld with the steering sign flipped (yaw' = v tan(delta) / L, v < 0).
//     At standstill the wheels steer to the reference curvature (parking trajectories turn
//     them at cusps).
//   - Longitudinal: the reference acceleration as feed-forward plus a PI loop on the speed
//     error, the target speed corrected by the position error along the path (the ego keeps to
//     the trajectory's schedule, so the verifier's time-aligned collision check stays true of
//     what the car does).
// All gains are in ControllerGains with the reason for each value.

#include "arbiter/planners/types.hpp"
#include "arbiter/simulation/vehicle_model.hpp"

namespace arbiter::simulation {

struct ControllerGains {
  /// Stanley's cross-track gain, 1/s: the front axle closes half a 0.5 m offset in about
  /// 0.3 s at 10 m/s without overshoot on the town's curves (Hoffmann et al. used 2.5).
  double stanleyGain = 2.0;
  /// m/s added to the speed in Stanley's term, so that the gain stays finite at low speed.
  double stanleySoftening = 1.0;
  /// Reverse (pure pursuit): look-ahead ld = clamp(base + time * |v|, base, max): 2.5 m at standstill, 10 m at 50 km/h.
  /// Shorter cuts corners less but oscillates at speed; 0.5-1 s of travel is the usual range.
  double lookAheadBase = 2.5;   ///< m
  double lookAheadTime = 0.55;  ///< s
  double lookAheadMax = 20.0;   ///< m
  /// Speed loop: 1/s. A time constant of 1 s: the speed error halves in about 0.7 s without
  /// fighting the feed-forward (the planner's acceleration already does most of the work).
  double speedGain = 1.0;
  double integralGain = 0.2;    ///< 1/s^2, removes a steady error (slopes are not modelled; kept small)
  double integralLimit = 1.0;   ///< m/s^2 of integral action at most (anti-windup)
  /// Position loop along the path: 1/s. 0.5 m behind schedule asks for 0.25 m/s more.
  double positionGain = 0.5;
  double maxPositionCorrection = 2.0;  ///< m/s
  /// Below this speed, with the reference standing, the brake holds the vehicle.
  double standstillSpeed = 0.05;  ///< m/s
};

/// The reference of a trajectory at a time: interpolated state and arc length along the path.
struct TrajectorySample {
  planners::TrajectoryPoint point;
  double s = 0.0;  ///< distance travelled along the trajectory up to this time
};

/// Linear interpolation of a trajectory at time t (clamped to its span); s counts distance
/// travelled along the path in time order (forward and reverse alike).
TrajectorySample sampleTrajectory(const planners::Trajectory& trajectory, double t);

class TrackingController {
 public:
  explicit TrackingController(ControllerGains gains = {}) : gains_(gains) {}

  /// The actuator command to follow `trajectory` at time `now`; dt is the control period (for
  /// the integral). An empty trajectory brakes to a standstill at 4 m/s^2 and holds.
  ActuatorCommand control(const planners::Trajectory& trajectory, const KinematicBicycle& vehicle, double now, double dt);
  void reset() { integral_ = 0.0; }
  const ControllerGains& gains() const { return gains_; }

 private:
  ControllerGains gains_;
  double integral_ = 0.0;
};

}  // namespace arbiter::simulation
