// ParkNearGoal and LeaveGarage (PAPER.md: "a curvature-continuous trajectory from a
// sampling-based planner, static environment assumed").

#include <algorithm>
#include <cmath>
#include <optional>
#include <numbers>

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "parking_planning.hpp"

namespace arbiter::behaviors {

namespace detail {

bool parkingPoseFree(const Environment& env, double x, double y, double yaw, const ParkingParameters& params) {
  constexpr double kMargin = 0.2;
  const geometry::OrientedBox box{{x, y}, yaw, env.vehicle.length() + 2 * kMargin, env.vehicle.width() + 2 * kMargin};
  const auto& map = env.map->map();
  const auto& locator = env.map->locator();
  // Lanes are free only in the ego's direction of travel: a manoeuvre into a lot beside the road
  // stays on its own carriageway (through the oncoming lanes it swung 9 m across the road and
  // blocked the oncoming traffic, which then blocked it). Off a lane (in a lot) any lane counts.
  std::optional<double> travelHeading;
  if (env.egoLanelet) {
    if (const auto* d = map.directed(*env.egoLanelet); d != nullptr && d->centre.size() >= 2) {
      travelHeading = d->centre.headingAt(d->centre.project(env.ego.pose.position).s);
    }
  }
  const auto laneFree = [&](const geometry::Lanelet& l, Point2 p) {
    if (!l.vehicleAccess) return false;
    if (!travelHeading || !l.oneWay || l.centre.size() < 2) return true;
    const double h = l.centre.headingAt(l.centre.project(p).s);
    return std::abs(geometry::normalizeAngle(h - *travelHeading)) < 0.5 * std::numbers::pi;
  };
  const auto corners = box.corners();
  std::vector<Point2> probes(corners.begin(), corners.end());
  for (std::size_t i = 0; i < 4; ++i) probes.push_back(geometry::lerp(corners[i], corners[(i + 1) % 4], 0.5));
  probes.push_back(box.centre);
  for (const Point2& p : probes) {
    bool free = false;
    for (const Id area : locator.areasContaining(p)) {
      const auto* a = map.area(area);
      if (a == nullptr) continue;
      if (a->subtype == "keepout" || a->subtype == "building") return false;
      if (a->subtype == "parking") free = true;
    }
    if (!free) {
      for (const Id id : locator.containing(p)) {
        const auto* l = map.lanelet(id);
        if (l != nullptr && laneFree(*l, p)) {
          free = true;
          break;
        }
      }
    }
    if (!free) return false;
  }
  for (const auto& o : env.objects) {
    if (std::abs(o.speed) > params.movingSpeed && o.type != ObjectType::Static) continue;  // dynamic: not planned around
    if (box.overlaps(o.footprint())) return false;
  }
  return true;
}

Command ParkingPlanning::command(const Environment& env, const Pose2& goal, const ParkingParameters& params) {
  Command command;
  command.kind = CommandKind::Trajectory;
  command.plan.planner = "ompl reeds-shepp";
  planners::ParkingProblem problem;
  problem.start = env.plannerEgo();
  problem.start.speed = env.ego.speed;  // signed: the path may start in reverse
  problem.goalX = goal.position.x;
  problem.goalY = goal.position.y;
  problem.goalHeading = goal.yaw;
  // 10 % above the minimum: the curvature smoothing and its end correction need a little room.
  problem.turningRadius = 1.1 * env.vehicle.minTurningRadius();
  problem.valid = [&env, &params](double x, double y, double yaw) { return parkingPoseFree(env, x, y, yaw, params); };
  problem.minX = std::min(problem.start.position.x(), goal.position.x) - 25.0;
  problem.maxX = std::max(problem.start.position.x(), goal.position.x) + 25.0;
  problem.minY = std::min(problem.start.position.y(), goal.position.y) - 25.0;
  problem.maxY = std::max(problem.start.position.y(), goal.position.y) + 25.0;
  problem.iterations = params.plannerIterations;
  problem.seed = params.seed;
  problem.failureHook = params.failureHook;
  problem.wheelbase = env.vehicle.wheelbase;
  problem.maxSteeringRate = env.vehicle.maxSteeringRate;
  problem.maxSpeed = params.drivingSpeed;
  problem.acceleration = params.acceleration;

  const bool sameGoal = plan_ && geometry::distance(plan_->goal.position, goal.position) < 0.1 &&
                        std::abs(geometry::normalizeAngle(plan_->goal.yaw - goal.yaw)) < 0.05;
  if (sameGoal) {
    // Continue from the ego's progress: the nearest pose at or after the last one reached.
    std::size_t best = plan_->progress;
    double bestDistance = 1e300;
    for (std::size_t i = plan_->progress; i < plan_->path.size() && i < plan_->progress + 200; ++i) {
      const double d = std::hypot(plan_->path[i].x - env.ego.pose.position.x, plan_->path[i].y - env.ego.pose.position.y);
      if (d < bestDistance) {
        bestDistance = d;
        best = i;
      }
    }
    if (bestDistance < 1.0) {
      plan_->progress = best;
      std::vector<planners::PathPose> rest(plan_->path.begin() + static_cast<std::ptrdiff_t>(best), plan_->path.end());
      const double s0 = rest.front().s;
      for (auto& q : rest) q.s -= s0;
      command.trajectory = planners::parkingTrajectory(rest, problem);
      command.plan.ok = !command.trajectory.points.empty();
      command.plan.status = plan_->method;
      command.plan.iterations = plan_->iterations;
      command.plan.reused = true;
      command.travel.corridorLength = rest.back().s;
      return command;
    }
  }
  const planners::ParkingResult result = planners::planParking(problem);
  command.plan.status = result.method;
  command.plan.iterations = result.plannerIterations;
  if (!result.ok) {
    command.plan.message = result.message;
    plan_.reset();
    return command;
  }
  plan_ = Plan{goal, result.path, result.method, result.plannerIterations, 0};
  command.plan.ok = true;
  command.trajectory = result.trajectory;
  command.travel.corridorLength = result.length;
  return command;
}

}  // namespace detail

std::optional<Pose2> freeParkingPose(const Environment& env, Id areaId) {
  if (!env.map) return std::nullopt;
  const auto* area = env.map->map().area(areaId);
  if (area == nullptr || area->outer.empty()) return std::nullopt;
  // The long axis: the principal axis of the outer ring's vertices.
  geometry::BoundingBox box;
  double mx = 0.0, my = 0.0;
  std::size_t n = 0;
  for (const auto& ring : area->outer) {
    box.extend(ring.bounds());
    for (const auto& p : ring.points()) {
      mx += p.x;
      my += p.y;
      ++n;
    }
  }
  mx /= static_cast<double>(n);
  my /= static_cast<double>(n);
  double sxx = 0.0, sxy = 0.0, syy = 0.0;
  for (const auto& ring : area->outer) {
    for (const auto& p : ring.points()) {
      sxx += (p.x - mx) * (p.x - mx);
      sxy += (p.x - mx) * (p.y - my);
      syy += (p.y - my) * (p.y - my);
    }
  }
  const double axis = 0.5 * std::atan2(2.0 * sxy, sxx - syy);
  const ParkingParameters params;
  std::optional<Pose2> best;
  double bestDistance = 1e300;
  for (double x = box.min.x; x <= box.max.x; x += 0.5) {
    for (double y = box.min.y; y <= box.max.y; y += 0.5) {
      const double d = std::hypot(x - mx, y - my);
      if (d >= bestDistance) continue;
      for (const double yaw : {axis, axis + 3.14159265358979323846}) {
        if (detail::parkingPoseFree(env, x, y, yaw, params)) {
          best = Pose2{{x, y}, geometry::normalizeAngle(yaw)};
          bestDistance = d;
          break;
        }
      }
    }
  }
  return best;
}

Parking::Parking(std::string name, Kind kind, std::shared_ptr<const Parameters> params,
                 std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)),
      kind_(kind),
      planning_(std::make_unique<detail::ParkingPlanning>()) {}

