#include "lane_tools.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "arbiter/behaviors/situation.hpp"

namespace arbiter::behaviors::detail {

namespace {

bool attributeIs(const geometry::Lanelet& l, const char* key, const char* value) {
  const auto it = l.attributes.find(key);
  return it != l.attributes.end() && it->second == value;
}

}  // namespace

bool isOnRamp(const geometry::Lanelet& l) { return l.subtype == "accessRamp" || attributeIs(l, "ramp", "on"); }
bool isExitRamp(const geometry::Lanelet& l) { return l.subtype == "exitRamp" || attributeIs(l, "ramp", "off"); }

std::optional<geometry::Corridor> untilLeavingHighway(const Environment& env, const geometry::Corridor& corridor,
                                                      const geometry::CorridorOptions& options) {
  const auto& map = env.map->map();
  double before = 0.0;  // length of the corridor's lanelets before the exit, from the first one's start
  for (std::size_t i = 0; i < corridor.lanelets.size(); ++i) {
    const auto& d = map.directedAt(corridor.lanelets[i]);
    if (i > 0 && (isExitRamp(*d.lanelet) || !isHighway(*d.lanelet))) {
      if (!env.route) return std::nullopt;
      geometry::CorridorOptions cut = options;
      const double offset =
          options.from ? std::max(0.0, map.directedAt(corridor.lanelets.front()).centre.project(*options.from).s -
                                           options.behind)
                       : 0.0;
      cut.maxLength = std::max(1.0, before - offset - 0.01);
      return geometry::followLaneCorridor(map, *env.route, corridor.lanelets.front(), cut);
    }
    before += d.centre.length();
  }
  return std::nullopt;
}

std::optional<LaneletRef> laneletUnderEgo(const Environment& env, const std::vector<LaneletRef>& lane) {
  const auto& locator = env.map->locator();
  const auto& map = env.map->map();
  std::optional<LaneletRef> nearest;
  double best = 5.0;
  for (const auto& ref : lane) {
    if (locator.contains(ref.id, env.ego.pose.position)) return ref;
    const auto* d = map.directed(ref);
    if (d == nullptr) continue;
    const double dist = d->centre.project(env.ego.pose.position).distance;
    if (dist < best) {
      best = dist;
      nearest = ref;
    }
  }
  return nearest;
}

geometry::Corridor laneCorridorAlongRoute(const Environment& env, LaneletRef from,
                                          const geometry::CorridorOptions& options) {
  if (env.route && env.route->contains(from)) {
    if (auto c = geometry::followLaneCorridor(env.map->map(), *env.route, from, options)) return *c;
  }
  return geometry::laneCorridor(env.map->map(), from, options);
}

double rampRemaining(const Environment& env, LaneletRef from) {
  const auto& map = env.map->map();
  double length = -map.directedAt(from).centre.project(env.ego.pose.position).s;
  LaneletRef cur = from;
  for (int guard = 0; guard < 50; ++guard) {
    const auto& d = map.directedAt(cur);
    if (!isOnRamp(*d.lanelet)) break;
    length += d.centre.length();
    const auto next = std::find_if(d.successors.begin(), d.successors.end(), [&](const LaneletRef& s) {
      const auto* n = map.directed(s);
      return n != nullptr && isOnRamp(*n->lanelet);
    });
    if (next == d.successors.end()) break;
    cur = *next;
  }
  return std::max(0.0, length);
}

}  // namespace arbiter::behaviors::detail
