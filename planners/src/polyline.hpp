#pragma once
// Small polyline helpers shared by the planners (internal header).

#include <optional>
#include <vector>

#include <Eigen/Core>

namespace arbiter::planners::detail {

using Points = std::vector<Eigen::Vector2d>;

/// Cumulative arc length at each vertex (first is 0).
std::vector<double> cumulativeLengths(const Points& points);

/// Point at arc length s; beyond the ends the first/last segment is extended linearly.
Eigen::Vector2d pointAt(const Points& points, const std::vector<double>& lengths, double s);

struct PolylineProjection {
  double s = 0.0;        ///< arc length of the foot point (extended beyond the ends)
  double lateral = 0.0;  ///< signed distance, positive to the left of the direction of travel
  double distance = 0.0; ///< unsigned distance to the polyline (its finite segments)
};

/// Nearest point on the polyline. Before the first and after the last vertex the end segments
/// are extended, so points slightly behind the start still get a meaningful s.
PolylineProjection project(const Points& points, const std::vector<double>& lengths,
                           const Eigen::Vector2d& p);

/// Smallest t >= 0 with origin + t * direction on the polyline, if any.
std::optional<double> rayIntersection(const Points& points, const Eigen::Vector2d& origin,
                                      const Eigen::Vector2d& direction);

/// Removes consecutive duplicate vertices (zero-length segments break headings).
Points withoutDuplicates(const Points& points);

}  // namespace arbiter::planners::detail
