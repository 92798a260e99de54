#pragma once
// Polyline: an ordered list of 2-D points with cumulative arc length, projection of a point
// onto it (arc length and signed lateral offset), interpolation and slicing. Used for lanelet
// bounds, centre lines and the corridor's bounds and reference line.

#include <cstddef>
#include <vector>

#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

class Polyline {
 public:
  Polyline() = default;
  explicit Polyline(std::vector<Point2> points);

  const std::vector<Point2>& points() const { return points_; }
  std::size_t size() const { return points_.size(); }
  bool empty() const { return points_.empty(); }
  const Point2& front() const { return points_.front(); }
  const Point2& back() const { return points_.back(); }
  const Point2& operator[](std::size_t i) const { return points_[i]; }

  /// Cumulative arc length at every vertex (first is 0, last is length()).
  const std::vector<double>& arcLengths() const { return arc_; }
  double length() const { return arc_.empty() ? 0.0 : arc_.back(); }
  BoundingBox bounds() const;

  /// Point at arc length s, clamped to [0, length()].
  Point2 pointAt(double s) const;
  /// Heading (radians) of the segment at arc length s.
  double headingAt(double s) const;

  struct Projection {
    double s = 0.0;         ///< arc length of the closest point
    double lateral = 0.0;   ///< signed offset: > 0 left of the polyline, < 0 right
    double distance = 0.0;  ///< |lateral| unless the closest point is an end point
    Point2 point;           ///< the closest point on the polyline
  };
  /// Closest point of the polyline to p (linear scan; polylines of a map are short).
  Projection project(Point2 p) const;

  Polyline reversed() const;
  /// The part between arc lengths s0 < s1 (clamped), with interpolated end points.
  Polyline slice(double s0, double s1) const;
  /// Appends other, dropping its first point if it repeats our last one.
  void append(const Polyline& other);

 private:
  std::vector<Point2> points_;
  std::vector<double> arc_;
};

/// Removes consecutive points closer than tolerance (real CommonRoad files repeat points, which
/// breaks polygon simplicity and produces zero-length segments).
std::vector<Point2> removeConsecutiveDuplicates(const std::vector<Point2>& points,
                                                double tolerance = 1e-6);

/// Centre line of a lane between two bounds oriented the same way: both bounds are sampled at
/// the same relative arc lengths (the vertices of both) and averaged.
Polyline centreline(const Polyline& left, const Polyline& right);

}  // namespace arbiter::geometry
