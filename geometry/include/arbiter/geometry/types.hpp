#pragma once
// Basic 2-D value types of the geometry module: points, poses, axis-aligned bounding boxes,
// oriented boxes (vehicle footprints) and the 64-bit element id shared by every map element.
// Coordinates are metres in a local Cartesian frame (x east, y north after projection).

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

namespace arbiter::geometry {

/// Map element id. Lanelet2 ids reach 9.2e18, so 64 bits are required.
using Id = std::int64_t;

struct Point2 {
  double x = 0.0;
  double y = 0.0;

  friend constexpr Point2 operator+(Point2 a, Point2 b) { return {a.x + b.x, a.y + b.y}; }
  friend constexpr Point2 operator-(Point2 a, Point2 b) { return {a.x - b.x, a.y - b.y}; }
  friend constexpr Point2 operator*(Point2 a, double k) { return {a.x * k, a.y * k}; }
  friend constexpr Point2 operator*(double k, Point2 a) { return {a.x * k, a.y * k}; }
  friend constexpr bool operator==(Point2 a, Point2 b) = default;
};

constexpr double dot(Point2 a, Point2 b) { return a.x * b.x + a.y * b.y; }
/// z component of the 3-D cross product: > 0 when b is counter-clockwise (left) of a.
constexpr double cross(Point2 a, Point2 b) { return a.x * b.y - a.y * b.x; }
inline double norm(Point2 a) { return std::hypot(a.x, a.y); }
inline double distance(Point2 a, Point2 b) { return norm(a - b); }
/// Linear interpolation between a (t = 0) and b (t = 1).
constexpr Point2 lerp(Point2 a, Point2 b, double t) { return a + (b - a) * t; }
/// Angle wrapped to (-pi, pi].
double normalizeAngle(double angle);

/// A closed interval [min, max] (arc lengths, CommonRoad value sets, time steps).
struct Interval {
  double min = 0.0;
  double max = 0.0;
  bool contains(double v) const { return v >= min && v <= max; }
  double length() const { return max - min; }
  double centre() const { return 0.5 * (min + max); }
  friend constexpr bool operator==(const Interval&, const Interval&) = default;
};

struct Pose2 {
  Point2 position;
  double yaw = 0.0;  ///< heading in radians, counter-clockwise from +x
};

/// Axis-aligned bounding box; empty until a point is added.
struct BoundingBox {
  Point2 min{std::numeric_limits<double>::infinity(), std::numeric_limits<double>::infinity()};
  Point2 max{-std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity()};

  bool empty() const { return min.x > max.x || min.y > max.y; }
  void extend(Point2 p) {
    min = {std::min(min.x, p.x), std::min(min.y, p.y)};
    max = {std::max(max.x, p.x), std::max(max.y, p.y)};
  }
  void extend(const BoundingBox& other) {
    if (!other.empty()) {
      extend(other.min);
      extend(other.max);
    }
  }
  BoundingBox inflated(double margin) const {
    return {{min.x - margin, min.y - margin}, {max.x + margin, max.y + margin}};
  }
  bool contains(Point2 p) const { return p.x >= min.x && p.x <= max.x && p.y >= min.y && p.y <= max.y; }
  bool intersects(const BoundingBox& o) const {
    return !(o.min.x > max.x || o.max.x < min.x || o.min.y > max.y || o.max.y < min.y);
  }
};

/// A rectangle of the given length (along yaw) and width, centred on centre: the footprint of
/// a vehicle or an obstacle.
struct OrientedBox {
  Point2 centre;
  double yaw = 0.0;
  double length = 0.0;
  double width = 0.0;

  /// Corners counter-clockwise: front-left, rear-left, rear-right, front-right.
  std::array<Point2, 4> corners() const;
  BoundingBox bounds() const;
  /// Radius of the circumscribed circle (cheap broad-phase bound).
  double circumradius() const { return 0.5 * std::hypot(length, width); }
  /// Whether the two boxes share a point (separating-axis test on the four edge normals;
  /// touching boxes overlap).
  bool overlaps(const OrientedBox& other) const;
  /// The shortest distance between the two boxes' outlines, 0 where they overlap.
  double distance(const OrientedBox& other) const;
};

}  // namespace arbiter::geometry
