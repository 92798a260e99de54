#include "polyline.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arbiter::planners::detail {

std::vector<double> cumulativeLengths(const Points& points) {
  std::vector<double> lengths(points.size(), 0.0);
  for (std::size_t i = 1; i < points.size(); ++i) {
    lengths[i] = lengths[i - 1] + (points[i] - points[i - 1]).norm();
  }
  return lengths;
}

Eigen::Vector2d pointAt(const Points& points, const std::vector<double>& lengths, double s) {
  if (points.size() == 1) {
    return points.front();
  }
  // Segment containing s; the end segments are extended.
  const auto it = std::upper_bound(lengths.begin(), lengths.end(), s);
  std::size_t i = it == lengths.begin() ? 0 : static_cast<std::size_t>(it - lengths.begin()) - 1;
  i = std::min(i, points.size() - 2);
  const double segment = lengths[i + 1] - lengths[i];
  const double t = segment > 0.0 ? (s - lengths[i]) / segment : 0.0;
  return points[i] + t * (points[i + 1] - points[i]);
}

PolylineProjection project(const Points& points, const std::vector<double>& lengths,
                           const Eigen::Vector2d& p) {
  PolylineProjection best;
  double bestDistance = std::numeric_limits<double>::infinity();
  const std::size_t segments = points.size() - 1;
  for (std::size_t i = 0; i < segments; ++i) {
    const Eigen::Vector2d a = points[i];
    const Eigen::Vector2d d = points[i + 1] - a;
    const double len2 = d.squaredNorm();
    if (len2 <= 0.0) {
      continue;
    }
    double t = (p - a).dot(d) / len2;
    const double tClamped = std::clamp(t, 0.0, 1.0);
    const double distance = (a + tClamped * d - p).norm();
    if (distance < bestDistance) {
      bestDistance = distance;
      // Extend only the first segment backwards and the last one forwards.
      if ((i != 0 || t > 0.0) && (i + 1 != segments || t < 1.0)) {
        t = tClamped;
      }
      const double len = std::sqrt(len2);
      best.s = lengths[i] + t * len;
      best.lateral = (d.x() * (p.y() - a.y()) - d.y() * (p.x() - a.x())) / len;
      best.distance = distance;
    }
  }
  return best;
}

std::optional<double> rayIntersection(const Points& points, const Eigen::Vector2d& origin,
                                      const Eigen::Vector2d& direction) {
  std::optional<double> best;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    const Eigen::Vector2d a = points[i];
    const Eigen::Vector2d e = points[i + 1] - a;
    // Solve origin + t * direction = a + u * e.
    const double det = direction.x() * (-e.y()) - direction.y() * (-e.x());
    if (std::abs(det) < 1e-12) {
      continue;
    }
    const Eigen::Vector2d r = a - origin;
    const double t = (r.x() * (-e.y()) - r.y() * (-e.x())) / det;
    const double u = (direction.x() * r.y() - direction.y() * r.x()) / det;
    if (t >= 0.0 && u >= -1e-9 && u <= 1.0 + 1e-9 && (!best || t < *best)) {
      best = t;
    }
  }
  return best;
}

Points withoutDuplicates(const Points& points) {
  Points out;
  out.reserve(points.size());
  for (const auto& p : points) {
    if (out.empty() || (p - out.back()).norm() > 1e-6) {
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace arbiter::planners::detail
