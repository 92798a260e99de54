// MergeIntoLane = sequence(ApproachGap, IndicateIntention, MergeIntoGap) in dense traffic
// (PAPER.md). MergeIntoGap is a ChangeLane (lane_behaviors.cpp); the first two steps are here.

#include <algorithm>
#include <cmath>

#include "arbiter/behaviors/costs.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "lane_tools.hpp"

namespace arbiter::behaviors {

namespace {

struct LaneObject {
  Id id;
  double s;      ///< centre, arc length on the target lane
  double half;   ///< half length
  double speed;  ///< along the lane
};

/// The target lane for a merge to `side`: the route needs a lane change that way from here, and
/// the neighbour is on the route. nullopt otherwise.
std::optional<LaneletRef> mergeTarget(const Environment& env, geometry::Side side) {
  if (!env.map || !env.route || !env.egoLanelet || isHighway(env, *env.egoLanelet)) return std::nullopt;
  if (neededChangeSide(env) != side) return std::nullopt;
  const auto target = changeTarget(env.map->map(), *env.egoLanelet, side);
  if (!target || !env.route->contains(*target)) return std::nullopt;
  return target;
}

/// The most promising usable gap on the target lane: long enough (MergeParameters::minUsableGap)
/// with its middle within the search window, nearest to the ego first. `prefer` keeps following
/// the gap between the same two objects while it stays usable.
std::optional<MergeGap> findGap(const Environment& env, LaneletRef target, const MergeParameters& p,
                                const MergeGap* prefer) {
  const auto lane = laneAround(env, target, p.searchAhead + 80.0, p.searchBehind + 40.0);
  if (lane.reference.size() < 2) return std::nullopt;
  const double egoS = egoArcLength(env, lane);
  std::vector<LaneObject> on;
  for (const auto& o : env.predicted) {
    const auto state = geometry::stateAt(o, env.time);
    if (!state) continue;
    const auto proj = lane.reference.project(state->pose.position);
    const auto [left, right] = lane.lateralLimitsAt(proj.s);
    if (proj.lateral > left || proj.lateral < right || proj.distance > std::abs(proj.lateral) + 1.0) continue;
    const double along = state->speed * std::cos(geometry::normalizeAngle(state->pose.yaw - lane.reference.headingAt(proj.s)));
    on.push_back({o.id, proj.s, 0.5 * o.length, along});
  }
  std::sort(on.begin(), on.end(), [](const LaneObject& a, const LaneObject& b) { return a.s < b.s; });
  const double laneSpeed = lane.speedLimitAt(egoS);
  std::optional<MergeGap> best;
  double bestDistance = 1e300;
  const auto& gapRule = p.laneChange.gap;
  const double egoLength = env.vehicle.length();
  auto consider = [&](const LaneObject* rear, const LaneObject* front) {
    const double rearEnd = rear ? rear->s + rear->half : egoS - p.searchBehind - 40.0;
    const double frontEnd = front ? front->s - front->half : egoS + p.searchAhead + 80.0;
    MergeGap g;
    g.length = frontEnd - rearEnd;
    g.speed = front && rear ? 0.5 * (front->speed + rear->speed) : front ? front->speed : rear ? rear->speed : laneSpeed;
    // What the merge needs: the ego's length, the gap ahead, and behind it the larger of the
    // minimum gap and the follower's time headway (judgeGap's rules at the gap's speed).
    const double behind = std::max(gapRule.minGapBehind, gapRule.minTimeGapBehind * std::max(0.0, g.speed));
    const double need = egoLength + gapRule.minGapAhead + behind;
    if (g.length < std::max(p.minUsableGap, need)) return;
    // The merge point: the ego's centre there leaves the needed gaps, the slack split evenly (an
    // open end keeps 2 m of slack on its side).
    const double slack = g.length - need;
    if (rear && front) g.middle = rearEnd + behind + 0.5 * egoLength + 0.5 * slack;
    else if (rear) g.middle = rearEnd + behind + 0.5 * egoLength + 2.0;
    else if (front) g.middle = frontEnd - gapRule.minGapAhead - 0.5 * egoLength - 2.0;
    else g.middle = egoS;
    if (g.middle < egoS - p.searchBehind || g.middle > egoS + p.searchAhead) return;
    g.front = front ? std::optional<Id>(front->id) : std::nullopt;
    g.rear = rear ? std::optional<Id>(rear->id) : std::nullopt;
    g.time = env.time;
    double distance = std::abs(g.middle - egoS);
    if (prefer && prefer->front == g.front && prefer->rear == g.rear) distance = -1.0;  // keep the chosen gap
    if (distance < bestDistance) {
      bestDistance = distance;
      best = g;
    }
  };
  for (std::size_t i = 0; i <= on.size(); ++i) {
    consider(i == 0 ? nullptr : &on[i - 1], i == on.size() ? nullptr : &on[i]);
  }
  if (best) best->middle -= egoS;  // relative to the ego from here on
  return best;
}

bool aligned(const MergeGap& gap, const MergeParameters& p, double factor = 1.0) {
  return std::abs(gap.middle) <= p.alignTolerance * factor;
}

/// The corridor command of both first steps: the ego lane at the speed that brings the ego level
/// with the gap; its cost is that of the lane change it prepares.
geometry::CorridorOptions laneOptions(const Environment& env, const LaneChangeParameters& p) {
  geometry::CorridorOptions options;
  options.maxLength = p.corridorLength;
  options.from = env.ego.pose.position;
  options.behind = p.corridorBehind;
  return options;
}

}  // namespace

// ---------------------------------------------------------------------------------------------

ApproachGap::ApproachGap(std::string name, geometry::Side side, std::shared_ptr<MergeGap> gap,
                         std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)), side_(side), gap_(std::move(gap)) {}

