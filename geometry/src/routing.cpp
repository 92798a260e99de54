#include "arbiter/geometry/routing.hpp"

#include <algorithm>
#include <deque>
#include <functional>
#include <queue>
#include <set>

namespace arbiter::geometry {

std::optional<int> Route::laneChangesNeeded(LaneletRef ref) const {
  const auto it = index_.find(ref);
  if (it == index_.end()) return std::nullopt;
  return lanelets_[it->second].laneChangesNeeded;
}

std::optional<LaneletRef> Route::next(const LaneletMap& map, LaneletRef ref) const {
  const DirectedLanelet* d = map.directed(ref);
  if (d == nullptr || !contains(ref) || ref == goal()) return std::nullopt;
  std::optional<LaneletRef> best;
  std::pair<int, int> bestKey{std::numeric_limits<int>::max(), 0};
  for (const LaneletRef& s : d->successors) {
    const auto it = index_.find(s);
    if (it == index_.end()) continue;
    const RouteLanelet& r = lanelets_[it->second];
    const std::pair<int, int> key{r.laneChangesNeeded, r.onPath ? 0 : 1};
    if (key < bestKey) {
      bestKey = key;
      best = s;
    }
  }
  return best;
}

RoutingGraph::RoutingGraph(const LaneletMap& map, RoutingCosts costs) : map_(map), costs_(costs) {
  for (const DirectedLanelet& d : map.directedLanelets()) {
    if (!d.lanelet->vehicleAccess || d.lanelet->degenerate) continue;
    index_.emplace(d.ref, nodes_.size());
    nodes_.push_back(d.ref);
  }
  edges_.resize(nodes_.size());
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    const DirectedLanelet& d = map.directedAt(nodes_[i]);
    // Costs measure between lanelet midpoints: half of each lanelet for a successor edge.
    for (const LaneletRef& s : d.successors) {
      if (!routable(s)) continue;
      const double cost = 0.5 * (d.centre.length() + map.directedAt(s).centre.length());
      edges_[i].push_back({s, Maneuver::Follow, cost});
    }
    for (const auto& [neighbour, maneuver] :
         {std::pair{d.leftNeighbour, Maneuver::LaneChangeLeft},
          std::pair{d.rightNeighbour, Maneuver::LaneChangeRight}}) {
      if (neighbour && neighbour->sameDirection && neighbour->laneChangeAllowed &&
          routable(neighbour->lanelet)) {
        edges_[i].push_back({neighbour->lanelet, maneuver, costs_.laneChange});
      }
    }
  }
}

std::span<const RoutingEdge> RoutingGraph::edges(LaneletRef from) const {
  const auto it = index_.find(from);
  if (it == index_.end()) return {};
  return edges_[it->second];
}

std::optional<Route> RoutingGraph::route(LaneletRef from, LaneletRef to) const {
  const LaneletRef goals[] = {to};
  return route(from, goals);
}

std::optional<std::vector<Route::Step>> RoutingGraph::shortestPath(LaneletRef from,
                                                                  std::span<const LaneletRef> goals) const {
  const auto start = index_.find(from);
  if (start == index_.end()) return std::nullopt;
  std::vector<bool> isGoal(nodes_.size(), false);
  bool anyGoal = false;
  for (const LaneletRef& g : goals) {
    const auto it = index_.find(g);
    if (it != index_.end()) {
      isGoal[it->second] = true;
      anyGoal = true;
    }
  }
  if (!anyGoal) return std::nullopt;

  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::vector<double> dist(nodes_.size(), kInf);
  std::vector<std::size_t> prev(nodes_.size(), nodes_.size());
  std::vector<Maneuver> via(nodes_.size(), Maneuver::Follow);
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  dist[start->second] = 0.0;
  queue.emplace(0.0, start->second);
  std::optional<std::size_t> reached;
  while (!queue.empty()) {
    const auto [d, u] = queue.top();
    queue.pop();
    if (d > dist[u]) continue;
    if (isGoal[u]) {
      reached = u;
      break;
    }
    for (const RoutingEdge& e : edges_[u]) {
      const std::size_t v = index_.at(e.to);
      if (d + e.cost < dist[v]) {
        dist[v] = d + e.cost;
        prev[v] = u;
        via[v] = e.maneuver;
        queue.emplace(dist[v], v);
      }
    }
  }
  if (!reached) return std::nullopt;
  std::vector<Route::Step> path;
  for (std::size_t v = *reached; v != nodes_.size(); v = prev[v]) {
    path.push_back({nodes_[v], v == start->second ? Maneuver::Follow : via[v]});
    if (v == start->second) break;
  }
  std::reverse(path.begin(), path.end());
  return path;
}

