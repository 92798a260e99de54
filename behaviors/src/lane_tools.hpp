#pragma once
// Internal lane helpers of the lane, merge, highway and intersection behaviors.

#include <optional>
#include <vector>

#include "arbiter/behaviors/environment.hpp"
#include "arbiter/geometry/corridor.hpp"

namespace arbiter::behaviors::detail {

/// On-ramps (acceleration lanes) and exit ramps: CommonRoad accessRamp / exitRamp, or a
/// Lanelet2 attribute ramp=on / ramp=off (arbiter's town writes these).
bool isOnRamp(const geometry::Lanelet& lanelet);
bool isExitRamp(const geometry::Lanelet& lanelet);

/// The corridor cut before the first lanelet that leaves the highway (an exit ramp or a lanelet
/// that is not highway-class); nullopt when it stays on the highway or leaves at once.
std::optional<geometry::Corridor> untilLeavingHighway(const Environment& env, const geometry::Corridor& corridor,
                                                      const geometry::CorridorOptions& options);

/// The lanelet of `lane` under the ego's centre (else the one whose centre line is nearest,
/// within 5 m); nullopt when the ego is nowhere near the lane.
std::optional<LaneletRef> laneletUnderEgo(const Environment& env, const std::vector<LaneletRef>& lane);

/// The follow-lane corridor from `from` along the route when `from` is on it, else down the lane.
geometry::Corridor laneCorridorAlongRoute(const Environment& env, LaneletRef from,
                                          const geometry::CorridorOptions& options);

/// m from the ego to the end of the on-ramp it drives on (its lane's lanelets that are on-ramps).
double rampRemaining(const Environment& env, LaneletRef from);

}  // namespace arbiter::behaviors::detail
