#include "corridor_planning.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <optional>
#include <tuple>

#include "arbiter/behaviors/situation.hpp"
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

/// The state the executed trajectory meant the ego to be in now, if the ego is close to it
/// (0.5 m, 0.1 rad, 0.5 m/s, 1 m/s^2) and it drives forward. Replanning from it instead of from the
/// measured state keeps the controller's tracking error out of the planner's start: a start
/// with the ego's lagging curvature in a turn made the first step infeasible ("dynamics of d,
/// step 0"), and each new plan inherited the last one's error (Werling et al., ICRA 2010, plan
/// from the previous trajectory while the vehicle tracks it).
std::optional<planners::EgoState> plannedStart(const Environment& env, const planners::EgoState& measured) {
  const auto& pts = env.driving.points;
  if (pts.size() < 2 || env.time < pts.front().time || env.time > pts.back().time) return std::nullopt;
  std::size_t i = 0;
  while (i + 2 < pts.size() && pts[i + 1].time <= env.time) ++i;
  const auto& a = pts[i];
  const auto& b = pts[i + 1];
  const double u = std::clamp((env.time - a.time) / std::max(1e-9, b.time - a.time), 0.0, 1.0);
  planners::EgoState q;
  q.position = a.position + u * (b.position - a.position);
  q.heading = a.heading + u * std::remainder(b.heading - a.heading, 2.0 * std::numbers::pi);
  q.speed = a.speed + u * (b.speed - a.speed);
  q.acceleration = a.acceleration + u * (b.acceleration - a.acceleration);
  q.curvature = a.curvature + u * (b.curvature - a.curvature);
  q.time = env.time;
  if (a.speed < 0.0 || b.speed < 0.0) return std::nullopt;  // a reverse (parking) trajectory
  if ((q.position - measured.position).norm() > 0.5) return std::nullopt;
  if (std::abs(std::remainder(q.heading - measured.heading, 2.0 * std::numbers::pi)) > 0.1) return std::nullopt;
  if (std::abs(q.speed - measured.speed) > 0.5) return std::nullopt;
  // Nor when the vehicle's acceleration is elsewhere: after a one-tick emergency brake the plan
  // said -9 m/s^2 while the brake had built up -2; planning on from -9 braked for seconds.
  if (std::abs(q.acceleration - measured.acceleration) > 1.0) return std::nullopt;
  return q;
}

}  // namespace

double outsideCorridor(const Environment& env, const geometry::Corridor& corridor) {
  return outsideCorridor(env, env.ego.pose, corridor);
}

double outsideCorridor(const Environment& env, const geometry::Pose2& pose, const geometry::Corridor& corridor) {
  if (corridor.reference.size() < 2) return 0.0;
  // The planner's footprint model: equal circles along the ego's axis (planners/types.hpp).
  const auto& v = env.vehicle.limits;
  const int n = std::max(1, v.coveringCircles);
  const double segment = v.length / n;
  const double radius = std::hypot(0.5 * segment, 0.5 * v.width);
  const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
  double worst = 0.0;
  for (int k = 0; k < n; ++k) {
    const double offset = -0.5 * v.length + segment * (k + 0.5);
    const Point2 centre = pose.position + Point2{c, sn} * offset;
    const auto p = corridor.reference.project(centre);
    // A circle behind the corridor's start (the ego just past the start of its lanelet: the
    // corridor begins there) projects onto the start point, and its distance is no lateral
    // offset; the planner's bounds begin at the reference's start, so it is not judged here.
    if (p.s <= 1e-9 && k + 1 < n) continue;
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
  if (c.targetLanelets != p.targetLanelets || leaders != p.leaders || stops != p.stops ||
      command.corridor->speedCap != p.speedCap) {
    return false;
  }
  // The ego must still be on the plan: close to the planned state at this time.
  const auto rest = fromNow(p.trajectory, env.time);
  if (rest.points.size() < 10) return false;
  const auto& q = rest.points.front();
  const double dx = q.position.x() - env.ego.pose.position.x;
  const double dy = q.position.y() - env.ego.pose.position.y;
  if (!(std::hypot(dx, dy) < 0.5 && std::abs(q.speed - env.ego.speed) < 0.5 && std::abs(q.time - env.time) < 0.11)) {
    return false;
  }
  // The corridor moves on with the ego (a lanelet passed drops out, the next comes in): a plan
  // that follows its lane still holds while its footprint circles stay inside today's corridor,
  // sampled every 0.5 s (the planner kept them a margin inside the old one). A lane change's
  // corridor changes its shape with its phase: it is replanned.
  if (c.lanelets != p.lanelets) {
    if (command.corridor->variant != geometry::Maneuver::Follow) return false;
    double next = q.time;
    for (const auto& point : rest.points) {
      if (point.time + 1e-9 < next) continue;
      next = point.time + 0.5;
      const geometry::Pose2 pose{{point.position.x(), point.position.y()}, point.heading};
      if (outsideCorridor(env, pose, c) > 0.0) return false;
    }
  }
  // And while nothing predicted now runs into it (the verifier would reject it).
  return !firstCollision(env, timedPoses(rest, rest.points.back().time - env.time)).has_value();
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
  // The planner's point is the footprint's centre, and its heading the direction that point
  // moves in. In a turn that is not the body's yaw: the centre, wheelbase/2 ahead of the rear
  // axle, moves at the slip angle asin(kappa L / 2) to it (0.2 rad in a junction's turn, which
  // the planner read as a heading error that put the front circle over the bound: no plan).
  start.heading += std::asin(std::clamp(0.5 * start.curvature * env.vehicle.wheelbase, -0.99, 0.99));
  const auto planned = plannedStart(env, start);
  if (planned) start = *planned;
  const auto& limits = env.vehicle.limits;
  start.acceleration = std::clamp(start.acceleration, limits.minAcceleration, limits.maxAcceleration);
  start.curvature = std::clamp(start.curvature, -limits.maxCurvature, limits.maxCurvature);
  start.speed = std::clamp(start.speed, 0.0, limits.maxSpeed);
  // The footprint must start inside the corridor (the planner's bounds are hard from the first
  // step on): a start that is not is told so at once instead of after a failed solve. The start
  // is the planned state when the ego tracks it (the controller closes the rest).
  const geometry::Pose2 startPose{{start.position.x(), start.position.y()}, start.heading};
  if (const auto outside = outsideCorridor(env, startPose, cc.corridor); outside > 0.2) {
    char why[96];
    std::snprintf(why, sizeof why, "the %s is %.2f m outside its corridor", planned ? "planned state" : "ego", outside);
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
