#include "arbiter/planners/stop_profiles.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "lane_path.hpp"

namespace arbiter::planners {

namespace {

struct Longitudinal {
  double s = 0.0, v = 0.0, a = 0.0;
};

double finiteOr(double value, double fallback) { return std::isfinite(value) ? value : fallback; }

Trajectory stopProfile(EgoState ego, const std::vector<Eigen::Vector2d>& path, double decel,
                       double jerk, bool releaseBeforeStop, const StopProfileOptions& o) {
  if (!ego.position.allFinite()) ego.position.setZero();
  ego.heading = finiteOr(ego.heading, 0.0);
  ego.speed = std::max(0.0, finiteOr(ego.speed, 0.0));
  ego.time = finiteOr(ego.time, 0.0);
  decel = std::max(0.1, finiteOr(decel, 3.0));
  jerk = std::max(0.1, finiteOr(jerk, 2.0));
  const double dt = o.stepTime > 0.0 ? o.stepTime : 0.1;
  // Start from the current acceleration, limited to what the profile may command.
  Longitudinal st{0.0, ego.speed, std::clamp(finiteOr(ego.acceleration, 0.0), -decel, 2.0)};
  const detail::LanePath stopPath(ego, path);

  Trajectory out;
  const auto maxSteps = static_cast<int>(std::ceil(std::max(o.maxDuration, o.minDuration) / dt));
  double standstillSince = -1.0;
  for (int k = 0; k <= maxSteps; ++k) {
    const double t = dt * k;
    TrajectoryPoint p;
    p.time = ego.time + t;
    p.position = stopPath.position(st.s);
    p.heading = stopPath.heading(st.s);
    p.speed = st.v;
    p.acceleration = st.a;
    out.points.push_back(p);
    if (st.v <= 0.0 && standstillSince < 0.0) standstillSince = t;
    if (standstillSince >= 0.0 && t >= standstillSince + o.hold && t >= o.minDuration) break;
    if (st.v <= 0.0) {
      st.a = 0.0;
      continue;
    }
    // Target acceleration: -decel; when releasing, ramp back to zero so the speed reaches
    // zero together with the acceleration (speed lost while ramping a to 0 is a^2 / 2j).
    double target = -decel;
    // (Half a step of look-ahead: the ramp starts at the step boundary.)
    if (releaseBeforeStop && st.a < 0.0 &&
        st.v <= st.a * st.a / (2.0 * jerk) - 0.5 * st.a * dt) {
      target = 0.0;
    }
    const double aNext = st.a + std::clamp(target - st.a, -jerk * dt, jerk * dt);
    double vNext = st.v + 0.5 * (st.a + aNext) * dt;
    double ds = 0.5 * (st.v + std::max(0.0, vNext)) * dt;
    if (vNext <= 1e-3) {
      // Stops within this step: distance of a stop at the mean deceleration.
      const double a = std::min(-1e-3, 0.5 * (st.a + aNext));
      ds = std::min(ds, st.v * st.v / (-2.0 * a));
      vNext = 0.0;
    }
    st.s += ds;
    st.v = vNext;
    st.a = vNext > 0.0 ? aNext : 0.0;
  }
  // Curvature from the heading change of the path (zero at standstill, where it is unused).
  for (std::size_t k = 0; k + 1 < out.points.size(); ++k) {
    const double ds = (out.points[k + 1].position - out.points[k].position).norm();
    if (ds > 1e-3) {
      out.points[k].curvature =
          std::remainder(out.points[k + 1].heading - out.points[k].heading, 2.0 * std::numbers::pi) / ds;
    }
  }
  return out;
}

}  // namespace

Trajectory safeStop(const EgoState& ego, const std::vector<Eigen::Vector2d>& path,
                    const StopProfileOptions& options) {
  return stopProfile(ego, path, options.deceleration, options.jerk, true, options);
}

Trajectory emergencyStop(const EgoState& ego, const std::vector<Eigen::Vector2d>& path,
                         const VehicleParameters& vehicle, const StopProfileOptions& options) {
  return stopProfile(ego, path, vehicle.emergencyDeceleration, vehicle.emergencyJerk, false,
                     options);
}

double stoppingDistance(const Trajectory& trajectory) {
  double distance = 0.0;
  for (std::size_t k = 1; k < trajectory.points.size(); ++k) {
    distance += (trajectory.points[k].position - trajectory.points[k - 1].position).norm();
  }
  return distance;
}

}  // namespace arbiter::planners
