#include "arbiter/behaviors/emergency.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "arbiter/behaviors/damage.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/planners/evasive.hpp"
#include "arbiter/planners/geometry_adapter.hpp"
#include "arbiter/planners/stop_profiles.hpp"

namespace arbiter::behaviors {

planners::Trajectory drivenTrajectory(const Environment& env, double horizon) {
  if (env.driving.points.size() >= 2 && std::abs(env.driving.points.front().time - env.time) < 0.5 &&
      env.driving.points.back().time > env.time) {
    planners::Trajectory rest;
    for (const auto& q : env.driving.points) {
      if (q.time >= env.time - 0.05) rest.points.push_back(q);
    }
    if (rest.points.size() >= 2) return rest;
  }
  return coastingTrajectory(env, horizon);
}

planners::Trajectory coastingTrajectory(const Environment& env, double horizon) {
  // Constant speed along the lane (the stop profiles' lane following with no deceleration).
  planners::StopProfileOptions coast;
  coast.deceleration = 1e-9;
  coast.jerk = 1e9;
  coast.minDuration = horizon;
  coast.maxDuration = horizon;
  return planners::safeStop(env.plannerEgo(), egoLanePath(env), coast);
}

planners::Trajectory nominalStop(const Environment& env) {
  planners::VehicleParameters nominal = env.vehicle.limits;
  nominal.emergencyDeceleration = -nominal.minAcceleration;
  nominal.emergencyJerk = nominal.maxJerk;
  return planners::emergencyStop(env.plannerEgo(), egoLanePath(env), nominal);
}

Threat emergencyThreat(const Environment& env, const Parameters& params, ThreatBasis basis) {
  Threat threat;
  if (!env.map || env.predicted.empty()) return threat;
  const auto& p = params.emergency;
  const auto judged = basis == ThreatBasis::Driven ? drivenTrajectory(env, p.ttcThreshold) : coastingTrajectory(env, p.ttcThreshold);
  const auto driven = firstCollision(env, timedPoses(judged, p.ttcThreshold));
  if (!driven) return threat;
  threat.predicted = true;
  threat.object = driven->object;
  threat.timeToCollision = driven->time - env.time;
  const auto stop = firstCollision(env, timedPoses(nominalStop(env), p.horizon));
  const auto* object = env.object(driven->object);
  char why[128];
  std::snprintf(why, sizeof why, "collision with %s %lld in %.1f s; %s", object ? std::string(toString(object->type)).c_str() : "object",
                static_cast<long long>(driven->object), threat.timeToCollision,
                stop ? "a nominal stop hits it too" : "a nominal stop avoids it");
  threat.why = why;
  threat.needed = stop.has_value();
  return threat;
}

// ---------------------------------------------------------------------------------------------

EmergencyStop::EmergencyStop(std::string name, std::shared_ptr<const Parameters> params,
                             std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)) {}

bool EmergencyStop::invocation(const Environment& env, Time) { return emergencyThreat(env, params()).needed; }

bool EmergencyStop::commitment(const Environment& env, Time) {
  // Until a nominal stop can take over (the threat is gone or can be braked for normally).
  return emergencyThreat(env, params(), ThreatBasis::Coasting).predicted;
}

Command EmergencyStop::command(const Environment& env, Time) {
  Command c;
  c.kind = CommandKind::Trajectory;
  c.turnSignal = TurnSignal::Hazard;
  c.plan.planner = "emergency stop profile";
  c.plan.status = "stop";
  c.trajectory = planners::emergencyStop(env.plannerEgo(), egoLanePath(env), env.vehicle.limits);
  c.plan.ok = !c.trajectory.points.empty();
  DamageEstimate damage = expectedDamage(env, c.trajectory, params().harm, {.horizon = params().emergency.horizon});
  damage.candidate = "full stop";
  memory().damage[name()] = {env.time, damage};
  c.damage = std::move(damage);
  c.note = emergencyThreat(env, params()).why;
  return c;
}

// ---------------------------------------------------------------------------------------------

EvadeObject::EvadeObject(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)) {}

bool EvadeObject::invocation(const Environment& env, Time) { return emergencyThreat(env, params()).needed; }

