// SafeStop, the last resort: a comfortable stop in the lane, at most 4 m/s^2, then standstill.

#include <algorithm>
#include <cmath>

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/planners/stop_profiles.hpp"

namespace arbiter::behaviors {

SafeStop::SafeStop(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory), arbitration::Contracts::lastResort()) {}

bool SafeStop::invocation(const Environment&, Time) { return true; }

bool SafeStop::commitment(const Environment&, Time) { return false; }

Command SafeStop::command(const Environment& env, Time) {
  Command c;
  c.kind = CommandKind::Trajectory;
  c.turnSignal = TurnSignal::Hazard;
  c.plan.planner = "safe stop profile";
  auto profile = params().safeStop.profile;
  profile.deceleration = std::min(profile.deceleration, params().safeStop.maxDeceleration);
  const planners::EgoState ego = env.plannerEgo();
  // Whatever goes wrong with the map, the stop still comes: along the lane if it can be found,
  // else straight ahead (the stop profiles never fail on a degenerate path).
  std::vector<Eigen::Vector2d> path;
  try {
    path = egoLanePath(env);
  } catch (...) {
    path.clear();
  }
  try {
    c.trajectory = planners::safeStop(ego, path, profile);
  } catch (...) {
    c.trajectory = planners::safeStop(ego, {}, profile);
  }
  c.plan.ok = !c.trajectory.points.empty();
  c.plan.status = "stop";
  c.note = std::abs(env.ego.speed) < 0.05 ? "holding the standstill" : "stopping in the lane";
  return c;
}

}  // namespace arbiter::behaviors
