#pragma once
// A lane centre line to drive along at the ego's lateral offset (internal; stop profiles and
// evasive trajectories). Falls back to a straight line along the ego heading when the polyline
// is unusable: too short, non-finite, far from the ego or pointing against its heading.

#include <cmath>
#include <vector>

#include <Eigen/Core>

#include "arbiter/planners/types.hpp"
#include "polyline.hpp"

namespace arbiter::planners::detail {

class LanePath {
 public:
  LanePath(const EgoState& ego, const std::vector<Eigen::Vector2d>& path) {
    const Eigen::Vector2d dir(std::cos(ego.heading), std::sin(ego.heading));
    points_ = withoutDuplicates(path);
    bool usable = points_.size() >= 2;
    for (const auto& p : points_) usable = usable && p.allFinite();
    if (usable) {
      lengths_ = cumulativeLengths(points_);
      const auto proj = project(points_, lengths_, ego.position);
      s0_ = proj.s;
      offset_ = proj.lateral;
      usable = proj.distance < 5.0 && tangent(s0_).dot(dir) > 0.5;
    }
    if (!usable) {
      points_ = {ego.position, ego.position + dir};
      lengths_ = cumulativeLengths(points_);
      s0_ = 0.0;
      offset_ = 0.0;
    }
  }

  double offset() const { return offset_; }

  Eigen::Vector2d tangent(double s) const {
    // Chord over +-1 m: smooth across the polyline's vertices.
    const Eigen::Vector2d d = pointAt(points_, lengths_, s + 1.0) - pointAt(points_, lengths_, s - 1.0);
    return d.norm() > 1e-9 ? Eigen::Vector2d(d.normalized()) : Eigen::Vector2d(1.0, 0.0);
  }
  /// Position after `travelled` metres along the path, at lateral offset `offset` (left > 0).
  Eigen::Vector2d position(double travelled, double offset) const {
    const double s = s0_ + travelled;
    const Eigen::Vector2d t = tangent(s);
    return pointAt(points_, lengths_, s) + offset * Eigen::Vector2d(-t.y(), t.x());
  }
  Eigen::Vector2d position(double travelled) const { return position(travelled, offset_); }
  double heading(double travelled) const {
    const Eigen::Vector2d t = tangent(s0_ + travelled);
    return std::atan2(t.y(), t.x());
  }

 private:
  std::vector<Eigen::Vector2d> points_;
  std::vector<double> lengths_;
  double s0_ = 0.0;
  double offset_ = 0.0;
};

}  // namespace arbiter::planners::detail
