#pragma once
// Lanelet polygons and ego localization. Each lanelet becomes a polygon (left bound, then the
// right bound backwards) held by CGAL inside geometry/src; a uniform grid over the lanelets'
// bounding boxes is the spatial index. Answers: which lanelets contain a point, whether a
// whole footprint (oriented box) lies inside a lanelet or a sequence of lanelets, and which
// directed lanelet the ego is on given its pose (heading-aligned, route lanelets preferred).
// Areas (parking lots, keep-out zones) are indexed as well.

#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/types.hpp"

namespace arbiter::geometry {

struct LocatorOptions {
  double cellSize = 25.0;  ///< grid cell edge in metres
  bool vehicleLaneletsOnly = false;
};

/// Holds a pointer to the map, which must outlive it.
class LaneletLocator {
 public:
  explicit LaneletLocator(const LaneletMap& map, LocatorOptions options = {});
  ~LaneletLocator();
  LaneletLocator(LaneletLocator&&) noexcept;
  LaneletLocator& operator=(LaneletLocator&&) noexcept;

  /// Lanelets whose polygon contains p (boundary included), in map order.
  std::vector<Id> containing(Point2 p) const;
  bool contains(Id lanelet, Point2 p) const;
  /// The whole box lies inside the lanelet's polygon (corners inside, no edge crossing a bound).
  bool containsFootprint(Id lanelet, const OrientedBox& box) const;
  /// The whole box lies inside the union of the given lanelets (e.g. a lane of consecutive
  /// lanelets): checked on points along the box outline every `spacing` metres plus its corners.
  bool containsFootprint(std::span<const Id> lanelets, const OrientedBox& box,
                         double spacing = 0.2) const;

  /// The directed lanelet under the pose whose direction is closest to the yaw (within
  /// maxHeadingError); lanelets of route win over others. nullopt if none matches.
  std::optional<LaneletRef> locate(const Pose2& pose, const Route* route = nullptr,
                                   double maxHeadingError = 1.0) const;
  /// Every drivable directed lanelet under the pose whose direction is within maxHeadingError
  /// of the yaw, best aligned first (where lanelets overlap, e.g. in intersections).
  std::vector<LaneletRef> candidates(const Pose2& pose, double maxHeadingError = 1.0) const;
  /// Drivable lanelet nearest to p (for points slightly off the map), with its distance.
  std::optional<std::pair<LaneletRef, double>> nearest(Point2 p, double maxDistance = 10.0) const;

  /// Areas (outer rings minus inner rings) containing p, e.g. the parking lot the ego is in.
  std::vector<Id> areasContaining(Point2 p) const;
  /// Nearest area of the subtype ("parking", "keepout"...) within maxDistance of p, with its
  /// distance (0 inside): ParkNearGoal's "parking lot closer than r_max_parking".
  std::optional<std::pair<Id, double>> nearestArea(Point2 p, const std::string& subtype,
                                                   double maxDistance) const;

  /// Polygon validity after removing duplicate points: false if it self-intersects.
  bool isSimple(Id lanelet) const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace arbiter::geometry

namespace arbiter::geometry {

/// CGAL's Polygon_2::is_simple of the ring (closed implicitly): no edge crosses or touches
/// another except consecutive ones at their common vertex. A repeated consecutive vertex makes a
/// ring non-simple, as in CGAL.
bool isSimplePolygon(std::span<const Point2> ring);
/// Whether p lies inside the ring or on its outline, by the exact even-odd rule (valid for any
/// ring, simple or not).
bool polygonContains(std::span<const Point2> ring, Point2 p);
/// Whether a polyline lies inside a simple ring (its outline included): its first point is
/// contained and none of its segments properly crosses an edge of the ring (exact predicates,
/// edges found through a grid). For a ring that is not simple the answer means nothing.
bool polygonContainsPolyline(std::span<const Point2> ring, std::span<const Point2> line);

/// Shortest route from a start position (with heading, if known) to a goal position or goal
/// lanelets: every drivable directed lanelet under the start (heading-aligned if yaw is given)
/// is tried against every one under the goal. No route if either is off the drivable lanelets
/// or none connects them; startFound/goalFound tell which.
struct RouteQuery {
  std::optional<Route> route;
  bool startFound = false;
  bool goalFound = false;
};
RouteQuery planRoute(const RoutingGraph& graph, const LaneletLocator& locator, Point2 from,
                     std::optional<double> yaw, Point2 to);
RouteQuery planRoute(const RoutingGraph& graph, const LaneletLocator& locator, Point2 from,
                     std::optional<double> yaw, std::span<const LaneletRef> goals);

}  // namespace arbiter::geometry
