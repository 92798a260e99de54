#include <algorithm>

#include "arbiter/geometry/locator.hpp"

namespace arbiter::geometry {

namespace {
std::vector<LaneletRef> drivableAt(const RoutingGraph& graph, const LaneletLocator& locator, Point2 p) {
  std::vector<LaneletRef> refs;
  for (Id id : locator.containing(p)) {
    for (const bool inverted : {false, true}) {
      if (graph.routable({id, inverted})) refs.push_back({id, inverted});
    }
  }
  return refs;
}
}  // namespace

RouteQuery planRoute(const RoutingGraph& graph, const LaneletLocator& locator, Point2 from,
                     std::optional<double> yaw, std::span<const LaneletRef> goals) {
  RouteQuery query;
  std::vector<LaneletRef> starts;
  if (yaw) {
    for (const LaneletRef& ref : locator.candidates({from, *yaw})) {
      if (graph.routable(ref)) starts.push_back(ref);
    }
  } else {
    starts = drivableAt(graph, locator, from);
  }
  query.startFound = !starts.empty();
  query.goalFound = std::any_of(goals.begin(), goals.end(),
                                [&](const LaneletRef& g) { return graph.routable(g); });
  // Overlapping lanelets (intersections) under the start each lead elsewhere: try them all.
  for (const LaneletRef& start : starts) {
    auto route = graph.route(start, goals);
    if (route && (!query.route || route->length() + 1e-9 < query.route->length())) {
      query.route = std::move(route);
    }
  }
  return query;
}

RouteQuery planRoute(const RoutingGraph& graph, const LaneletLocator& locator, Point2 from,
                     std::optional<double> yaw, Point2 to) {
  const std::vector<LaneletRef> goals = drivableAt(graph, locator, to);
  RouteQuery query = planRoute(graph, locator, from, yaw, std::span<const LaneletRef>(goals));
  query.goalFound = !goals.empty();
  return query;
}

}  // namespace arbiter::geometry
