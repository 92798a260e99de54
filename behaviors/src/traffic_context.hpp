#pragma once
// Internal: the traffic rules along the ego's route ahead (Environment::rules), from the map's
// traffic-rule index and the live signal states of the snapshot.

#include <vector>

#include "arbiter/behaviors/environment.hpp"

namespace arbiter::behaviors::detail {

/// The route lanelets ahead of the ego with the arc length (from the ego) where each starts:
/// the ego's lanelet first (starting at minus the ego's position on it).
struct LaneletAhead {
  LaneletRef ref;
  double start = 0.0;  ///< m from the ego to the lanelet's start (<= 0 for the ego's lanelet)
  double length = 0.0;
};
std::vector<LaneletAhead> routeAhead(const Environment& env, double lookAhead);

TrafficContext trafficContext(const Environment& env, double lookAhead);

}  // namespace arbiter::behaviors::detail
