// FollowEgoLane / FollowHighwayLane and the lane changes (ChangeLane*, ChangeHighwayLane*,
// MergeIntoGap*, MergeOntoHighway).

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "corridor_planning.hpp"
#include "lane_tools.hpp"

namespace arbiter::behaviors {

// ---------------------------------------------------------------------------------------------
// FollowLane

namespace {
/// m: a footprint (the planner's circles) this far over the ego lane's bounds counts as
/// straddling two lanes (corridor_planning.cpp refuses starts beyond 0.2 m).
constexpr double kStraddling = 0.1;
}  // namespace

FollowLane::FollowLane(std::string name, RoadMode mode, std::shared_ptr<const Parameters> params,
                       std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)), mode_(mode) {}

bool FollowLane::invocation(const Environment& env, Time) {
  if (!env.map || !env.route || !env.egoLanelet || !env.route->contains(*env.egoLanelet)) return false;
  return isHighway(env, *env.egoLanelet) == (mode_ == RoadMode::Highway);
}

bool FollowLane::commitment(const Environment& env, Time now) { return invocation(env, now); }

Command FollowLane::command(const Environment& env, Time) {
  if (!env.map || !env.route || !env.egoLanelet) return failed("not on a lanelet of the route");
  const auto& p = params().follow;
  geometry::CorridorOptions options;
  options.maxLength = p.corridorLength;
  options.from = env.ego.pose.position;
  options.behind = p.corridorBehind;
  auto corridor = geometry::followLaneCorridor(env.map->map(), *env.route, *env.egoLanelet, options);
  if (!corridor) return failed("not on a lanelet of the route");
  if (mode_ == RoadMode::Highway) {
    // The highway lane ends where the route leaves the highway: ExitFromHighway drives on.
    if (auto cut = detail::untilLeavingHighway(env, *corridor, options)) corridor = std::move(cut);
  }
  CorridorRequest request;
  // Straddling two lanes (a lane change that ended half-way: its behavior failed or lost
  // control), the ego lane's own corridor does not hold the footprint and the planner refuses
  // such a start, so the car would stand there for good. Drive back into the lane instead,
  // through a corridor over both lanes that narrows to the ego lane (a lane change from the
  // neighbour the footprint reaches into).
  if (detail::outsideCorridor(env, *corridor) > kStraddling) {
    if (auto back = backIntoLane(env, options)) {
      request.corridor = std::move(*back);
      request.variant = request.corridor.kind == geometry::Corridor::Kind::LaneChangeLeft
                            ? geometry::Maneuver::LaneChangeLeft
                            : geometry::Maneuver::LaneChangeRight;
      request.note = "back into the lane";
      return corridorCommand(env, std::move(request));
    }
  }
  request.corridor = std::move(*corridor);
  return corridorCommand(env, std::move(request));
}

std::optional<geometry::Corridor> FollowLane::backIntoLane(const Environment& env,
                                                           const geometry::CorridorOptions& options) const {
  const auto& map = env.map->map();
  const auto* lane = map.directed(*env.egoLanelet);
  if (lane == nullptr) return std::nullopt;
  const double lateral = lane->centre.project(env.ego.pose.position).lateral;  // > 0: left of the centre
  const geometry::Side out = lateral > 0.0 ? geometry::Side::Left : geometry::Side::Right;
  const geometry::Side back = lateral > 0.0 ? geometry::Side::Right : geometry::Side::Left;
  const auto neighbour = changeTarget(map, *env.egoLanelet, out);
  if (!neighbour) return std::nullopt;
  // Back within a few seconds, never in less than 20 m.
  const double cut = std::max(20.0, 3.0 * std::max(0.0, env.ego.speed));
  auto corridor = geometry::laneChangeCorridor(map, *env.route, *neighbour, back, cut, options);
  if (!corridor || corridor->targetLanelets.empty() || corridor->targetLanelets.front() != *env.egoLanelet) {
    return std::nullopt;
  }
  if (detail::outsideCorridor(env, *corridor) > kStraddling) return std::nullopt;
  return corridor;
}

