#include "arbiter/behaviors/verifier.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/geometry/collision.hpp"

namespace arbiter::behaviors {

namespace {

template <typename... Args>
Verdict rejectf(const char* fmt, Args... args) {
  char buffer[128];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return Verdict::reject(buffer);
}

bool finite(const planners::TrajectoryPoint& p) {
  return std::isfinite(p.time) && std::isfinite(p.position.x()) && std::isfinite(p.position.y()) &&
         std::isfinite(p.heading) && std::isfinite(p.speed) && std::isfinite(p.acceleration) && std::isfinite(p.curvature);
}

Point2 at(const planners::TrajectoryPoint& p) { return {p.position.x(), p.position.y()}; }

/// Indices of trajectory samples every `period` seconds, the last one included.
std::vector<std::size_t> sampled(const planners::Trajectory& t, double period) {
  std::vector<std::size_t> out;
  double next = t.points.front().time;
  for (std::size_t i = 0; i < t.points.size(); ++i) {
    if (t.points[i].time + 1e-9 >= next || i + 1 == t.points.size()) {
      out.push_back(i);
      next = t.points[i].time + period;
    }
  }
  return out;
}

}  // namespace

Verdict checkTrajectory(const Environment& env, const Command& command, const VerifierParameters&) {
  if (!command.hasTrajectory()) {
    return Verdict::reject("no trajectory: " + (command.plan.message.empty() ? std::string("planner failed") : command.plan.message));
  }
  const auto& pts = command.trajectory.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!finite(pts[i])) return rejectf("trajectory sample %zu is not finite", i);
    if (i > 0 && !(pts[i].time > pts[i - 1].time)) return rejectf("trajectory times do not increase at sample %zu", i);
  }
  if (std::abs(pts.front().time - env.time) > 0.15) {
    return rejectf("trajectory starts at t%+.2f s, not now", pts.front().time - env.time);
  }
  const double offset = geometry::distance(at(pts.front()), env.ego.pose.position);
  if (offset > 1.0) return rejectf("trajectory starts %.2f m from the ego", offset);
  return Verdict::accept();
}

Verdict checkKinematics(const Environment& env, const Command& command, const VerifierParameters& p) {
  const auto& v = env.vehicle.limits;
  const bool emergency = command.damage.has_value();
  const double minAccel = (emergency ? -v.emergencyDeceleration : v.minAcceleration) - p.accelerationTolerance;
  const double maxAccel = v.maxAcceleration + p.accelerationTolerance;
  const double maxJerk = (emergency ? v.emergencyJerk : v.maxJerk) + p.jerkTolerance;
  const auto& pts = command.trajectory.points;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    const auto& q = pts[i];
    const double dt = q.time - env.time;
    if (q.acceleration < minAccel || q.acceleration > maxAccel) {
      return rejectf("acceleration %.2f m/s^2 at t+%.1f s outside [%.1f, %.1f]", q.acceleration, dt, minAccel, maxAccel);
    }
    if (std::abs(q.curvature) > v.maxCurvature + p.curvatureTolerance) {
      return rejectf("curvature %.3f 1/m at t+%.1f s above %.3f", q.curvature, dt, v.maxCurvature);
    }
    const double lateral = q.speed * q.speed * std::abs(q.curvature);
    const double lateralLimit = emergency ? p.emergencyLateralAcceleration : v.maxLateralAcceleration;
    if (lateral > lateralLimit + p.lateralAccelerationTolerance) {
      return rejectf("lateral acceleration %.2f m/s^2 at t+%.1f s above %.1f", lateral, dt, lateralLimit);
    }
    // The end of a stop is no commanded jerk: the deceleration ends with the motion.
    if (i > 0 && std::abs(q.speed) > 0.1 && std::abs(pts[i - 1].speed) > 0.1) {
      const double jerk = (q.acceleration - pts[i - 1].acceleration) / (q.time - pts[i - 1].time);
      if (std::abs(jerk) > maxJerk) return rejectf("jerk %.1f m/s^3 at t+%.1f s above %.1f", jerk, dt, maxJerk - p.jerkTolerance);
    }
  }
  return Verdict::accept();
}

Verdict checkCollision(const Environment& env, const Command& command, const VerifierParameters& p) {
  if (command.damage) return Verdict::accept();  // emergency maneuvers are judged by expected damage
  const auto hit = firstCollision(env, timedPoses(command.trajectory, p.collisionHorizon));
  if (!hit) return Verdict::accept();
  const auto* object = env.object(hit->object);
  return rejectf("collision with %s %lld at t+%.1f s", object ? std::string(toString(object->type)).c_str() : "object",
                 static_cast<long long>(hit->object), hit->time - env.time);
}

