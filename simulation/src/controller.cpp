#include "arbiter/simulation/controller.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace arbiter::simulation {

namespace {

constexpr double kPi = std::numbers::pi;

/// Index of the last point not after t (0 before the start).
std::size_t indexAt(const planners::Trajectory& trajectory, double t) {
  const auto& p = trajectory.points;
  const auto it = std::upper_bound(p.begin(), p.end(), t, [](double time, const auto& q) { return time < q.time; });
  return it == p.begin() ? 0 : static_cast<std::size_t>(it - p.begin()) - 1;
}

int sign(double x) { return x > 0 ? 1 : (x < 0 ? -1 : 0); }

/// The body's yaw when the footprint's centre runs along a path of curvature kappa with heading
/// h: the centre (L/2 ahead of the rear axle) moves at the slip angle beta = asin(kappa L / 2)
/// to the body, towards the inside of the turn.
double bodyYaw(double heading, double kappa, double L) {
  return heading - std::asin(std::clamp(0.5 * kappa * L, -0.99, 0.99));
}

/// The steering angle whose circle takes the centre along curvature kappa: the rear axle's
/// radius is R = Rc cos(beta), tan(delta) = L / R.
double steeringFor(double kappa, double L) {
  const double half = std::clamp(0.5 * kappa * L, -0.99, 0.99);
  return std::atan(L * kappa / std::sqrt(1.0 - half * half));
}

}  // namespace

TrajectorySample sampleTrajectory(const planners::Trajectory& trajectory, double t) {
  TrajectorySample out;
  const auto& p = trajectory.points;
  if (p.empty()) return out;
  const std::size_t i = indexAt(trajectory, t);
  double s = 0.0;
  for (std::size_t k = 0; k < i; ++k) s += (p[k + 1].position - p[k].position).norm();
  if (i + 1 >= p.size() || t <= p[i].time) {
    out.point = p[i];
    out.point.time = t;
    if (i + 1 >= p.size()) out.point.acceleration = 0.0;  // past the end: it stands (or coasts)
    out.s = s;
    return out;
  }
  const auto& a = p[i];
  const auto& b = p[i + 1];
  const double u = std::clamp((t - a.time) / (b.time - a.time), 0.0, 1.0);
  planners::TrajectoryPoint q;
  q.time = t;
  q.position = a.position + u * (b.position - a.position);
  q.heading = a.heading + u * geometry::normalizeAngle(b.heading - a.heading);
  q.speed = a.speed + u * (b.speed - a.speed);
  q.acceleration = a.acceleration + u * (b.acceleration - a.acceleration);
  q.curvature = a.curvature + u * (b.curvature - a.curvature);
  out.point = q;
  out.s = s + u * (b.position - a.position).norm();
  return out;
}