bool EvadeObject::commitment(const Environment& env, Time) {
  // Unlike the stop, the evasion holds only while a nominal stop would not avoid the collision:
  // held for as long as a collision is predicted, it re-chose weaker swerves each tick as the
  // pedestrian walked on and hit it in evade-pedestrian (test/simulation/scenario_test.cpp).
  if (emergencyThreat(env, params(), ThreatBasis::Coasting).needed) return true;
  // The threat is gone: stay until the lateral move has ended and the ego heads along its lane.
  if (maneuverEnd_ && env.time < *maneuverEnd_) return true;
  const auto path = egoLanePath(env, 30.0);
  if (path.size() >= 2) {
    const Eigen::Vector2d d = path[1] - path[0];
    const double lane = std::atan2(d.y(), d.x());
    return std::abs(geometry::normalizeAngle(env.ego.pose.yaw - lane)) > params().emergency.stableHeading;
  }
  return false;
}

Command EvadeObject::command(const Environment& env, Time) {
  const auto& p = params().emergency;
  std::vector<planners::ObjectPrediction> objects;
  objects.reserve(env.predicted.size());
  for (const auto& o : env.predicted) objects.push_back(planners::toObjectPrediction(o, env.time));
  planners::EvasiveOptions options = p.evasive;
  // While evading, holding the current offset is a candidate too (so that the maneuver does not
  // swing back and forth once the way is clear).
  if (active() && std::find(options.offsets.begin(), options.offsets.end(), 0.0) == options.offsets.end()) {
    options.offsets.insert(options.offsets.begin(), 0.0);
  }
  const auto candidates = planners::evasiveCandidates(env.plannerEgo(), egoLanePath(env), objects, env.vehicle.limits, options);
  std::optional<std::size_t> best;
  DamageEstimate bestDamage;
  for (std::size_t i = 0; i < candidates.size(); ++i) {
    const auto& candidate = candidates[i];
    if (!candidate.withinLimits || candidate.trajectory.points.empty()) continue;
    DamageEstimate d = expectedDamage(env, candidate.trajectory, params().harm, {.horizon = p.horizon});
    // Lower damage wins; on a tie the smaller offset, then the shorter move (candidates come in
    // that order within each offset, and offsets are tried by size below).
    const auto better = [&] {
      if (!best) return true;
      if (d.total < bestDamage.total - 1e-12) return true;
      if (d.total > bestDamage.total + 1e-12) return false;
      const auto& b = candidates[*best];
      if (std::abs(candidate.lateralOffset) != std::abs(b.lateralOffset)) {
        return std::abs(candidate.lateralOffset) < std::abs(b.lateralOffset);
      }
      return candidate.duration < b.duration;
    }();
    if (better) {
      best = i;
      bestDamage = std::move(d);
    }
  }
  if (!best) return failed("no evasive candidate within the limits");
  const auto& chosen = candidates[*best];
  char label[96];
  std::snprintf(label, sizeof label, "%s %.1f m in %.1f s%s", chosen.lateralOffset >= 0.0 ? "left" : "right",
                std::abs(chosen.lateralOffset), chosen.duration,
                chosen.deceleration > 0.0 ? (", braking " + std::to_string(static_cast<int>(chosen.deceleration)) + " m/s^2").c_str() : "");
  bestDamage.candidate = label;
  Command c;
  c.kind = CommandKind::Trajectory;
  c.turnSignal = chosen.lateralOffset >= 0.0 ? TurnSignal::Left : TurnSignal::Right;
  c.plan.planner = "evasive candidates";
  c.plan.status = label;
  c.plan.iterations = static_cast<int>(candidates.size());
  c.trajectory = chosen.trajectory;
  c.plan.ok = true;
  memory().damage[name()] = {env.time, bestDamage};
  c.damage = std::move(bestDamage);
  c.note = emergencyThreat(env, params()).why;
  if (active() && !maneuverEnd_) maneuverEnd_ = env.time + chosen.duration;  // the move begun
  return c;
}

arbitration::CostEstimator<Environment, Command> expectedDamageEstimator() {
  return [](const Environment&, const Command& c, arbitration::Time) {
    return c.damage ? c.damage->total : std::numeric_limits<double>::quiet_NaN();
  };
}

}  // namespace arbiter::behaviors
