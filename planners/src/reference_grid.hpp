#pragma once
// The corridor resampled on a uniform arc-length grid of the reference line (internal).
// Every channel (bounds, curvature, speed objective) is interpolated by a C1 cubic Hermite
// (Catmull-Rom) spline, so the NLP sees smooth functions of s with exact first and second
// derivatives; piecewise-linear lookups would give the solver kinks and a zero Hessian.

#include <string>
#include <vector>

#include <Eigen/Core>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::planners::detail {

struct SplineValue {
  double f = 0.0;
  double df = 0.0;   ///< d/ds
  double ddf = 0.0;  ///< d^2/ds^2
};

/// Uniform-grid Catmull-Rom spline; constant beyond the ends (zero derivatives there).
class GridSpline {
 public:
  GridSpline() = default;
  GridSpline(double spacing, std::vector<double> values);
  SplineValue operator()(double s) const;
  double value(double s) const { return (*this)(s).f; }
  const std::vector<double>& values() const { return values_; }

 private:
  double h_ = 1.0;
  std::vector<double> values_;
};

struct FrenetState {
  double s = 0.0;
  double v = 0.0;      ///< ds/dt
  double a = 0.0;      ///< d^2s/dt^2
  double d = 0.0;      ///< lateral offset, left positive
  double dd = 0.0;     ///< dd/dt
  double ddd = 0.0;    ///< d^2d/dt^2
  double theta = 0.0;  ///< dd/ds (slope of the offset, ~ relative heading)
};

class ReferenceGrid {
 public:
  /// Throws std::invalid_argument with a message when the corridor is malformed.
  ReferenceGrid(const CorridorProblem& problem, const PlannerOptions& options);

  double length() const { return length_; }
  double spacing() const { return h_; }
  std::size_t size() const { return xs_.size(); }

  Eigen::Vector2d position(double s) const;
  double heading(double s) const;
  const GridSpline& curvature() const { return curvature_; }
  const GridSpline& left() const { return left_; }    ///< offset of the left bound (> right)
  const GridSpline& right() const { return right_; }  ///< offset of the right bound
  const GridSpline& speedObjective() const { return speed_; }

  /// Caps the speed objective so that it reaches zero at sStop with the given deceleration:
  /// without it, a stop bound is approached ever more slowly ("just in time" in every plan)
  /// and never reached in closed loop.
  void capSpeedBefore(double sStop, double deceleration);

  /// Arc length along the reference of a Cartesian point (extended beyond the ends).
  double arcLength(const Eigen::Vector2d& p) const;
  FrenetState toFrenet(const EgoState& ego) const;
  Eigen::Vector2d toCartesian(double s, double d) const;

 private:
  double h_ = 1.0;
  double length_ = 0.0;
  std::vector<Eigen::Vector2d> reference_;
  std::vector<double> referenceLengths_;
  std::vector<double> xs_, ys_, headings_;
  GridSpline xSpline_, ySpline_, curvature_, left_, right_, speed_;
};

}  // namespace arbiter::planners::detail
