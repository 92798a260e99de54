#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arbiter/behaviors/costs.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "corridor_planning.hpp"
#include "parking_planning.hpp"
#include "traffic_context.hpp"

namespace arbiter::behaviors {

void SharedMemory::update(const Environment& env, const IntersectionParameters& params) {
  // Forget lines passed or served long ago.
  std::erase_if(servedStops, [&](const ServedStop& s) { return env.time - s.time > 60.0 || env.time < s.time; });
  if (std::abs(env.ego.speed) > params.stoppedSpeed) return;
  for (const auto& rule : env.rules.ahead) {
    if (rule.kind != RuleAhead::Kind::StopLine || !rule.mustStop) continue;
    const double front = rule.s - 0.5 * env.vehicle.length();  // distance of the ego's front to the line
    if (front > -1.0 && front < 4.0 && !served(rule.element)) servedStops.push_back({rule.element, env.time});
  }
}

bool SharedMemory::served(Id line) const {
  return std::any_of(servedStops.begin(), servedStops.end(), [&](const ServedStop& s) { return s.line == line; });
}

DrivingBehavior::DrivingBehavior(std::string name, std::shared_ptr<const Parameters> params,
                                 std::shared_ptr<SharedMemory> memory, arbitration::Contracts contracts)
    : DrivingBehaviorBase(std::move(name), contracts),
      params_(params ? std::move(params) : std::make_shared<const Parameters>()),
      memory_(memory ? std::move(memory) : std::make_shared<SharedMemory>()),
      planning_(std::make_unique<detail::CorridorPlanning>(params_->planner, params_->replanPeriod)) {}

DrivingBehavior::~DrivingBehavior() = default;

void DrivingBehavior::gainControl(const Environment& env, Time) {
  active_ = true;
  onGain(env);
}

void DrivingBehavior::loseControl(const Environment&, Time) {
  active_ = false;
  planning_->forget();
  onLose();
}

Command DrivingBehavior::failed(std::string why) {
  Command c;
  c.plan.ok = false;
  c.plan.message = std::move(why);
  c.note = c.plan.message;
  return c;
}

namespace {

/// A virtual stop across the corridor at arc length s of its reference (the ego's front stays
/// behind it).
VirtualStop stopAt(const geometry::Corridor& corridor, double s, std::string id, std::string reason) {
  VirtualStop v;
  const auto p = corridor.reference.pointAt(s);
  v.stop.id = std::move(id);
  v.stop.position = {p.x, p.y};
  v.stop.heading = corridor.reference.headingAt(s);
  v.s = s;
  v.reason = std::move(reason);
  return v;
}

bool mustStopForSignal(const RuleAhead& rule, const Environment& env, const IntersectionParameters&) {
  switch (rule.color) {
    case SignalColor::Red:
    case SignalColor::RedAmber:
    case SignalColor::Unknown: return true;  // no state known: as red (docs/behaviors.md)
    case SignalColor::Amber: {
      // Stop at amber when a comfortable stop (3 m/s^2) is still possible (StVO §37).
      const double front = rule.s - 0.5 * env.vehicle.length();
      return front > env.ego.speed * env.ego.speed / (2.0 * 3.0);
    }
    case SignalColor::Green:
    case SignalColor::Off: return false;
  }
  return true;
}

}  // namespace

Command DrivingBehavior::corridorCommand(const Environment& env, CorridorRequest request) {
  Command command;
  command.kind = CommandKind::Corridor;
  command.turnSignal = request.signal;
  command.note = std::move(request.note);
  CorridorCommand cc;
  cc.variant = request.variant;
  cc.speedCap = request.speedCap;
  cc.corridor = std::move(request.corridor);
  const auto& corridor = cc.corridor;
  const double egoS = egoArcLength(env, corridor);

  // Objects that enter the corridor ahead: leaders (on the target lane for a lane change).
  cc.objects = objectsInCorridor(env, corridor, request.laneChange ? ObjectRole::TargetLeader : ObjectRole::Leader,
                                 params().planner.steps * params().planner.stepTime, params().maxLeaders);
  for (auto& extra : request.extraObjects) {
    const auto same = std::find_if(cc.objects.begin(), cc.objects.end(), [&](const auto& o) { return o.id == extra.id; });
    if (same == cc.objects.end()) cc.objects.push_back(extra);
    else same->role = extra.role;
  }

  // Stops for signals and stop lines on the corridor's lanelets.
  memory().update(env, params().intersection);
  auto onCorridor = [&](const RuleAhead& r) {
    return std::find(corridor.lanelets.begin(), corridor.lanelets.end(), r.lanelet) != corridor.lanelets.end() ||
           std::find(corridor.targetLanelets.begin(), corridor.targetLanelets.end(), r.lanelet) !=
               corridor.targetLanelets.end();
  };
  const double margin = params().intersection.stopLineMargin;
  for (const auto& rule : env.rules.ahead) {
    if (!onCorridor(rule) || rule.s - 0.5 * env.vehicle.length() < -0.5) continue;  // passed
    const double s = egoS + rule.s - margin;
    if (s > corridor.length()) continue;
    if (rule.kind == RuleAhead::Kind::TrafficLight && mustStopForSignal(rule, env, params().intersection)) {
      cc.stops.push_back(stopAt(corridor, s, "light " + std::to_string(rule.element),
                                std::string(toString(rule.color)) + " light " + std::to_string(rule.element)));
    } else if (rule.kind == RuleAhead::Kind::StopLine && rule.mustStop && !memory().served(rule.element)) {
      cc.stops.push_back(stopAt(corridor, s, "stop " + std::to_string(rule.element),
                                "stop line " + std::to_string(rule.element)));
    }
  }
  for (auto& extra : request.extraStops) cc.stops.push_back(std::move(extra));
  std::sort(cc.stops.begin(), cc.stops.end(), [](const VirtualStop& a, const VirtualStop& b) { return a.s < b.s; });

  // The travel estimate: v_hat up to the corridor's end (or the first stop, which ends it for
  // this tick's purposes as well).
  const TravelProfile travel =
      expectedTravel(corridor, egoS, env.ego.speed, params().travel, request.speedCap.value_or(0.0));
  command.travel.vHat = travel.vHat;
  command.travel.corridorLength = travel.length;
  command.travel.laneChangesNeeded = corridor.laneChangesNeeded;
  command.travel.laneChange = request.laneChange;

  command.corridor = std::move(cc);
  planning_->plan(env, command);
  return command;
}

std::vector<Eigen::Vector2d> egoLanePath(const Environment& env, double length) {
  std::vector<Eigen::Vector2d> path;
  const auto& p = env.ego.pose;
  if (env.map && env.egoLanelet && env.map->map().directed(*env.egoLanelet) != nullptr) {
    const auto lane = laneAround(env, *env.egoLanelet, length, 5.0);
    for (const auto& q : lane.reference.points()) path.emplace_back(q.x, q.y);
  }
  if (path.size() < 2) {
    path = {Eigen::Vector2d(p.position.x, p.position.y),
            Eigen::Vector2d(p.position.x + length * std::cos(p.yaw), p.position.y + length * std::sin(p.yaw))};
  }
  return path;
}

}  // namespace arbiter::behaviors
