#include "arbiter/geometry/collision.hpp"

#include <fcl/geometry/shape/box.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace arbiter::geometry {

namespace {

// FCL is 3-D: footprints become boxes this tall, all standing on the same ground, so that
// distances between them are the 2-D distances. Penetration depth would be 3-D (the height for
// flat boxes), so it is computed in 2-D below instead.
constexpr double kBoxHeight = 10.0;

fcl::Transform3d transform(const Pose2& pose) {
  fcl::Transform3d tf = fcl::Transform3d::Identity();
  tf.translation() = fcl::Vector3d(pose.position.x, pose.position.y, 0.0);
  tf.linear() = Eigen::AngleAxisd(pose.yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return tf;
}

/// Largest gap between the boxes' projections over the four box axes (separating axis
/// theorem): > 0 means apart and is a lower bound of their distance (exact when the boxes are
/// parallel side by side), <= 0 means overlapping by the 2-D penetration depth -separation.
double separation(const Pose2& a, double lengthA, double widthA, const Pose2& b, double lengthB,
                  double widthB) {
  const Point2 ua{std::cos(a.yaw), std::sin(a.yaw)};
  const Point2 ub{std::cos(b.yaw), std::sin(b.yaw)};
  const Point2 va{-ua.y, ua.x};
  const Point2 vb{-ub.y, ub.x};
  const Point2 d = b.position - a.position;
  double best = -std::numeric_limits<double>::infinity();
  for (const Point2& axis : {ua, va, ub, vb}) {
    const double ra = 0.5 * lengthA * std::abs(dot(ua, axis)) + 0.5 * widthA * std::abs(dot(va, axis));
    const double rb = 0.5 * lengthB * std::abs(dot(ub, axis)) + 0.5 * widthB * std::abs(dot(vb, axis));
    best = std::max(best, std::abs(dot(d, axis)) - ra - rb);
  }
  return best;
}

BoundingBox predictionBounds(const PredictedObject& o) {
  BoundingBox box;
  for (const TimedPose& s : o.prediction) box.extend(s.pose.position);
  return box.inflated(0.5 * std::hypot(o.length, o.width));
}

}  // namespace

std::optional<TimedPose> stateAt(const PredictedObject& object, double t) {
  const auto& p = object.prediction;
  if (p.empty()) return std::nullopt;
  if (p.size() == 1) {
    TimedPose s = p.front();
    s.t = t;
    return s;
  }
  constexpr double kEps = 1e-9;
  if (t < p.front().t - kEps || t > p.back().t + kEps) return std::nullopt;
  const auto it = std::lower_bound(p.begin(), p.end(), t,
                                   [](const TimedPose& s, double time) { return s.t < time; });
  if (it == p.begin()) return p.front();
  if (it == p.end()) return p.back();
  const TimedPose& b = *it;
  const TimedPose& a = *(it - 1);
  const double dt = b.t - a.t;
  const double u = dt > 0.0 ? std::clamp((t - a.t) / dt, 0.0, 1.0) : 0.0;
  TimedPose s;
  s.t = t;
  s.pose.position = lerp(a.pose.position, b.pose.position, u);
  s.pose.yaw = normalizeAngle(a.pose.yaw + u * normalizeAngle(b.pose.yaw - a.pose.yaw));
  s.speed = a.speed + u * (b.speed - a.speed);
  return s;
}

PredictedObject toPredictedObject(const Obstacle& obstacle, double timeStep) {
  PredictedObject o;
  o.id = obstacle.id;
  const Shape& shape = obstacle.shape;
  Point2 offset = shape.centre;
  double yawOffset = shape.orientation;
  switch (shape.kind) {
    case Shape::Kind::Rectangle:
      o.length = shape.length;
      o.width = shape.width;
      break;
    case Shape::Kind::Circle:
      o.length = o.width = 2.0 * shape.radius;
      break;
    case Shape::Kind::Polygon: {
      BoundingBox box;
      for (const Point2& v : shape.vertices) box.extend(v);
      o.length = box.max.x - box.min.x;
      o.width = box.max.y - box.min.y;
      offset = lerp(box.min, box.max, 0.5);
      yawOffset = 0.0;
      break;
    }
  }
  // Set-based states: the one box must cover every position and orientation of every state's
  // set (conservative), so it grows by the largest such extent around the state's centre.
  const double baseLength = o.length;
  const double baseWidth = o.width;
  auto cover = [&](const ObstacleState& s) {
    const double delta = s.orientationSet ? std::min(0.5 * s.orientationSet->length(), 0.5 * std::numbers::pi) : 0.0;
    double halfLength = 0.5 * (baseLength * std::cos(delta) + baseWidth * std::sin(delta));
    double halfWidth = 0.5 * (baseLength * std::sin(delta) + baseWidth * std::cos(delta));
    double along = 0.0;
    double across = 0.0;
    const Point2 u{std::cos(s.orientation), std::sin(s.orientation)};
    const Point2 v{-u.y, u.x};
    auto reach = [&](Point2 p) {
      along = std::max(along, std::abs(dot(p - s.position, u)));
      across = std::max(across, std::abs(dot(p - s.position, v)));
    };
    for (const Shape& set : s.positionSet) {
      switch (set.kind) {
        case Shape::Kind::Rectangle: {
          const OrientedBox box{set.centre, set.orientation, set.length, set.width};
          for (const Point2& c : box.corners()) reach(c);
          break;
        }
        case Shape::Kind::Circle:
          reach(set.centre + u * set.radius);
          reach(set.centre - u * set.radius);
          reach(set.centre + v * set.radius);
          reach(set.centre - v * set.radius);
          break;
        case Shape::Kind::Polygon:
          for (const Point2& p : set.vertices) reach(p);
          break;
      }
    }
    halfLength += along;
    halfWidth += across;
    o.length = std::max(o.length, 2.0 * halfLength);
    o.width = std::max(o.width, 2.0 * halfWidth);
  };
  cover(obstacle.initial);
  for (const ObstacleState& s : obstacle.trajectory) cover(s);
  auto add = [&](const ObstacleState& s) {
    // The shape's centre is given in the obstacle's frame.
    const double c = std::cos(s.orientation);
    const double sn = std::sin(s.orientation);
    const Point2 centre = s.position + Point2{c * offset.x - sn * offset.y, sn * offset.x + c * offset.y};
    o.prediction.push_back({s.timeStep * timeStep, {centre, normalizeAngle(s.orientation + yawOffset)}, s.velocity});
  };
  add(obstacle.initial);
  for (const ObstacleState& s : obstacle.trajectory) add(s);
  return o;
}

CollisionChecker::CollisionChecker(CollisionOptions options) : options_(options) {}

CollisionReport CollisionChecker::check(const VehicleShape& ego,
                                        std::span<const TimedPose> egoTrajectory,
                                        std::span<const PredictedObject> objects) const {
  CollisionReport report;
  if (egoTrajectory.empty() || objects.empty()) return report;
  const fcl::Boxd egoBox(ego.length, ego.width, kBoxHeight);
  const double egoRadius = 0.5 * std::hypot(ego.length, ego.width);

  // Broad phase 1: objects whose whole prediction stays far from the whole trajectory.
  BoundingBox egoBounds;
  for (const TimedPose& s : egoTrajectory) egoBounds.extend(s.pose.position);
  egoBounds = egoBounds.inflated(egoRadius + (options_.computeDistance ? options_.distanceLimit : 0.0));
  std::vector<std::size_t> relevant;
  std::vector<fcl::Boxd> boxes;
  boxes.reserve(objects.size());
  for (std::size_t j = 0; j < objects.size(); ++j) {
    boxes.emplace_back(objects[j].length, objects[j].width, kBoxHeight);
    if (predictionBounds(objects[j]).intersects(egoBounds)) relevant.push_back(j);
  }

  struct Pair {
    double lowerBound;
    std::size_t sample;
    std::size_t object;
    Pose2 pose;
  };
  std::vector<Pair> candidates;
  candidates.reserve(egoTrajectory.size() * relevant.size());
  // Ego times increase, so each object's prediction is walked with a cursor instead of a
  // binary search per sample.
  std::vector<std::size_t> cursor(objects.size(), 0);
  auto stateNow = [&](std::size_t j, double t) -> std::optional<TimedPose> {
    const auto& p = objects[j].prediction;
    if (p.size() < 2) return stateAt(objects[j], t);
    constexpr double kEps = 1e-9;
    if (t < p.front().t - kEps || t > p.back().t + kEps) return std::nullopt;
    std::size_t& c = cursor[j];
    while (c + 2 < p.size() && p[c + 1].t <= t) ++c;
    const TimedPose& a = p[c];
    const TimedPose& b = p[c + 1];
    const double dt = b.t - a.t;
    const double u = dt > 0.0 ? std::clamp((t - a.t) / dt, 0.0, 1.0) : 0.0;
    return TimedPose{t,
                     {lerp(a.pose.position, b.pose.position, u),
                      a.pose.yaw + u * normalizeAngle(b.pose.yaw - a.pose.yaw)},
                     a.speed + u * (b.speed - a.speed)};
  };
  // The distance between two boxes is at most the distance of their centres: pairs whose lower
  // bound exceeds the smallest centre distance seen cannot be the closest.
  double upperBound = options_.distanceLimit;
  const fcl::CollisionRequestd collisionRequest;
  // Broad phase 2, per sample: bounding circles at the same instant.
  for (std::size_t i = 0; i < egoTrajectory.size(); ++i) {
    const TimedPose& e = egoTrajectory[i];
    fcl::Transform3d egoTf;
    bool egoTfReady = false;
    for (const std::size_t j : relevant) {
      const PredictedObject& o = objects[j];
      const auto s = stateNow(j, e.t);
      if (!s) continue;
      const double centres = distance(e.pose.position, s->pose.position);
      upperBound = std::min(upperBound, centres);
      const double lowerBound = centres - egoRadius - 0.5 * std::hypot(o.length, o.width);
      // Cheap exact 2-D test first; FCL confirms the overlap (and stays the narrow phase).
      const double gap = lowerBound <= 0.0 && !report.collision
                             ? separation(e.pose, ego.length, ego.width, s->pose, o.length, o.width)
                             : 1.0;
      if (gap <= 0.0) {
        if (!egoTfReady) {
          egoTf = transform(e.pose);
          egoTfReady = true;
        }
        fcl::CollisionResultd result;
        ++report.narrowPhaseChecks;
        fcl::collide(&egoBox, egoTf, &boxes[j], transform(s->pose), collisionRequest, result);
        if (result.isCollision()) {
          report.collision = true;
          report.firstCollisionTime = e.t;
          report.firstCollisionObject = o.id;
          report.penetrationDepth = -gap;
        }
      }
      if (options_.computeDistance && lowerBound < upperBound) {
        candidates.push_back({std::max(0.0, lowerBound), i, j, s->pose});
      }
    }
    if (report.collision && !options_.computeDistance) break;
  }

  if (report.collision) {
    report.minDistance = 0.0;
    report.minDistanceTime = report.firstCollisionTime;
    report.minDistanceObject = report.firstCollisionObject;
    return report;
  }
  // Exact distances in order of their lower bounds, until no remaining pair can be closer.
  std::erase_if(candidates, [&](const Pair& c) { return c.lowerBound > upperBound; });
  std::sort(candidates.begin(), candidates.end(),
            [](const Pair& a, const Pair& b) { return a.lowerBound < b.lowerBound; });
  const fcl::DistanceRequestd distanceRequest;
  for (const Pair& c : candidates) {
    if (c.lowerBound >= report.minDistance) break;
    // The axis gap is a tighter lower bound than the circles': skip pairs it rules out.
    const PredictedObject& o = objects[c.object];
    if (separation(egoTrajectory[c.sample].pose, ego.length, ego.width, c.pose, o.length, o.width) >=
        report.minDistance) {
      continue;
    }
    fcl::DistanceResultd result;
    ++report.narrowPhaseChecks;
    const double d = fcl::distance(&egoBox, transform(egoTrajectory[c.sample].pose), &boxes[c.object],
                                   transform(c.pose), distanceRequest, result);
    if (d < report.minDistance) {
      report.minDistance = std::max(0.0, d);
      report.minDistanceTime = egoTrajectory[c.sample].t;
      report.minDistanceObject = objects[c.object].id;
    }
  }
  return report;
}

LaneGaps laneGaps(const Corridor& lane, const Pose2& egoPose, double egoSpeed,
                  const VehicleShape& ego, std::span<const PredictedObject> objects, double t) {
  LaneGaps gaps;
  if (lane.reference.size() < 2) return gaps;
  const double egoS = lane.reference.project(egoPose.position).s;
  for (const PredictedObject& o : objects) {
    const auto s = stateAt(o, t);
    if (!s) continue;
    const Polyline::Projection p = lane.reference.project(s->pose.position);
    const auto [left, right] = lane.lateralLimitsAt(p.s);
    if (p.lateral > left || p.lateral < right) continue;  // not on this lane
    GapInfo info;
    info.object = o.id;
    info.objectS = p.s;
    info.objectSpeed = s->speed * std::cos(normalizeAngle(s->pose.yaw - lane.reference.headingAt(p.s)));
    const double halfLengths = 0.5 * (ego.length + o.length);
    if (p.s > egoS) {
      info.gap = p.s - egoS - halfLengths;
      const double closing = egoSpeed - info.objectSpeed;
      if (info.gap <= 0.0) info.ttc = 0.0;
      else if (closing > 0.0) info.ttc = info.gap / closing;
      if (!gaps.leader || info.objectS < gaps.leader->objectS) gaps.leader = info;
    } else {
      info.gap = egoS - p.s - halfLengths;
      const double closing = info.objectSpeed - egoSpeed;
      if (info.gap <= 0.0) info.ttc = 0.0;
      else if (closing > 0.0) info.ttc = info.gap / closing;
      if (!gaps.follower || info.objectS > gaps.follower->objectS) gaps.follower = info;
    }
  }
  return gaps;
}

}  // namespace arbiter::geometry