// ---------------------------------------------------------------------------------------------
// ChangeLane

namespace {

/// Whether the ego, as the corridor planner covers it (planners/types.hpp: coveringCircles equal
/// circles along its axis, PlannerOptions::footprintMargin added), lies in the lane: only then
/// does the lane's own corridor (FollowEgoLane's) admit it as a start.
bool coveredInLane(const Environment& env, const std::vector<LaneletRef>& lane) {
  if (lane.empty()) return false;
  const auto& v = env.vehicle.limits;
  const double segment = v.length / std::max(1, v.coveringCircles);
  const double radius = std::hypot(0.5 * segment, 0.5 * v.width) + planners::PlannerOptions{}.footprintMargin;
  geometry::OrientedBox box = env.egoFootprint();
  box.width = std::max(box.width, 2.0 * radius);
  std::vector<geometry::Id> ids;
  for (const auto& ref : lane) ids.push_back(ref.id);
  return env.map->locator().containsFootprint(ids, box);
}

}  // namespace

ChangeLane::ChangeLane(std::string name, geometry::Side side, RoadMode mode, Kind kind,
                       std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)), side_(side), mode_(mode), kind_(kind) {}

const LaneChangeParameters& ChangeLane::laneParams() const {
  if (kind_ == Kind::MergeIntoGap) return params().merge.laneChange;
  return mode_ == RoadMode::Highway ? params().highway.laneChange : params().laneChange;
}

bool ChangeLane::roadMatches(const Environment& env) const {
  if (!env.map || !env.route || !env.egoLanelet) return false;
  const bool highway = isHighway(env, *env.egoLanelet);
  if (highway != (mode_ == RoadMode::Highway)) return false;
  const bool onRamp = detail::isOnRamp(env.map->map().laneletAt(env.egoLanelet->id));
  // MergeOntoHighway drives off the on-ramp; the highway lane changes do not start from it.
  if (kind_ == Kind::OntoHighway) return onRamp;
  return !(mode_ == RoadMode::Highway && onRamp);
}

bool ChangeLane::invocation(const Environment& env, Time) {
  if (!roadMatches(env)) return false;
  const auto& p = laneParams();
  if (env.ego.speed < p.minSpeed) return false;
  const auto target = changeTarget(env.map->map(), *env.egoLanelet, side_);
  if (!target || !env.route->contains(*target)) return false;
  const auto lane = laneAround(env, *target);
  return judgeGap(gapsOn(env, lane), p.gap, env.ego.speed).safe;
}

void ChangeLane::onGain(const Environment& env) {
  phase_ = Phase::Changing;
  abortReason_.clear();
  startLane_.clear();
  targetLane_.clear();
  trackedAt_ = -1e300;
  if (!env.map || !env.egoLanelet) return;
  startLane_ = laneAround(env, *env.egoLanelet).lanelets;
  if (const auto target = changeTarget(env.map->map(), *env.egoLanelet, side_)) {
    targetLane_ = laneAround(env, *target).lanelets;
  }
}

void ChangeLane::onLose() {
  phase_ = Phase::Idle;
  startLane_.clear();
  targetLane_.clear();
}

void ChangeLane::track(const Environment& env) {
  if (!active() || env.time == trackedAt_) return;
  trackedAt_ = env.time;
  if (phase_ != Phase::Changing || targetLane_.empty() || !env.map) return;
  // Abort while the ego is still mostly in its start lane and the gap closed.
  if (!centreInLane(env, startLane_) || centreInLane(env, targetLane_)) return;
  const auto lane = laneAround(env, targetLane_.front(), 200.0, 60.0);
  const auto verdict = judgeGap(gapsOn(env, lane), laneParams().gap, env.ego.speed, laneParams().gap.abortFraction);
  if (!verdict.safe) {
    phase_ = Phase::Aborting;
    abortReason_ = verdict.why;
  }
}

bool ChangeLane::commitment(const Environment& env, Time) {
  if (!env.map) return false;
  track(env);
  switch (phase_) {
    case Phase::Changing: return !targetLane_.empty() && !coveredInLane(env, targetLane_);
    case Phase::Aborting: return !startLane_.empty() && !footprintInLane(env, startLane_);
    case Phase::Idle: return false;
  }
  return false;
}