std::optional<Route> RoutingGraph::route(LaneletRef from, std::span<const LaneletRef> goals) const {
  auto path = shortestPath(from, goals);
  if (!path) return std::nullopt;
  return buildRoute(std::move(*path));
}

std::optional<Route> RoutingGraph::routeThrough(std::span<const LaneletRef> waypoints) const {
  if (waypoints.size() < 2) return std::nullopt;
  std::vector<Route::Step> path;
  for (std::size_t i = 0; i + 1 < waypoints.size(); ++i) {
    const LaneletRef goal[] = {waypoints[i + 1]};
    auto leg = shortestPath(waypoints[i], goal);
    if (!leg) return std::nullopt;
    // The waypoint ending one leg starts the next.
    path.insert(path.end(), leg->begin() + (path.empty() ? 0 : 1), leg->end());
  }
  return buildRoute(std::move(path));
}

Route RoutingGraph::buildRoute(std::vector<Route::Step> path) const {
  Route route;
  route.path_ = std::move(path);
  const auto& steps = route.path_;
  for (std::size_t i = 0; i < steps.size(); ++i) {
    const bool enteredSideways = i > 0 && steps[i].via != Maneuver::Follow;
    const bool leftSideways = i + 1 < steps.size() && steps[i + 1].via != Maneuver::Follow;
    const double share = 1.0 - (enteredSideways ? 0.5 : 0.0) - (leftSideways ? 0.5 : 0.0);
    route.length_ += share * map_.directedAt(steps[i].lanelet).centre.length();
    route.laneChanges_ += enteredSideways ? 1 : 0;
  }

  // Route lanelets: the path and, beside it, every lanelet reachable by allowed lane changes.
  std::set<LaneletRef> members;
  std::set<LaneletRef> onPath;
  std::deque<LaneletRef> todo;
  for (const Route::Step& s : steps) {
    onPath.insert(s.lanelet);
    if (members.insert(s.lanelet).second) todo.push_back(s.lanelet);
  }
  while (!todo.empty()) {
    const LaneletRef ref = todo.front();
    todo.pop_front();
    for (const RoutingEdge& e : edges(ref)) {
      if (e.maneuver != Maneuver::Follow && members.insert(e.to).second) todo.push_back(e.to);
    }
  }
  // Lane changes needed: 0-1 breadth-first search backwards from the goal inside the route
  // (following a successor costs 0, a lane change 1).
  std::map<LaneletRef, std::vector<std::pair<LaneletRef, int>>> incoming;
  for (const LaneletRef& ref : members) {
    for (const RoutingEdge& e : edges(ref)) {
      if (members.count(e.to)) incoming[e.to].emplace_back(ref, e.maneuver == Maneuver::Follow ? 0 : 1);
    }
  }
  std::map<LaneletRef, int> needed;
  std::deque<LaneletRef> queue{steps.back().lanelet};
  needed[steps.back().lanelet] = 0;
  while (!queue.empty()) {
    const LaneletRef v = queue.front();
    queue.pop_front();
    for (const auto& [u, w] : incoming[v]) {
      const int candidate = needed[v] + w;
      const auto it = needed.find(u);
      if (it != needed.end() && it->second <= candidate) continue;
      needed[u] = candidate;
      if (w == 0) queue.push_front(u); else queue.push_back(u);
    }
  }
  // Lanelets from which the goal cannot be reached inside the route are not part of it.
  for (const LaneletRef& ref : members) {
    const auto it = needed.find(ref);
    if (it == needed.end()) continue;
    route.index_.emplace(ref, route.lanelets_.size());
    route.lanelets_.push_back({ref, it->second, onPath.count(ref) > 0});
  }
  return route;
}

}  // namespace arbiter::geometry