Parking::~Parking() = default;

void Parking::onLose() { planning_->forget(); }

std::optional<Pose2> Parking::goal(const Environment& env) const {
  if (kind_ == Kind::ParkNearGoal) {
    if (!env.parkingGoal) return std::nullopt;
    return env.parkingGoal->pose;
  }
  // LeaveGarage: a pose on the route's first lanelet, aligned with it, a little way in.
  if (!env.route || !env.map) return std::nullopt;
  const auto* d = env.map->map().directed(env.route->start());
  if (d == nullptr || d->centre.size() < 2) return std::nullopt;
  const double s = std::min(0.5 * d->centre.length(), 0.5 * env.vehicle.length() + 4.0);
  return Pose2{d->centre.pointAt(s), d->centre.headingAt(s)};
}

bool Parking::reached(const Environment& env) const {
  const auto g = goal(env);
  if (!g) return false;
  const auto& p = params().parking;
  if (kind_ == Kind::LeaveGarage) {
    // Out of the garage once the ego stands on the route, aligned with its lane.
    if (env.egoLanelet && env.route && env.route->contains(*env.egoLanelet) &&
        footprintInLane(env, {*env.egoLanelet})) {
      const auto* d = env.map->map().directed(*env.egoLanelet);
      const double heading = d->centre.headingAt(d->centre.project(env.ego.pose.position).s);
      if (std::abs(geometry::normalizeAngle(heading - env.ego.pose.yaw)) < 0.3) return true;
    }
  }
  return geometry::distance(env.ego.pose.position, g->position) <= p.goalTolerance &&
         std::abs(geometry::normalizeAngle(env.ego.pose.yaw - g->yaw)) <= p.goalHeadingTolerance;
}

