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
                     std::optional<double> yaw, Point2 to) {
  RouteQuery query;
  std::vector<LaneletRef> starts;
  if (yaw) {
    if (const auto ref = locator.locate({from, *yaw}); ref && graph.routable(*ref)) starts.push_back(*ref);
  } else {
    starts = drivableAt(graph, locator, from);
  }
  const std::vector<LaneletRef> goals = drivableAt(graph, locator, to);
  query.startFound = !starts.empty();
  query.goalFound = !goals.empty();
  for (const LaneletRef& start : starts) {
    auto route = graph.route(start, goals);
    if (route && (!query.route || route->length() + 1e-9 < query.route->length())) {
      query.route = std::move(route);
    }
  }
  return query;
}

}  // namespace arbiter::geometry
