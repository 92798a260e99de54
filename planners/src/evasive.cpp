#include "arbiter/planners/evasive.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <tuple>

#include "arbiter/geometry/collision.hpp"
#include "lane_path.hpp"

namespace arbiter::planners {

namespace {

// Quintic from 0 to `offset` in time T with zero speed and acceleration at both ends.
struct Quintic {
  double offset, T;
  double value(double t) const {
    const double u = std::clamp(t / T, 0.0, 1.0);
    return offset * u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
  }
  double rate(double t) const {
    if (t >= T) return 0.0;
    const double u = std::clamp(t / T, 0.0, 1.0);
    return offset * 30.0 * u * u * (1.0 - u) * (1.0 - u) / T;
  }
};

geometry::PredictedObject toGeometry(const ObjectPrediction& object, geometry::Id id, double t0,
                                     double horizonEnd) {
  geometry::PredictedObject out;
  out.id = id;
  out.length = object.length;
  out.width = object.width;
  for (const auto& p : object.poses) {
    out.prediction.push_back({t0 + p.time, {{p.position.x(), p.position.y()}, p.heading}, p.speed});
  }
  // geometry treats an object as absent after its last state: extend the prediction at
  // constant speed to the end of the horizon (the planners' convention for predictions).
  if (!object.poses.empty() && object.poses.size() > 1 && t0 + object.poses.back().time < horizonEnd) {
    const auto& q = object.poses.back();
    const double dt = horizonEnd - (t0 + q.time);
    const Eigen::Vector2d p = q.position + dt * q.speed * Eigen::Vector2d(std::cos(q.heading), std::sin(q.heading));
    out.prediction.push_back({horizonEnd, {{p.x(), p.y()}, q.heading}, q.speed});
  }
  return out;
}

}  // namespace

std::vector<EvasiveCandidate> evasiveCandidates(const EgoState& ego,
                                                const std::vector<Eigen::Vector2d>& path,
                                                const std::vector<ObjectPrediction>& objects,
                                                const VehicleParameters& vehicle,
                                                const EvasiveOptions& options) {
  const detail::LanePath lane(ego, path);
  const double dt = options.stepTime > 0.0 ? options.stepTime : 0.1;
  const int steps = std::max(1, static_cast<int>(std::lround(options.horizon / dt)));
  std::vector<geometry::PredictedObject> predicted;
  for (std::size_t i = 0; i < objects.size(); ++i) {
    predicted.push_back(toGeometry(objects[i], static_cast<geometry::Id>(i), ego.time,
                                   ego.time + dt * steps));
  }
  const geometry::CollisionChecker checker;
  const geometry::VehicleShape shape{vehicle.length, vehicle.width};

  std::vector<EvasiveCandidate> out;
  for (const double offset : options.offsets) {
    for (const double duration : options.durations) {
      for (const double decel : options.decelerations) {
        EvasiveCandidate c;
        c.lateralOffset = offset;
        c.duration = duration;
        c.deceleration = decel;
        const Quintic q{offset, std::max(duration, dt)};
        const double v0 = std::max(0.0, ego.speed);
        for (int k = 0; k <= steps; ++k) {
          const double t = dt * k;
          // Constant deceleration until standstill.
          const double tStop = decel > 0.0 ? v0 / decel : std::numeric_limits<double>::infinity();
          const double tb = std::min(t, tStop);
          const double s = v0 * tb - 0.5 * decel * tb * tb;
          const double v = std::max(0.0, v0 - decel * tb);
          TrajectoryPoint p;
          p.time = ego.time + t;
          p.position = lane.position(s, lane.offset() + q.value(t));
          // Heading: the lane's plus the slope of the offset (dd/ds = rate / v).
          p.heading = lane.heading(s) + (v > 0.1 ? std::atan2(q.rate(t), v) : 0.0);
          p.speed = std::hypot(v, q.rate(t));
          p.acceleration = t < tStop ? -decel : 0.0;
          c.trajectory.points.push_back(p);
        }
        auto& pts = c.trajectory.points;
        c.withinLimits = true;
        for (std::size_t k = 0; k + 1 < pts.size(); ++k) {
          const double ds = (pts[k + 1].position - pts[k].position).norm();
          if (ds > 1e-3) {
            pts[k].curvature = std::remainder(pts[k + 1].heading - pts[k].heading, 2.0 * std::numbers::pi) / ds;
          }
          const double alat = pts[k].speed * pts[k].speed * std::abs(pts[k].curvature);
          c.maxLateralAcceleration = std::max(c.maxLateralAcceleration, alat);
          if (alat > options.maxLateralAcceleration || std::abs(pts[k].curvature) > vehicle.maxCurvature) {
            c.withinLimits = false;
          }
        }
        std::vector<geometry::TimedPose> poses;
        poses.reserve(pts.size());
        for (const auto& p : pts) {
          poses.push_back({p.time, {{p.position.x(), p.position.y()}, p.heading}, p.speed});
        }
        const geometry::CollisionReport report = checker.check(shape, poses, predicted);
        c.collisionFree = !report.collision;
        c.collisionTime = report.firstCollisionTime;
        if (report.firstCollisionObject) {
          c.collisionObject = objects[static_cast<std::size_t>(*report.firstCollisionObject)].id;
        }
        c.minDistance = report.minDistance;
        if (report.minDistanceObject) {
          c.closestObject = objects[static_cast<std::size_t>(*report.minDistanceObject)].id;
        }
        out.push_back(std::move(c));
      }
    }
  }
  return out;
}

std::optional<std::size_t> bestEvasiveCandidate(const std::vector<EvasiveCandidate>& candidates) {
  std::optional<std::size_t> best;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& c = candidates[i];
    if (!c.collisionFree || !c.withinLimits) continue;
    if (!best) {
      best = i;
      continue;
    }
    const auto& b = candidates[*best];
    const auto key = [](const EvasiveCandidate& e) {
      return std::make_tuple(-e.minDistance, std::abs(e.lateralOffset), e.duration);
    };
    if (key(c) < key(b)) best = i;
  }
  return best;
}

}  // namespace arbiter::planners