Command ChangeLane::command(const Environment& env, Time) {
  if (!env.map || !env.route || !env.egoLanelet) return failed("not on a lanelet of the route");
  track(env);
  const auto& p = laneParams();
  const auto& map = env.map->map();
  const geometry::Maneuver variant =
      side_ == geometry::Side::Left ? geometry::Maneuver::LaneChangeLeft : geometry::Maneuver::LaneChangeRight;
  const TurnSignal signal = side_ == geometry::Side::Left ? TurnSignal::Left : TurnSignal::Right;
  geometry::CorridorOptions options;
  options.maxLength = p.corridorLength;
  options.from = env.ego.pose.position;
  options.behind = p.corridorBehind;

  if (active() && phase_ == Phase::Aborting) {
    const auto start = detail::laneletUnderEgo(env, startLane_);
    if (!start) return failed("aborting: lost the start lane");
    CorridorRequest request;
    request.corridor = detail::laneCorridorAlongRoute(env, *start, options);
    request.variant = geometry::Maneuver::Follow;
    request.laneChange = true;
    request.note = "aborting: " + abortReason_;
    return corridorCommand(env, std::move(request));
  }
  if (active() && centreInLane(env, targetLane_)) {
    // The centre is across: finish in the target lane. Until the footprint is inside it, the
    // target lane's own corridor does not hold the ego (the planner refuses such a start), so
    // the change's corridor over both lanes is kept.
    const auto target = detail::laneletUnderEgo(env, targetLane_);
    if (!target) return failed("lost the target lane");
    CorridorRequest request;
    std::optional<geometry::Corridor> both;
    if (!coveredInLane(env, targetLane_)) {
      if (const auto start = detail::laneletUnderEgo(env, startLane_)) {
        both = geometry::laneChangeCorridor(map, *env.route, *start, side_, p.maxLaneChangeDistance, options);
      }
    }
    request.corridor = both ? std::move(*both) : detail::laneCorridorAlongRoute(env, *target, options);
    request.variant = variant;
    request.signal = signal;
    request.laneChange = true;
    request.note = "finishing the lane change";
    return corridorCommand(env, std::move(request));
  }
  LaneletRef from = *env.egoLanelet;
  if (active()) {
    if (const auto start = detail::laneletUnderEgo(env, startLane_)) from = *start;
  }
  double cutAfter = p.maxLaneChangeDistance;
  if (kind_ == Kind::OntoHighway) cutAfter = std::max(10.0, detail::rampRemaining(env, from) - 5.0);
  const auto side = side_;
  auto corridor = geometry::laneChangeCorridor(map, *env.route, from, side, cutAfter, options);
  if (!corridor) return failed(side_ == geometry::Side::Left ? "no lane to change to on the left" : "no lane to change to on the right");
  if (!active()) {
    // A change that cannot be done before the ego lane ends is not started (and not planned:
    // the solve would only fail, slowly).
    const double room = corridor->egoLaneEnd - egoArcLength(env, *corridor);
    const double needed = std::max(p.minRoom, std::max(0.0, env.ego.speed) * p.minDuration);
    if (room < needed) {
      char why[96];
      std::snprintf(why, sizeof why, "too late: %.0f m to the end of the ego lane, %.0f m needed", room, needed);
      return failed(why);
    }
  }
  CorridorRequest request;
  request.corridor = std::move(*corridor);
  request.variant = variant;
  request.signal = signal;
  request.laneChange = true;
  // The follower on the target lane is watched (its gap was accepted), not followed.
  if (!request.corridor.targetLanelets.empty()) {
    const auto lane = laneAround(env, request.corridor.targetLanelets.front());
    if (const auto gaps = gapsOn(env, lane); gaps.follower) {
      request.extraObjects.push_back({gaps.follower->object, ObjectRole::TargetFollower});
    }
  }
  return corridorCommand(env, std::move(request));
}

}  // namespace arbiter::behaviors
