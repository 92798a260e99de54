#include "arbiter/planners/trajectory_check.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

namespace arbiter::planners {

namespace {

using Vec = Eigen::Vector2d;

double cross(const Vec& a, const Vec& b) { return a.x() * b.y() - a.y() * b.x(); }

// Signed distance of p to a polyline, positive on its left, from the nearest segment (end
// segments extended, so points beside the ends still get a side).
double signedDistance(const std::vector<Vec>& line, const Vec& p) {
  double best = std::numeric_limits<double>::infinity();
  double signedBest = best;
  for (std::size_t i = 0; i + 1 < line.size(); ++i) {
    const Vec a = line[i];
    const Vec e = line[i + 1] - a;
    const double len2 = e.squaredNorm();
    if (len2 <= 0.0) {
      continue;
    }
    double t = (p - a).dot(e) / len2;
    const bool first = i == 0, last = i + 2 == line.size();
    t = std::clamp(t, first ? -1e9 : 0.0, last ? 1e9 : 1.0);
    const double dist = (a + t * e - p).norm();
    if (dist < best) {
      best = dist;
      signedBest = cross(e, p - a) >= 0.0 ? dist : -dist;
    }
  }
  return signedBest;
}

Vec objectCentreAt(const ObjectPrediction& o, double t, double* heading) {
  const auto& poses = o.poses;
  const auto extrapolate = [&](const PredictedPose& q) {
    *heading = q.heading;
    return Vec(q.position + (t - q.time) * q.speed * Vec(std::cos(q.heading), std::sin(q.heading)));
  };
  if (poses.size() == 1 || t <= poses.front().time) {
    *heading = poses.front().heading;
    return poses.front().position;
  }
  if (t >= poses.back().time) {
    return extrapolate(poses.back());
  }
  for (std::size_t i = 0; i + 1 < poses.size(); ++i) {
    if (t <= poses[i + 1].time) {
      const double u = (t - poses[i].time) / std::max(1e-9, poses[i + 1].time - poses[i].time);
      *heading = poses[i].heading;
      return poses[i].position + u * (poses[i + 1].position - poses[i].position);
    }
  }
  return extrapolate(poses.back());
}

}  // namespace

CheckReport checkTrajectory(const CorridorProblem& problem, const VehicleParameters& vehicle,
                            const PlannerOptions& options, const Trajectory& trajectory,
                            const CheckTolerances& tol) {
  CheckReport report;
  report.minBoundClearance = std::numeric_limits<double>::infinity();
  report.minLeaderDistance = std::numeric_limits<double>::infinity();
  const auto fail = [&](double t, const std::string& what, double amount) {
    std::ostringstream line;
    line << "t=" << t << ": " << what << " (by " << amount << ")";
    report.violations.push_back(line.str());
  };
  const auto& pts = trajectory.points;
  if (pts.size() < 2) {
    report.violations.push_back("trajectory has fewer than two points");
    return report;
  }
  for (const auto& p : pts) {
    if (!std::isfinite(p.time) || !p.position.allFinite() || !std::isfinite(p.heading) ||
        !std::isfinite(p.speed) || !std::isfinite(p.acceleration) || !std::isfinite(p.curvature)) {
      report.violations.push_back("trajectory has a non-finite value");
      return report;
    }
  }
  const double dt = options.stepTime;
  // The first point is the ego state (moved sideways by at most the planner's start projection).
  if ((pts.front().position - problem.ego.position).norm() > 0.05 + std::max(0.0, options.maxStartProjection)) {
    fail(pts.front().time, "first point is not at the ego position",
         (pts.front().position - problem.ego.position).norm());
  }
  if (std::abs(pts.front().speed - problem.ego.speed) > tol.speed) {
    fail(pts.front().time, "first point is not at the ego speed",
         std::abs(pts.front().speed - problem.ego.speed));
  }

  const double halfL = 0.5 * vehicle.length, halfW = 0.5 * vehicle.width;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto& p = pts[k];
    const double t = p.time;
    if (k > 0 && std::abs(p.time - pts[k - 1].time - dt) > 1e-6) {
      fail(t, "time step differs from the planner's", p.time - pts[k - 1].time - dt);
    }
    if (p.speed < -tol.speed) fail(t, "negative speed", -p.speed);
    if (p.speed > vehicle.maxSpeed + tol.speed) fail(t, "speed above max", p.speed - vehicle.maxSpeed);
    if (p.acceleration > vehicle.maxAcceleration + tol.acceleration ||
        p.acceleration < vehicle.minAcceleration - tol.acceleration) {
      fail(t, "acceleration out of limits", p.acceleration);
    }
    if (std::abs(p.curvature) > vehicle.maxCurvature + tol.curvature) {
      fail(t, "curvature above max", std::abs(p.curvature) - vehicle.maxCurvature);
    }
    const double alat = p.speed * p.speed * std::abs(p.curvature);
    report.maxLateralAcceleration = std::max(report.maxLateralAcceleration, alat);
    if (k > 0 && alat > vehicle.maxLateralAcceleration + tol.lateralAcceleration) {
      fail(t, "lateral acceleration above max", alat - vehicle.maxLateralAcceleration);
    }
    if (k > 0) {
      const auto& q = pts[k - 1];
      // Finite differences: the trajectory's own fields must agree with its motion.
      const double accel = (p.speed - q.speed) / dt;
      if (accel > vehicle.maxAcceleration + tol.acceleration ||
          accel < vehicle.minAcceleration - tol.acceleration) {
        fail(t, "speed changes faster than the acceleration limits", accel);
      }
      const double jerk = (p.acceleration - q.acceleration) / dt;
      if (std::abs(jerk) > vehicle.maxJerk + tol.jerk) {
        fail(t, "jerk above max", std::abs(jerk) - vehicle.maxJerk);
      }
      const Vec step = p.position - q.position;
      const double expected = 0.5 * (p.speed + q.speed) * dt;
      if (std::abs(step.norm() - expected) > 0.02 + 0.05 * expected) {
        fail(t, "distance travelled does not match the speed", step.norm() - expected);
      }
      if (step.norm() > 0.2) {
        const double mid = q.heading + 0.5 * std::remainder(p.heading - q.heading, 2 * std::numbers::pi);
        const double dir = std::atan2(step.y(), step.x());
        const double err = std::abs(std::remainder(dir - mid, 2 * std::numbers::pi));
        if (err > 0.05) fail(t, "motion does not follow the heading", err);
        const double turn = std::abs(std::remainder(p.heading - q.heading, 2 * std::numbers::pi)) / step.norm();
        if (turn > 1.1 * vehicle.maxCurvature + tol.curvature) {
          fail(t, "heading turns faster than the curvature limit", turn);
        }
      }
    }

    // Footprint rectangle: corners and edge midpoints inside both bounds.
    const Vec f(std::cos(p.heading), std::sin(p.heading));
    const Vec l(-f.y(), f.x());
    for (const double a : {-halfL, 0.0, halfL}) {
      for (const double b : {-halfW, halfW}) {
        const Vec c = p.position + a * f + b * l;
        const double toLeft = -signedDistance(problem.leftBound, c);
        const double toRight = signedDistance(problem.rightBound, c);
        const double clearance = std::min(toLeft, toRight);
        report.minBoundClearance = std::min(report.minBoundClearance, clearance);
        if (clearance < -tol.position) {
          fail(t, toLeft < toRight ? "footprint crosses the left bound" : "footprint crosses the right bound",
               -clearance);
        }
      }
    }

    // Leaders ahead at the start: bumper-to-bumper distance along the leader's heading.
    const Vec egoFront = p.position + halfL * f;
    for (const auto& leader : problem.leaders) {
      if (leader.poses.empty()) continue;
      double h0 = 0.0;
      const Vec c0 = objectCentreAt(leader, 0.0, &h0);
      const Vec d0(std::cos(h0), std::sin(h0));
      if ((c0 - 0.5 * leader.length * d0 - problem.ego.position).dot(d0) <= 0.0) {
        continue;  // not ahead of the ego
      }
      double h = 0.0;
      const Vec c = objectCentreAt(leader, t - problem.ego.time, &h);
      const Vec dir(std::cos(h), std::sin(h));
      const double gap = (c - 0.5 * leader.length * dir - egoFront).dot(dir);
      report.minLeaderDistance = std::min(report.minLeaderDistance, gap);
      if (gap < options.standstillDistance - tol.position) {
        fail(t, "closer to leader '" + leader.id + "' than the standstill distance",
             options.standstillDistance - gap);
      }
    }
    for (const auto& stop : problem.stops) {
      const Vec dir(std::cos(stop.heading), std::sin(stop.heading));
      const Vec egoFront0 = problem.ego.position +
                            halfL * Vec(std::cos(problem.ego.heading), std::sin(problem.ego.heading));
      if ((stop.position - egoFront0).dot(dir) < 0.0) {
        continue;  // already passed
      }
      const double before = (stop.position - egoFront).dot(dir);
      if (before < -tol.position) {
        fail(t, "front passes stop object '" + stop.id + "'", -before);
      }
    }
  }
  return report;
}

}  // namespace arbiter::planners