bool ApproachGap::invocation(const Environment& env, Time) {
  const auto target = mergeTarget(env, side_);
  if (!target) return false;
  const auto& p = params().merge;
  // A direct change is ChangeLane's job; the merge is for gaps that must first be reached.
  if (judgeGap(gapsOn(env, laneAround(env, *target)), p.laneChange.gap, env.ego.speed).safe) return false;
  return findGap(env, *target, p, nullptr).has_value();
}

bool ApproachGap::commitment(const Environment& env, Time) {
  const auto target = mergeTarget(env, side_);
  if (!target) return false;
  const auto gap = findGap(env, *target, params().merge, gap_.get());
  return gap && !aligned(*gap, params().merge);
}

Command ApproachGap::command(const Environment& env, Time) {
  const auto target = mergeTarget(env, side_);
  if (!target) return failed("no merge needed to this side");
  const auto& p = params().merge;
  const auto gap = findGap(env, *target, p, active() ? gap_.get() : nullptr);
  if (!gap) return failed("no usable gap on the target lane");
  if (active()) *gap_ = *gap;
  const auto options = laneOptions(env, p.laneChange);
  auto corridor = geometry::followLaneCorridor(env.map->map(), *env.route, *env.egoLanelet, options);
  if (!corridor) return failed("not on a lanelet of the route");
  CorridorRequest request;
  request.corridor = std::move(*corridor);
  // Close the distance to the gap's middle with a proportional speed offset (1/4 of it per
  // second), at most maxSpeedOffset faster or slower than the gap.
  const double offset = std::clamp(0.25 * gap->middle, -p.maxSpeedOffset, p.maxSpeedOffset);
  request.speedCap = std::max(0.0, gap->speed + offset);
  char note[96];
  std::snprintf(note, sizeof note, "gap of %.0f m, %+.0f m ahead, at %.1f m/s", gap->length, gap->middle, gap->speed);
  request.note = note;
  auto command = corridorCommand(env, std::move(request));
  // Its cost is that of the lane change it prepares: the target lane's travel.
  if (auto change = geometry::laneChangeCorridor(env.map->map(), *env.route, *env.egoLanelet, side_,
                                                 p.laneChange.maxLaneChangeDistance, options)) {
    const auto travel = expectedTravel(*change, egoArcLength(env, *change), env.ego.speed, params().travel,
                                       command.corridor ? command.corridor->speedCap.value_or(0.0) : 0.0);
    command.travel = {travel.vHat, travel.length, change->laneChangesNeeded, true};
  }
  return command;
}

// ---------------------------------------------------------------------------------------------

IndicateIntention::IndicateIntention(std::string name, geometry::Side side, std::shared_ptr<MergeGap> gap,
                                     std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)), side_(side), gap_(std::move(gap)) {}

bool IndicateIntention::invocation(const Environment& env, Time) {
  const auto target = mergeTarget(env, side_);
  if (!target) return false;
  const auto gap = findGap(env, *target, params().merge, gap_.get());
  return gap && aligned(*gap, params().merge);
}

void IndicateIntention::onGain(const Environment& env) { gap_->indicateSince = env.time; }

bool IndicateIntention::commitment(const Environment& env, Time) {
  const auto target = mergeTarget(env, side_);
  if (!target) return false;
  const auto gap = findGap(env, *target, params().merge, gap_.get());
  // Signal for indicateTime while the gap stays level (with twice the tolerance: a hysteresis).
  return gap && aligned(*gap, params().merge, 2.0) && env.time - gap_->indicateSince < params().merge.indicateTime;
}

Command IndicateIntention::command(const Environment& env, Time) {
  const auto target = mergeTarget(env, side_);
  if (!target) return failed("no merge needed to this side");
  const auto& p = params().merge;
  const auto gap = findGap(env, *target, p, gap_.get());
  if (!gap) return failed("the gap closed");
  if (active()) {
    const double since = gap_->indicateSince;
    *gap_ = *gap;
    gap_->indicateSince = since;
  }
  const auto options = laneOptions(env, p.laneChange);
  auto corridor = geometry::followLaneCorridor(env.map->map(), *env.route, *env.egoLanelet, options);
  if (!corridor) return failed("not on a lanelet of the route");
  CorridorRequest request;
  request.corridor = std::move(*corridor);
  request.signal = side_ == geometry::Side::Left ? TurnSignal::Left : TurnSignal::Right;
  request.speedCap = std::max(0.0, gap->speed + std::clamp(0.25 * gap->middle, -p.maxSpeedOffset, p.maxSpeedOffset));
  request.note = "indicating the merge";
  auto command = corridorCommand(env, std::move(request));
  if (auto change = geometry::laneChangeCorridor(env.map->map(), *env.route, *env.egoLanelet, side_,
                                                 p.laneChange.maxLaneChangeDistance, options)) {
    const auto travel = expectedTravel(*change, egoArcLength(env, *change), env.ego.speed, params().travel,
                                       command.corridor ? command.corridor->speedCap.value_or(0.0) : 0.0);
    command.travel = {travel.vHat, travel.length, change->laneChangesNeeded, true};
  }
  return command;
}

}  // namespace arbiter::behaviors