ActuatorCommand TrackingController::control(const planners::Trajectory& trajectory, const KinematicBicycle& vehicle,
                                            double now, double dt) {
  const VehicleState& st = vehicle.state();
  const double L = vehicle.limits().wheelbase;
  ActuatorCommand cmd;
  cmd.steering = st.steering;
  const auto& pts = trajectory.points;
  if (pts.empty()) {
    // Nothing to follow: brake at 4 m/s^2 (the last resort's bound) and hold.
    if (std::abs(st.speed) < gains_.standstillSpeed) {
      cmd.hold = true;
      return cmd;
    }
    cmd.acceleration = st.speed > 0 ? -4.0 : 4.0;
    return cmd;
  }
  const TrajectorySample ref = sampleTrajectory(trajectory, now);
  const double vRef = ref.point.speed;
  const double v = st.speed;
  // Direction of motion: the reference's, else the vehicle's, else the next one planned.
  int dir = std::abs(vRef) > 0.05 ? sign(vRef) : (std::abs(v) > 0.05 ? sign(v) : 0);
  if (dir == 0) {
    for (std::size_t k = indexAt(trajectory, now); k < pts.size() && pts[k].time <= now + 2.0; ++k) {
      if (std::abs(pts[k].speed) > 0.05) {
        dir = sign(pts[k].speed);
        break;
      }
    }
  }
  const double steerForward = steeringFor(ref.point.curvature, L);
  // Standing: the reference stays within 5 cm for the next two seconds. (Asking only for its
  // speed in 0.3 s held the car for ever under plans that set off gently, 4 cm in the first
  // second: each new plan from the standstill set off as gently.)
  const bool standing = dir == 0 || (std::abs(vRef) < gains_.standstillSpeed &&
                                     sampleTrajectory(trajectory, now + 2.0).s - ref.s < 0.05);
  if (standing && std::abs(v) < gains_.standstillSpeed) {
    integral_ = 0.0;
    cmd.hold = true;
    cmd.steering = steerForward;
    return cmd;
  }
  if (dir == 0) dir = 1;

  // Where the vehicle is along the path: its centre projected onto the trajectory near the
  // reference (within 3 s of it), as distance travelled.
  const geometry::Pose2 centre = vehicle.centre();
  const Eigen::Vector2d c(centre.position.x, centre.position.y);
  const std::size_t iRef = indexAt(trajectory, now);
  double bestDistance = 1e300, sVehicle = ref.s;
  {
    double s = 0.0;
    for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
      const Eigen::Vector2d a = pts[k].position, b = pts[k + 1].position;
      const double len = (b - a).norm();
      if (pts[k].time >= pts[iRef].time - 3.0 && pts[k].time <= pts[iRef].time + 3.0) {
        const double u = len > 1e-9 ? std::clamp((c - a).dot(b - a) / (len * len), 0.0, 1.0) : 0.0;
        const double d = (a + u * (b - a) - c).norm();
        if (d < bestDistance) {
          bestDistance = d;
          sVehicle = s + u * len;
        }
      }
      s += len;
    }
  }
  const double lag = ref.s - sVehicle;  // > 0: behind schedule
  const double correction = std::clamp(gains_.positionGain * lag, -gains_.maxPositionCorrection, gains_.maxPositionCorrection);
  double vTarget = vRef + dir * correction;
  if (dir > 0) vTarget = std::max(0.0, vTarget);  // never reverse to catch up on a forward trajectory
  else vTarget = std::min(0.0, vTarget);
  const double speedError = vTarget - v;
  integral_ = std::clamp(integral_ + gains_.integralGain * speedError * dt, -gains_.integralLimit, gains_.integralLimit);
  cmd.acceleration = ref.point.acceleration + gains_.speedGain * speedError + integral_;

  if (dir > 0) {
    // Stanley on the front axle: the path's front-axle points, the nearest segment to the front.
    const Eigen::Vector2d front(st.x + L * std::cos(st.yaw), st.y + L * std::sin(st.yaw));
    // The front axle of a vehicle whose centre is on the path: L/2 ahead along the body's yaw
    // (not along the path's tangent: in a turn the centre moves at the slip angle to the body,
    // and taking the tangent made the car drift to the outside of tight turns by 0.25 m).
    auto frontOf = [&](std::size_t k) {
      const double yaw = bodyYaw(pts[k].heading, pts[k].curvature, L);
      return Eigen::Vector2d(pts[k].position.x() + 0.5 * L * std::cos(yaw), pts[k].position.y() + 0.5 * L * std::sin(yaw));
    };
    double best = 1e300;
    double crossTrack = 0.0, pathHeading = st.yaw;
    const std::size_t lo = iRef > 30 ? iRef - 30 : 0;
    for (std::size_t k = lo; k + 1 < pts.size() && k <= iRef + 30; ++k) {
      const Eigen::Vector2d a = frontOf(k), b = frontOf(k + 1);
      const Eigen::Vector2d ab = b - a;
      const double len2 = ab.squaredNorm();
      const double u = len2 > 1e-12 ? std::clamp((front - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
      const Eigen::Vector2d q = a + u * ab;
      const double d = (front - q).norm();
      if (d < best) {
        best = d;
        const double h = len2 > 1e-12 ? std::atan2(ab.y(), ab.x()) : pts[k].heading;
        // The desired yaw is the body's heading at that sample (the front axle's path turns
        // ahead of the body; its tangent would make the car turn in early).
        const double yawK = bodyYaw(pts[k].heading, pts[k].curvature, L);
        const double yawNext = bodyYaw(pts[k + 1].heading, pts[k + 1].curvature, L);
        pathHeading = yawK + u * geometry::normalizeAngle(yawNext - yawK);
        // Signed along the path's left normal: > 0 when the path lies to the vehicle's left.
        const Eigen::Vector2d toPath = q - front;
        crossTrack = -std::sin(h) * toPath.x() + std::cos(h) * toPath.y();
      }
    }
    const double headingError = geometry::normalizeAngle(pathHeading - st.yaw);
    // Feed-forward from the reference at this time (the centre's curvature), not from the point
    // nearest to the front axle: that one lies L/2 ahead and turned the car in early.
    cmd.steering = steerForward + headingError +
                   std::atan2(gains_.stanleyGain * crossTrack, gains_.stanleySoftening + std::abs(v));
    return cmd;
  }

  // Reverse: pure pursuit on the rear axle.
  const Eigen::Vector2d rear(st.x, st.y);
  auto rearOf = [&](std::size_t k) {
    const double yaw = bodyYaw(pts[k].heading, pts[k].curvature, L);
    return Eigen::Vector2d(pts[k].position.x() - 0.5 * L * std::cos(yaw), pts[k].position.y() - 0.5 * L * std::sin(yaw));
  };
  std::size_t nearest = iRef;
  double nearestDistance = 1e300;
  for (std::size_t k = iRef > 30 ? iRef - 30 : 0; k < pts.size() && k <= iRef + 30; ++k) {
    const double d = (rearOf(k) - rear).norm();
    if (d < nearestDistance) {
      nearestDistance = d;
      nearest = k;
    }
  }
  const double lookAhead = std::clamp(gains_.lookAheadBase + gains_.lookAheadTime * std::abs(v), gains_.lookAheadBase,
                                      gains_.lookAheadMax);
  Eigen::Vector2d target = rearOf(nearest);
  for (std::size_t k = nearest; k < pts.size(); ++k) {
    // Stop at a cusp: the speed turns the other way.
    if (k > nearest && std::abs(pts[k].speed) > 0.05 && sign(pts[k].speed) != dir) break;
    target = rearOf(k);
    if ((target - rear).norm() >= lookAhead) break;
  }
  const Eigen::Vector2d toTarget = target - rear;
  const double distance = toTarget.norm();
  if (distance < 0.5) {
    cmd.steering = steerForward;
  } else {
    const double motionHeading = st.yaw + kPi;
    const double alpha = geometry::normalizeAngle(std::atan2(toTarget.y(), toTarget.x()) - motionHeading);
    const double curvature = 2.0 * std::sin(alpha) / distance;
    cmd.steering = -std::atan(L * curvature);
  }
  return cmd;
}

}  // namespace arbiter::simulation
