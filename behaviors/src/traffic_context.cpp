#include "traffic_context.hpp"

#include <algorithm>
#include <cmath>

namespace arbiter::behaviors::detail {

std::vector<LaneletAhead> routeAhead(const Environment& env, double lookAhead) {
  std::vector<LaneletAhead> out;
  if (!env.map || !env.egoLanelet) return out;
  const auto& map = env.map->map();
  const auto* here = map.directed(*env.egoLanelet);
  if (here == nullptr) return out;
  double start = -here->centre.project(env.ego.pose.position).s;
  LaneletRef cur = *env.egoLanelet;
  for (std::size_t guard = 0; guard < 1000; ++guard) {
    const auto* d = map.directed(cur);
    if (d == nullptr) break;
    out.push_back({cur, start, d->centre.length()});
    start += d->centre.length();
    if (start >= lookAhead) break;
    std::optional<LaneletRef> next;
    if (env.route && env.route->contains(cur)) {
      next = env.route->next(map, cur);
    } else {
      for (const auto& s : d->successors) {
        const auto* n = map.directed(s);
        if (n != nullptr && n->lanelet->vehicleAccess) {
          next = s;
          break;
        }
      }
    }
    if (!next || std::any_of(out.begin(), out.end(), [&](const LaneletAhead& a) { return a.ref == *next; })) break;
    cur = *next;
  }
  return out;
}

TrafficContext trafficContext(const Environment& env, double lookAhead) {
  TrafficContext context;
  context.lookAhead = lookAhead;
  const auto lanes = routeAhead(env, lookAhead);
  if (lanes.empty()) return context;
  const auto& map = env.map->map();
  context.speedLimit = map.directedAt(lanes.front().ref).lanelet->speedLimit;
  double previousLimit = context.speedLimit;
  for (const auto& lane : lanes) {
    const auto& lanelet = *map.directedAt(lane.ref).lanelet;
    if (lane.start > 0.0 && std::abs(lanelet.speedLimit - previousLimit) > 1e-6) {
      RuleAhead r;
      r.kind = RuleAhead::Kind::SpeedLimit;
      r.s = r.sEnd = lane.start;
      r.lanelet = lane.ref;
      r.element = lanelet.id;
      r.speedLimit = lanelet.speedLimit;
      context.ahead.push_back(r);
    }
    previousLimit = lanelet.speedLimit;
  }
  std::stable_sort(context.ahead.begin(), context.ahead.end(),
                   [](const RuleAhead& a, const RuleAhead& b) { return a.s < b.s; });
  return context;
}

}  // namespace arbiter::behaviors::detail
