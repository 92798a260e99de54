#include "corridor_planning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <tuple>

#include "arbiter/planners/geometry_adapter.hpp"

namespace arbiter::behaviors::detail {

namespace {

auto tie(const planners::VehicleParameters& v) {
  return std::tie(v.length, v.width, v.coveringCircles, v.maxSpeed, v.maxAcceleration, v.minAcceleration, v.maxJerk,
                  v.maxLateralJerk, v.maxCurvature, v.maxLateralAcceleration, v.maxRelativeHeading);
}

bool isLeaderRole(ObjectRole role) { return role == ObjectRole::Leader || role == ObjectRole::TargetLeader; }

/// The part of a trajectory from `now` on (the first kept sample is the last one not after now).
planners::Trajectory fromNow(const planners::Trajectory& t, double now) {
  planners::Trajectory out;
  std::size_t first = 0;
  while (first + 1 < t.points.size() && t.points[first + 1].time <= now + 1e-9) ++first;
  out.points.assign(t.points.begin() + static_cast<std::ptrdiff_t>(first), t.points.end());
  return out;
}

}  // namespace

double outsideCorridor(const Environment& env, const geometry::Corridor& corridor) {
  if (corridor.reference.size() < 2) return 0.0;
  // The planner's footprint model: equal circles along the ego's axis (planners/types.hpp).
  const auto& v = env.vehicle.limits;
  const int n = std::max(1, v.coveringCircles);
  const double segment = v.length / n;
  const double radius = std::hypot(0.5 * segment, 0.5 * v.width);
  const double c = std::cos(env.ego.pose.yaw), sn = std::sin(env.ego.pose.yaw);
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double offset = -0.5 * v.length + segment * (k + 0.5);
    const Point2 centre = env.ego.pose.position + Point2{c, sn} * offset;
    const auto p = corridor.reference.project(centre);
    const auto [left, right] = corridor.lateralLimitsAt(p.s);
    worst = std::max({worst, p.lateral + radius - left, right - (p.lateral - radius)});
  }
  return worst;
}

void CorridorPlanning::forget() {
  previous_.reset();
  if (planner_) planner_->resetWarmStart();
}

bool CorridorPlanning::reusable(const Environment& env, const Command& command, const std::vector<Id>& leaders,
                                const std::vector<std::string>& stops) const {
  if (replanPeriod_ <= 0.0 || !previous_) return false;
  const Previous& p = *previous_;
  if (env.time - p.time >= replanPeriod_ - 1e-9 || env.time < p.time) return false;
  const auto& c = command.corridor->corridor;
  if (c.lanelets != p.lanelets || c.targetLanelets != p.targetLanelets || leaders != p.leaders || stops != p.stops ||
      command.corridor->speedCap != p.speedCap) {
    return false;
  }
  // The ego must still be on the plan: close to the planned state at this time.
  const auto rest = fromNow(p.trajectory, env.time);
  if (rest.points.size() < 10) return false;
  const auto& q = rest.points.front();
  const double dx = q.position.x() - env.ego.pose.position.x;
  const double dy = q.position.y() - env.ego.pose.position.y;
  return std::hypot(dx, dy) < 0.5 && std::abs(q.speed - env.ego.speed) < 0.5 && std::abs(q.time - env.time) < 0.11;
}

void CorridorPlanning::plan(const Environment& env, Command& command) {
  command.plan = PlanInfo{};
  command.plan.planner = "ipopt corridor";
  command.trajectory.points.clear();
  if (!command.corridor) {
    command.plan.message = "no corridor";
    return;
  }
  const CorridorCommand& cc = *command.corridor;
  std::vector<Id> leaderIds;
  for (const auto& o : cc.objects) {
    if (isLeaderRole(o.role)) leaderIds.push_back(o.id);
  }
  std::vector<std::string> stopIds;
  for (const auto& s : cc.stops) stopIds.push_back(s.stop.id);

  if (reusable(env, command, leaderIds, stopIds)) {
    command.trajectory = fromNow(previous_->trajectory, env.time);
    command.plan.ok = true;
    command.plan.reused = true;
    command.plan.status = "reused";
    return;
  }

  // The planner starts from a state within its own bounds: the vehicle may be outside them (an
  // emergency brake at -9 m/s^2, a curvature beyond the limit while off the path), and a start it
  // cannot satisfy would make every solve infeasible at step 0.
  planners::EgoState start = env.plannerEgo();
  const auto& limits = env.vehicle.limits;
  start.acceleration = std::clamp(start.acceleration, limits.minAcceleration, limits.maxAcceleration);
  start.curvature = std::clamp(start.curvature, -limits.maxCurvature, limits.maxCurvature);
  start.speed = std::clamp(start.speed, 0.0, limits.maxSpeed);
  // The footprint must start inside the corridor (the planner's bounds are hard from the first
  // step on): an ego that is not, is told so at once instead of after a failed solve.
  if (const auto outside = outsideCorridor(env, cc.corridor); outside > 0.2) {
    char why[96];
    std::snprintf(why, sizeof why, "the ego is %.2f m outside its corridor", outside);
    command.plan.message = why;
    command.plan.status = "not planned";
    return;
  }
  planners::CorridorProblem problem = planners::toCorridorProblem(cc.corridor, start);
  if (cc.speedCap) {
    for (double& v : problem.speedObjective) v = std::min(v, std::max(0.0, *cc.speedCap));
  }
  for (const Id id : leaderIds) {
    const auto it = std::find_if(env.predicted.begin(), env.predicted.end(), [&](const auto& o) { return o.id == id; });
    if (it != env.predicted.end()) problem.leaders.push_back(planners::toObjectPrediction(*it, env.time));
  }
  for (const auto& s : cc.stops) problem.stops.push_back(s.stop);

  if (!planner_ || tie(plannerVehicle_) != tie(env.vehicle.limits)) {
    plannerVehicle_ = env.vehicle.limits;
    planner_ = std::make_unique<planners::CorridorPlanner>(plannerVehicle_, options_);
  }
  const planners::PlanResult result = planner_->plan(problem);
  command.plan.status = result.ipoptStatusName.empty() ? planners::toString(result.status) : result.ipoptStatusName;
  command.plan.iterations = result.iterations;
  if (!result.ok() || !result.trajectory) {
    command.plan.message = result.message.empty() ? planners::toString(result.status) : result.message;
    previous_.reset();
    planner_->resetWarmStart();
    return;
  }
  command.plan.ok = true;
  command.trajectory = *result.trajectory;
  previous_ = Previous{command.trajectory, cc.corridor.lanelets, cc.corridor.targetLanelets, leaderIds, stopIds,
                       cc.speedCap, env.time};
}

}  // namespace arbiter::behaviors::detail
