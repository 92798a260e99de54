#include "arbiter/geometry/polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace arbiter::geometry {

double normalizeAngle(double angle) {
  angle = std::remainder(angle, 2.0 * std::numbers::pi);
  return angle <= -std::numbers::pi ? angle + 2.0 * std::numbers::pi : angle;
}

std::array<Point2, 4> OrientedBox::corners() const {
  const Point2 forward{std::cos(yaw) * 0.5 * length, std::sin(yaw) * 0.5 * length};
  const Point2 leftward{-std::sin(yaw) * 0.5 * width, std::cos(yaw) * 0.5 * width};
  return {centre + forward + leftward, centre - forward + leftward, centre - forward - leftward,
          centre + forward - leftward};
}

bool OrientedBox::overlaps(const OrientedBox& other) const {
  if (geometry::distance(centre, other.centre) > circumradius() + other.circumradius()) return false;
  const auto ca = corners();
  const auto cb = other.corners();
  for (const double angle : {yaw, yaw + 0.5 * std::numbers::pi, other.yaw, other.yaw + 0.5 * std::numbers::pi}) {
    const Point2 axis{std::cos(angle), std::sin(angle)};
    double minA = dot(ca[0], axis), maxA = minA, minB = dot(cb[0], axis), maxB = minB;
    for (std::size_t k = 1; k < 4; ++k) {
      minA = std::min(minA, dot(ca[k], axis));
      maxA = std::max(maxA, dot(ca[k], axis));
      minB = std::min(minB, dot(cb[k], axis));
      maxB = std::max(maxB, dot(cb[k], axis));
    }
    if (maxA < minB || maxB < minA) return false;
  }
  return true;
}

namespace {
double pointSegmentDistance(Point2 p, Point2 a, Point2 b) {
  const Point2 ab = b - a;
  const double len2 = dot(ab, ab);
  const double u = len2 > 0.0 ? std::clamp(dot(p - a, ab) / len2, 0.0, 1.0) : 0.0;
  return distance(p, a + ab * u);
}
}  // namespace

double OrientedBox::distance(const OrientedBox& other) const {
  if (overlaps(other)) return 0.0;
  // Separate convex boxes: the nearest pair of points has a corner of one of them.
  const auto ca = corners();
  const auto cb = other.corners();
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < 4; ++i) {
    for (std::size_t k = 0; k < 4; ++k) {
      best = std::min(best, pointSegmentDistance(ca[i], cb[k], cb[(k + 1) % 4]));
      best = std::min(best, pointSegmentDistance(cb[i], ca[k], ca[(k + 1) % 4]));
    }
  }
  return best;
}

BoundingBox OrientedBox::bounds() const {
  BoundingBox box;
  for (const Point2& c : corners()) box.extend(c);
  return box;
}

Polyline::Polyline(std::vector<Point2> points) : points_(std::move(points)) {
  arc_.reserve(points_.size());
  double s = 0.0;
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (i > 0) s += distance(points_[i - 1], points_[i]);
    arc_.push_back(s);
  }
}

BoundingBox Polyline::bounds() const {
  BoundingBox box;
  for (const Point2& p : points_) box.extend(p);
  return box;
}

namespace {
// Index i of the segment [i, i+1] that contains arc length s (s already clamped).
std::size_t segmentAt(const std::vector<double>& arc, double s) {
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  const auto i = static_cast<std::size_t>(std::distance(arc.begin(), it));
  return std::clamp<std::size_t>(i == 0 ? 0 : i - 1, 0, arc.size() - 2);
}
}  // namespace

Point2 Polyline::pointAt(double s) const {
  if (points_.empty()) return {};
  if (points_.size() == 1) return points_.front();
  s = std::clamp(s, 0.0, length());
  const std::size_t i = segmentAt(arc_, s);
  const double segment = arc_[i + 1] - arc_[i];
  const double t = segment > 0.0 ? (s - arc_[i]) / segment : 0.0;
  return lerp(points_[i], points_[i + 1], t);
}

