// ExitFromHighway (FollowHighwayLane, ChangeHighwayLane* and MergeOntoHighway are FollowLane and
// ChangeLane instances in lane_behaviors.cpp).

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "lane_tools.hpp"
#include "traffic_context.hpp"

namespace arbiter::behaviors {

ExitFromHighway::ExitFromHighway(std::string name, std::shared_ptr<const Parameters> params,
                                 std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)) {}

namespace {

/// The route leaves the highway within `distance` along the ego's lane (no lane change needed).
bool exitAhead(const Environment& env, double distance) {
  if (!env.map || !env.route || !env.egoLanelet || !env.route->contains(*env.egoLanelet)) return false;
  if (!isHighway(env, *env.egoLanelet) || laneChangesNeededHere(env) != 0) return false;
  const auto& map = env.map->map();
  for (const auto& lane : detail::routeAhead(env, distance)) {
    if (lane.start <= 0.0) continue;
    const auto& l = *map.directedAt(lane.ref).lanelet;
    if (detail::isExitRamp(l) || !isHighway(l)) return true;
  }
  return false;
}

}  // namespace

bool ExitFromHighway::invocation(const Environment& env, Time) {
  return exitAhead(env, params().highway.exitDistance);
}

bool ExitFromHighway::commitment(const Environment& env, Time) {
  // Until the ego is off the highway (the exit ramp is highway-class too).
  return env.map && env.route && env.egoLanelet && env.route->contains(*env.egoLanelet) &&
         isHighway(env, *env.egoLanelet);
}

Command ExitFromHighway::command(const Environment& env, Time) {
  if (!env.map || !env.route || !env.egoLanelet) return failed("not on a lanelet of the route");
  geometry::CorridorOptions options;
  options.maxLength = params().follow.corridorLength;
  options.from = env.ego.pose.position;
  options.behind = params().follow.corridorBehind;
  auto corridor = geometry::followLaneCorridor(env.map->map(), *env.route, *env.egoLanelet, options);
  if (!corridor) return failed("not on a lanelet of the route");
  CorridorRequest request;
  request.corridor = std::move(*corridor);
  request.signal = TurnSignal::Right;
  request.note = "leaving the highway";
  return corridorCommand(env, std::move(request));
}

}  // namespace arbiter::behaviors