Verdict checkDrivableArea(const Environment& env, const Command& command, const VerifierParameters& p) {
  if (command.damage) return Verdict::accept();  // emergency maneuvers are charged a road-departure harm
  if (!env.map) return Verdict::reject("no map to check the drivable area against");
  const auto& pts = command.trajectory.points;
  for (const std::size_t i : sampled(command.trajectory, p.drivableSampling)) {
    const auto& q = pts[i];
    const geometry::OrientedBox box{at(q), q.heading, env.vehicle.length(), env.vehicle.width()};
    if (!footprintDrivable(env, box, p.drivableTolerance)) {
      return rejectf("leaves the drivable area at t+%.1f s (%.1f, %.1f)", q.time - env.time, q.position.x(),
                     q.position.y());
    }
  }
  return Verdict::accept();
}

Verdict checkTrafficRules(const Environment& env, const Command& command, const VerifierParameters& p,
                          const SharedMemory* memory) {
  if (!env.map) return Verdict::accept();
  const auto& pts = command.trajectory.points;
  const auto& locator = env.map->locator();
  const auto& map = env.map->map();
  // Speed limit (an excess is tolerated while the trajectory brakes: entering a lower limit, or
  // starting above it).
  for (const std::size_t i : sampled(command.trajectory, 0.5)) {
    const auto& q = pts[i];
    double limit = 0.0;
    for (const Id id : locator.containing(at(q))) {
      const auto* l = map.lanelet(id);
      if (l != nullptr && l->vehicleAccess && l->speedLimit > 0.0) limit = std::max(limit, l->speedLimit);
    }
    if (limit > 0.0 && std::abs(q.speed) > limit + p.speedLimitTolerance && q.acceleration > -0.2) {
      return rejectf("%.1f km/h at t+%.1f s above the limit of %.0f km/h", std::abs(q.speed) * 3.6, q.time - env.time,
                     limit * 3.6);
    }
  }
  // Red lights and stop lines ahead: where does the ego's front cross them?
  std::vector<double> travelled(pts.size(), 0.0);
  for (std::size_t i = 1; i < pts.size(); ++i) travelled[i] = travelled[i - 1] + geometry::distance(at(pts[i]), at(pts[i - 1]));
  const double half = 0.5 * env.vehicle.length();
  for (const auto& rule : env.rules.ahead) {
    const bool light = rule.kind == RuleAhead::Kind::TrafficLight;
    const bool stopLine = rule.kind == RuleAhead::Kind::StopLine && rule.mustStop;
    if (!light && !stopLine) continue;
    const double front = rule.s - half;  // distance of the ego's front to the line now
    if (front < -p.stopLineTolerance) continue;  // already across
    if (light) {
      const bool red = rule.color == SignalColor::Red || rule.color == SignalColor::RedAmber ||
                       rule.color == SignalColor::Unknown ||
                       (rule.color == SignalColor::Amber && front > env.ego.speed * env.ego.speed / 6.0);
      if (!red) continue;
    }
    const auto cross = std::find_if(travelled.begin(), travelled.end(),
                                    [&](double d) { return d > front + p.stopLineTolerance; });
    if (cross == travelled.end()) continue;
    const auto k = static_cast<std::size_t>(cross - travelled.begin());
    // Only lines on the way the trajectory goes: the crossing point lies on the rule's lanelet.
    const auto* d = map.directed(rule.lanelet);
    const Point2 centre = at(pts[k]);
    if (d == nullptr || d->centre.project(centre).distance > 4.0) continue;
    if (light) return rejectf("crosses the %s light %lld at t+%.1f s", std::string(toString(rule.color)).c_str(),
                              static_cast<long long>(rule.element), pts[k].time - env.time);
    // A stop line may be crossed after a full stop: the ego stands at it now, or the trajectory
    // stops before it.
    const bool standing = std::abs(env.ego.speed) <= 0.3 && front < 4.0;
    const bool stopsFirst = std::any_of(pts.begin(), pts.begin() + static_cast<std::ptrdiff_t>(k),
                                        [](const auto& q) { return std::abs(q.speed) <= 0.3; });
    const bool served = memory != nullptr && memory->served(rule.element);
    if (!standing && !stopsFirst && !served) {
      return rejectf("crosses stop line %lld at t+%.1f s without stopping", static_cast<long long>(rule.element),
                     pts[k].time - env.time);
    }
  }
  return Verdict::accept();
}

arbitration::Verifier<Environment, Command> drivingVerifier(VerifierParameters params,
                                                            std::shared_ptr<const SharedMemory> memory) {
  return [params, memory](const Environment& env, const Command& command, arbitration::Time) {
    for (const auto check : {checkTrajectory, checkKinematics, checkCollision, checkDrivableArea}) {
      Verdict v = check(env, command, params);
      if (!v.accepted) return v;
    }
    if (Verdict v = checkTrafficRules(env, command, params, memory.get()); !v.accepted) return v;
    char summary[64];
    const auto& pts = command.trajectory.points;
    std::snprintf(summary, sizeof summary, "verified: %.1f s, %.0f m", pts.back().time - pts.front().time,
                  [&] {
                    double d = 0.0;
                    for (std::size_t i = 1; i < pts.size(); ++i) d += geometry::distance(at(pts[i]), at(pts[i - 1]));
                    return d;
                  }());
    return Verdict::accept(summary);
  };
}

}  // namespace arbiter::behaviors