bool Parking::invocation(const Environment& env, Time) {
  if (!env.map) return false;
  const auto& p = params().parking;
  if (std::abs(env.ego.speed) >= p.maxSpeed) return false;
  const auto g = goal(env);
  if (!g || reached(env)) return false;
  if (kind_ == Kind::ParkNearGoal) {
    if (geometry::distance(env.ego.pose.position, g->position) > p.maxDistance) return false;
    // No moving object within r_min_freespace (the planner assumes a static world).
    for (const auto& o : env.objects) {
      if (std::abs(o.speed) > p.movingSpeed && geometry::distance(o.pose.position, env.ego.pose.position) < p.minFreeSpace) {
        return false;
      }
    }
    return true;
  }
  // LeaveGarage: standing in a parking area, off the route.
  if (env.egoLanelet && env.route->contains(*env.egoLanelet)) return false;
  for (const Id area : env.map->locator().areasContaining(env.ego.pose.position)) {
    const auto* a = env.map->map().area(area);
    if (a != nullptr && a->subtype == "parking") return true;
  }
  return false;
}

bool Parking::commitment(const Environment& env, Time) { return env.map && goal(env) && !reached(env); }

Command Parking::command(const Environment& env, Time) {
  const auto g = goal(env);
  if (!env.map || !g) return failed(kind_ == Kind::ParkNearGoal ? "no parking goal" : "no route to leave the garage for");
  Command c = planning_->command(env, *g, params().parking);
  c.note = kind_ == Kind::ParkNearGoal ? "parking" : "leaving the garage";
  if (!c.trajectory.points.empty()) {
    const double duration = c.trajectory.points.back().time - c.trajectory.points.front().time;
    c.travel.vHat = duration > 0.0 ? c.travel.corridorLength / duration : 0.0;
  }
  return c;
}

}  // namespace arbiter::behaviors
