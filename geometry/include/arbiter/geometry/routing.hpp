#pragma once
// Routing over the lanelet map for a car: a graph whose nodes are the drivable directions of
// lanelets and whose edges are successors and allowed lane changes, with costs by length and a
// penalty per lane change; shortest routes between lanelets; and, for each lanelet of a route,
// the number of lane changes still needed to follow it (what the paper's UrbanDriving cost
// reads as n_LCNeeded).

#include <cstddef>
#include <limits>
#include <map>
#include <optional>
#include <span>
#include <vector>

#include "arbiter/geometry/map.hpp"

namespace arbiter::geometry {

enum class Maneuver { Follow, LaneChangeLeft, LaneChangeRight };

struct RoutingCosts {
  /// Cost of one lane change, in metres of driving (Lanelet2's routing uses a fixed penalty too).
  double laneChange = 30.0;
};

struct RoutingEdge {
  LaneletRef to;
  Maneuver maneuver = Maneuver::Follow;
  double cost = 0.0;
};

/// One lanelet of a route.
struct RouteLanelet {
  LaneletRef lanelet;
  int laneChangesNeeded = 0;      ///< to reach the goal from here within the route
  bool onPath = false;            ///< part of the shortest path itself
};

/// The shortest path and the lanelets beside it from which the goal can still be reached.
class Route {
 public:
  struct Step {
    LaneletRef lanelet;
    Maneuver via = Maneuver::Follow;  ///< how this lanelet was entered from the previous one
  };

  const std::vector<Step>& path() const { return path_; }
  /// Sum of centre-line lengths of the lanelets driven along (a lane change does not drive the
  /// lanelet it leaves to its end, so that lanelet counts half).
  double length() const { return length_; }
  int laneChanges() const { return laneChanges_; }
  LaneletRef start() const { return path_.front().lanelet; }
  LaneletRef goal() const { return path_.back().lanelet; }

  const std::vector<RouteLanelet>& lanelets() const { return lanelets_; }
  bool contains(LaneletRef ref) const { return index_.count(ref) > 0; }
  /// Lane changes still needed from this lanelet; nullopt if it is not on the route.
  std::optional<int> laneChangesNeeded(LaneletRef ref) const;
  /// The successor of ref that stays on the route with the fewest lane changes needed.
  std::optional<LaneletRef> next(const LaneletMap& map, LaneletRef ref) const;

 private:
  friend class RoutingGraph;
  std::vector<Step> path_;
  double length_ = 0.0;
  int laneChanges_ = 0;
  std::vector<RouteLanelet> lanelets_;
  std::map<LaneletRef, std::size_t> index_;
};

/// Holds a reference to the map, which must outlive it.
class RoutingGraph {
 public:
  explicit RoutingGraph(const LaneletMap& map, RoutingCosts costs = {});

  const LaneletMap& map() const { return map_; }
  /// Outgoing edges of a drivable directed lanelet (empty for lanelets cars may not use).
  std::span<const RoutingEdge> edges(LaneletRef from) const;
  bool routable(LaneletRef ref) const { return index_.count(ref) > 0; }

  /// Shortest route (Dijkstra); nullopt if the goal cannot be reached.
  std::optional<Route> route(LaneletRef from, LaneletRef to) const;
  /// Shortest route to the cheapest of several goal lanelets (e.g. a CommonRoad goal region).
  std::optional<Route> route(LaneletRef from, std::span<const LaneletRef> goals) const;
  /// The route through the waypoints in order, each leg the shortest path from one waypoint to
  /// the next (a loop from a parking lot back to it, a tour of given turns); nullopt if a leg
  /// has no path or fewer than two waypoints are given.
  std::optional<Route> routeThrough(std::span<const LaneletRef> waypoints) const;

 private:
  std::optional<std::vector<Route::Step>> shortestPath(LaneletRef from, std::span<const LaneletRef> goals) const;
  Route buildRoute(std::vector<Route::Step> path) const;

  const LaneletMap& map_;
  RoutingCosts costs_;
  std::map<LaneletRef, std::size_t> index_;
  std::vector<LaneletRef> nodes_;
  std::vector<std::vector<RoutingEdge>> edges_;
};

}  // namespace arbiter::geometry