double Polyline::headingAt(double s) const {
  if (points_.size() < 2) return 0.0;
  std::size_t i = segmentAt(arc_, std::clamp(s, 0.0, length()));
  // Skip zero-length segments, which have no direction.
  while (i + 2 < points_.size() && arc_[i + 1] - arc_[i] <= 0.0) ++i;
  const Point2 d = points_[i + 1] - points_[i];
  return std::atan2(d.y, d.x);
}

Polyline::Projection Polyline::project(Point2 p) const {
  Projection best;
  if (points_.empty()) return best;
  if (points_.size() == 1) {
    best.point = points_.front();
    best.distance = distance(p, best.point);
    best.lateral = best.distance;
    return best;
  }
  double bestSquared = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i + 1 < points_.size(); ++i) {
    const Point2 a = points_[i];
    const Point2 d = points_[i + 1] - a;
    const double len2 = dot(d, d);
    const double t = len2 > 0.0 ? std::clamp(dot(p - a, d) / len2, 0.0, 1.0) : 0.0;
    const Point2 q = a + d * t;
    const Point2 e = p - q;
    const double squared = dot(e, e);
    if (squared < bestSquared) {
      bestSquared = squared;
      best.point = q;
      best.s = arc_[i] + t * (arc_[i + 1] - arc_[i]);
      best.distance = std::sqrt(squared);
      // The sign comes from the segment's direction; at a vertex both segments agree closely.
      best.lateral = cross(d, e) >= 0.0 ? best.distance : -best.distance;
    }
  }
  return best;
}

Polyline Polyline::reversed() const {
  return Polyline(std::vector<Point2>(points_.rbegin(), points_.rend()));
}

Polyline Polyline::slice(double s0, double s1) const {
  if (points_.size() < 2) return *this;
  s0 = std::clamp(s0, 0.0, length());
  s1 = std::clamp(s1, s0, length());
  std::vector<Point2> out{pointAt(s0)};
  for (std::size_t i = 0; i < points_.size(); ++i) {
    if (arc_[i] > s0 && arc_[i] < s1) out.push_back(points_[i]);
  }
  out.push_back(pointAt(s1));
  return Polyline(std::move(out));
}

void Polyline::append(const Polyline& other) {
  if (other.empty()) return;
  std::vector<Point2> joined = points_;
  auto first = other.points_.begin();
  if (!joined.empty() && distance(joined.back(), *first) < 1e-6) ++first;
  joined.insert(joined.end(), first, other.points_.end());
  *this = Polyline(std::move(joined));
}

std::vector<Point2> removeConsecutiveDuplicates(const std::vector<Point2>& points,
                                                double tolerance) {
  std::vector<Point2> out;
  out.reserve(points.size());
  for (const Point2& p : points) {
    if (out.empty() || distance(out.back(), p) > tolerance) out.push_back(p);
  }
  return out;
}

Polyline centreline(const Polyline& left, const Polyline& right) {
  if (left.size() < 2 || right.size() < 2) return {};
  // Relative arc lengths of the vertices of both bounds, merged, so no vertex is cut off.
  std::vector<double> fractions;
  for (const Polyline* bound : {&left, &right}) {
    const double len = bound->length();
    for (double s : bound->arcLengths()) fractions.push_back(len > 0.0 ? s / len : 0.0);
  }
  std::sort(fractions.begin(), fractions.end());
  std::vector<Point2> points;
  double last = -1.0;
  for (double f : fractions) {
    if (f - last < 1e-4) continue;  // merge near-identical samples
    last = f;
    points.push_back(lerp(left.pointAt(f * left.length()), right.pointAt(f * right.length()), 0.5));
  }
  // Make sure the end is exactly the midpoint of the end points.
  const Point2 end = lerp(left.back(), right.back(), 0.5);
  if (distance(points.back(), end) > 1e-9) {
    if (1.0 - last < 1e-4) points.back() = end; else points.push_back(end);
  }
  return Polyline(removeConsecutiveDuplicates(points));
}

}  // namespace arbiter::geometry
