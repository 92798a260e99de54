#include "arbiter/simulation/commonroad_run.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <numbers>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/simulation/recording.hpp"

namespace arbiter::simulation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kDefaultDuration = 60.0;  ///< s, when neither goals nor obstacles bound the time

std::string fixed(double v, int digits) {
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// The replay of a scenario whose simulation starts at time `offset` of the file: objects and
/// their recorded futures in simulation time.
class Shifted final : public Scenario {
 public:
  Shifted(std::unique_ptr<Scenario> inner, double offset) : inner_(std::move(inner)), offset_(offset) {}
  std::string name() const override { return inner_->name(); }
  std::vector<ObjectState> objects(double t, const EgoView& ego) override {
    auto out = inner_->objects(t + offset_, ego);
    for (auto& o : out) {
      for (auto& f : o.knownFuture) f.t -= offset_;
    }
    return out;
  }
  std::string status() const override { return inner_->status(); }

 private:
  std::unique_ptr<Scenario> inner_;
  double offset_;
};

bool isVehicle(const geometry::Obstacle& o) {
  const auto type = behaviors::objectTypeFromString(o.type);
  if (!o.dynamic || !type) return false;
  return *type == behaviors::ObjectType::Car || *type == behaviors::ObjectType::Truck ||
         *type == behaviors::ObjectType::Bus || *type == behaviors::ObjectType::Motorcycle;
}

std::optional<geometry::LaneletRef> drivableRef(const geometry::RoutingGraph& routing, Id id) {
  for (const bool inverted : {false, true}) {
    const geometry::LaneletRef ref{id, inverted};
    if (routing.routable(ref)) return ref;
  }
  return std::nullopt;
}

/// Where a pose is on the map: its lanelet along its heading, or the nearest one within 3 m.
std::optional<geometry::LaneletRef> locatePose(const behaviors::DrivingMap& map, const Pose2& pose) {
  if (auto ref = map.locator().locate(pose)) return ref;
  if (const auto near = map.locator().nearest(pose.position, 3.0)) return near->first;
  return std::nullopt;
}

/// The goal lanelets of a goal state: its lanelets, or the lanelets under its shapes' centres
/// (a goal given only by position is located on the map).
std::vector<geometry::LaneletRef> goalLanelets(const behaviors::DrivingMap& map, const geometry::GoalState& goal) {
  std::vector<geometry::LaneletRef> refs;
  auto add = [&](geometry::LaneletRef r) {
    if (std::find(refs.begin(), refs.end(), r) == refs.end()) refs.push_back(r);
  };
  for (const Id id : goal.lanelets) {
    if (const auto r = drivableRef(map.routing(), id)) add(*r);
  }
  for (const auto& shape : goal.areas) {
    const Point2 c = geometry::centroid(shape);
    for (const Id id : map.locator().containing(c)) {
      for (const bool inverted : {false, true}) {
        const geometry::LaneletRef r{id, inverted};
        if (!map.routing().routable(r)) continue;
        // Along the goal's orientation where it gives one.
        if (goal.orientation) {
          const auto& centre = map.map().directedAt(r).centre;
          const double h = centre.headingAt(centre.project(c).s);
          const double mid = 0.5 * (goal.orientation->min + goal.orientation->max);
          if (std::abs(geometry::normalizeAngle(h - mid)) > 0.5 * std::numbers::pi) continue;
        }
        add(r);
      }
    }
    if (refs.empty()) {
      if (const auto near = map.locator().nearest(c, 10.0)) add(near->first);
    }
  }
  return refs;
}

/// A route that follows the road from `start` for at least `length` m (straight on where it
/// branches), for a goal that names no place.
std::optional<geometry::Route> followRoad(const behaviors::DrivingMap& map, geometry::LaneletRef start, double length) {
  std::vector<geometry::LaneletRef> path{start};
  double covered = map.map().directedAt(start).centre.length();
  while (covered < length && path.size() < 200) {
    std::optional<geometry::LaneletRef> best;
    double bestTurn = kInf;
    const auto& from = map.map().directedAt(path.back()).centre;
    const double h0 = from.headingAt(from.length());
    for (const auto& e : map.routing().edges(path.back())) {
      if (e.maneuver != geometry::Maneuver::Follow) continue;
      if (std::find(path.begin(), path.end(), e.to) != path.end()) continue;
      const auto& c = map.map().directedAt(e.to).centre;
      const double turn = std::abs(geometry::normalizeAngle(c.headingAt(c.length()) - h0));
      if (turn < bestTurn) {
        bestTurn = turn;
        best = e.to;
      }
    }
    if (!best) break;
    path.push_back(*best);
    covered += map.map().directedAt(*best).centre.length();
  }
  if (path.size() == 1) return map.routing().route(start, start);
  return map.routing().routeThrough(path);
}

std::string routeText(const geometry::Route& route) {
  return "lanelets " + std::to_string(route.start().id) + " -> " + std::to_string(route.goal().id) + " (" +
         fixed(route.length(), 0) + " m)";
}

/// Composite Simpson over samples spaced dx, the last interval by the trapezoid when the count of
/// intervals is odd (scipy's simps of the checker integrates the same samples).
double simpson(const std::vector<double>& y, double dx) {
  const std::size_t n = y.size();
  if (n < 2) return 0.0;
  if (n == 2) return 0.5 * dx * (y[0] + y[1]);
  const std::size_t even = (n - 1) % 2 == 0 ? n : n - 1;  // samples covered by Simpson's rule
  double s = y[0] + y[even - 1];
  for (std::size_t i = 1; i + 1 < even; ++i) s += (i % 2 == 1 ? 4.0 : 2.0) * y[i];
  double total = s * dx / 3.0;
  if (even != n) total += 0.5 * dx * (y[n - 2] + y[n - 1]);
  return total;
}

std::vector<double> squaredDiff(const std::vector<double>& v, double dt) {
  std::vector<double> out;
  for (std::size_t i = 1; i < v.size(); ++i) out.push_back((v[i] - v[i - 1]) / dt);
  return out;
}

std::vector<double> squares(std::vector<double> v) {
  for (auto& x : v) x *= x;
  return v;
}

/// Which parts of a goal state the ego state fails (empty: it meets the goal state).
std::vector<std::string> failedParts(const geometry::GoalState& goal, const geometry::ObstacleState& state,
                                     const geometry::LaneletMap& map) {
  std::vector<std::string> parts;
  auto only = [&](auto fill) {
    geometry::GoalState g;
    fill(g);
    return geometry::matchGoal(g, state, map) != geometry::GoalMatch::No;
  };
  if (!only([&](geometry::GoalState& g) { g.timeStep = goal.timeStep; })) parts.push_back("time");
  if (!only([&](geometry::GoalState& g) {
        g.areas = goal.areas;
        g.lanelets = goal.lanelets;
      })) {
    parts.push_back("position");
  }
  if (!only([&](geometry::GoalState& g) { g.velocity = goal.velocity; })) parts.push_back("velocity");
  if (!only([&](geometry::GoalState& g) { g.orientation = goal.orientation; })) parts.push_back("orientation");
  return parts;
}

std::string intervalText(const geometry::Interval& i, int digits) {
  return "[" + fixed(i.min, digits) + ", " + fixed(i.max, digits) + "]";
}

std::string partText(const std::string& part, const geometry::GoalState& goal, const geometry::ObstacleState& s) {
  if (part == "position") {
    std::string where;
    if (!goal.lanelets.empty()) {
      where = "lanelet";
      for (const Id id : goal.lanelets) where += " " + std::to_string(id);
    } else {
      where = std::to_string(goal.areas.size()) + " goal shape(s)";
    }
    return "position: (" + fixed(s.position.x, 1) + ", " + fixed(s.position.y, 1) + ") not in " + where;
  }
  if (part == "velocity") return "velocity: " + fixed(s.velocity, 2) + " m/s not in " + intervalText(*goal.velocity, 2);
  if (part == "orientation") {
    return "orientation: " + fixed(s.orientation, 2) + " rad not in " + intervalText(*goal.orientation, 2);
  }
  return "time: step " + std::to_string(s.timeStep) + " not in " + intervalText(*goal.timeStep, 0);
}

}  // namespace

behaviors::Vehicle commonRoadVehicle() {
  behaviors::Vehicle v;
  v.limits.length = 4.508;
  v.limits.width = 1.610;
  v.wheelbase = 2.578;
  return v;
}

CollisionFault collisionFault(const CollisionEvent& e, double egoLength, double egoWidth) {
  const geometry::OrientedBox ego{e.ego.position, e.ego.yaw, egoLength, egoWidth};
  const geometry::OrientedBox other{e.object.pose.position, e.object.pose.yaw, e.object.length, e.object.width};
  // The contact point: the mean of the corners of each box inside the other (the overlap's
  // corners); when only edges cross, the midpoint between the centres.
  auto inside = [](const geometry::OrientedBox& b, Point2 p) {
    const Point2 d = p - b.centre;
    const double c = std::cos(b.yaw), s = std::sin(b.yaw);
    return std::abs(d.x * c + d.y * s) <= 0.5 * b.length + 1e-9 && std::abs(-d.x * s + d.y * c) <= 0.5 * b.width + 1e-9;
  };
  Point2 sum{0.0, 0.0};
  int n = 0;
  for (const auto& [box, corners] : {std::pair{other, ego.corners()}, std::pair{ego, other.corners()}}) {
    for (const auto& p : corners) {
      if (!inside(box, p)) continue;
      sum = sum + p;
      ++n;
    }
  }
  const Point2 contact = n > 0 ? sum * (1.0 / n) : geometry::lerp(ego.centre, other.centre, 0.5);
  const double direction = e.egoSpeed < 0.0 ? -1.0 : 1.0;
  const Point2 heading{std::cos(e.ego.yaw) * direction, std::sin(e.ego.yaw) * direction};
  const double along = geometry::dot(contact - ego.centre, heading);
  CollisionFault f;
  if (std::abs(e.egoSpeed) <= 0.5) {
    f.reason = "the ego stood (" + fixed(e.egoSpeed, 1) + " m/s); the obstacle moved into it";
    return f;
  }
  if (along <= 0.0) {
    f.reason = "contact on the ego's rear half: the obstacle came from behind";
    return f;
  }
  // The obstacle's own front at the contact, hitting the ego's side behind its front bumper.
  const Point2 oh{std::cos(e.object.pose.yaw), std::sin(e.object.pose.yaw)};
  const double otherAlong = geometry::dot(contact - other.centre, oh);
  const bool sideOfEgo = along < 0.5 * egoLength - 0.3;
  if (e.object.speed > 0.5 && otherAlong > 0.25 * e.object.length && sideOfEgo &&
      std::abs(geometry::dot(oh, heading)) < std::cos(std::numbers::pi / 6.0)) {
    f.reason = "the obstacle's front struck the ego's side";
    return f;
  }
  f.egoAtFault = true;
  f.reason = "the ego moved into it (" + fixed(std::abs(e.egoSpeed), 1) + " m/s, contact on its front half)";
  return f;
}

Costs costFunctions(const std::vector<KsState>& tr, double dt, const CostInputs& in) {
  Costs c;
  std::vector<double> v, delta;
  for (const auto& s : tr) {
    v.push_back(s.velocity);
    delta.push_back(s.steeringAngle);
  }
  const auto acc = squaredDiff(v, dt);
  const auto jerk = squaredDiff(acc, dt);
  auto& p = c.partial;
  p["A"] = simpson(squares(acc), dt);
  p["J"] = simpson(squares(jerk), dt);
  p["SA"] = simpson(squares(delta), dt);
  p["SR"] = simpson(squares(squaredDiff(delta, dt)), dt);
  p["L"] = simpson(v, dt);
  std::vector<double> dv;
  for (const double x : v) dv.push_back(in.goalVelocity && *in.goalVelocity != 0.0 ? *in.goalVelocity - x : 0.0);
  p["V"] = simpson(squares(dv), dt);
  p["O"] = simpson(squares(in.orientationOffset), dt);
  p["LC"] = simpson(squares(in.laneCentreOffset), dt);
  std::vector<double> ed;
  for (const double d : in.obstacleDistance) ed.push_back(std::isinf(d) ? 0.0 : std::exp(-0.1 * d));
  p["D"] = simpson(ed, dt);
  p["T"] = tr.size() >= 2 ? (tr.back().timeStep - tr.front().timeStep) * dt : 0.0;
  c.jb1 = 1.0 * p["T"];
  c.wx1 = 10.0 * p["T"] + 1.0 * p["V"] + 0.1 * p["A"] + 0.1 * p["J"] + 0.1 * p["D"] + 10.0 * p["L"];
  c.sm1 = 50.0 * p["A"] + 50.0 * p["SA"] + 50.0 * p["SR"] + 1.0 * p["L"] + 20.0 * p["V"] + 50.0 * p["O"];
  return c;
}

int CommonRoadRun::atFaultCollisions() const {
  return static_cast<int>(std::count_if(collisions.begin(), collisions.end(), [](const auto& c) { return c.egoAtFault; }));
}

bool CommonRoadRun::passed() const {
  if (!error.empty()) return false;
  return !hasPlanningProblem || (goal.reached && atFaultCollisions() == 0);
}

int scenarioEndTimeStep(const geometry::Scenario& scenario, const geometry::PlanningProblem& problem) {
  std::optional<int> end;
  auto later = [&](int k) { end = end ? std::max(*end, k) : k; };
  for (const auto& g : problem.goals) {
    if (g.timeStep) later(static_cast<int>(std::floor(g.timeStep->max + 1e-9)));
  }
  for (const auto& o : scenario.obstacles) {
    if (!o.dynamic) continue;
    later(o.trajectory.empty() ? o.initial.timeStep : o.trajectory.back().timeStep);
  }
  const int k0 = problem.initial.timeStep;
  if (!end) return k0 + static_cast<int>(std::lround(kDefaultDuration / scenario.timeStep));
  return std::max(*end, k0);
}

CommonRoadRun runCommonRoad(geometry::Scenario scenario, const CommonRoadOptions& options, Summary* summaryOut) {
  CommonRoadRun run;
  run.file = scenario.file;
  run.benchmarkId = scenario.benchmarkId;
  run.version = scenario.version;
  run.reactive = options.reactive;
  run.planningProblems = static_cast<int>(scenario.planningProblems.size());
  if (scenario.planningProblems.empty()) {
    run.note = "no planning problem";
    return run;
  }
  run.hasPlanningProblem = true;
  const auto& problem = scenario.planningProblems.front();
  run.planningProblem = problem.id;
  const double dt = scenario.timeStep;
  const int k0 = problem.initial.timeStep;
  run.initialTimeStep = k0;
  run.endTimeStep = scenarioEndTimeStep(scenario, problem);
  const std::string where = scenario.file + ": planning problem " + std::to_string(problem.id);

  DriveSetup setup;
  setup.map = behaviors::DrivingMap::create(std::move(scenario.map));
  setup.mapName = std::filesystem::absolute(scenario.file).lexically_normal().string();
  const auto& dmap = *setup.map;
  const Pose2 start{problem.initial.position, problem.initial.orientation};
  const auto startRef = locatePose(dmap, start);
  if (!startRef) {
    throw CommonRoadInputError(where + ": the initial state at (" + fixed(start.position.x, 2) + ", " +
                               fixed(start.position.y, 2) + ") is on no drivable lanelet");
  }
  std::vector<geometry::LaneletRef> goals;
  for (const auto& g : problem.goals) {
    for (const auto& r : goalLanelets(dmap, g)) {
      if (std::find(goals.begin(), goals.end(), r) == goals.end()) goals.push_back(r);
    }
  }
  std::optional<geometry::Route> route;
  if (!goals.empty()) {
    // Where lanelets overlap at the start (a junction's straight and turning lanes), the one from
    // which the goal is reached: the shortest route over every lanelet under the initial state.
    auto starts = dmap.locator().candidates(start);
    if (starts.empty()) starts.push_back(*startRef);
    for (const auto& from : starts) {
      auto r = dmap.routing().route(from, goals);
      if (r && (!route || r->length() < route->length())) route = std::move(r);
    }
    if (!route) {
      std::string list;
      for (const auto& r : goals) list += (list.empty() ? "" : ", ") + std::to_string(r.id);
      throw CommonRoadInputError(where + ": no route from lanelet " + std::to_string(startRef->id) +
                                 " to the goal's lanelets (" + list + ")");
    }
  } else {
    // A goal that names no place (only a time, velocity or orientation): follow the road far
    // enough for the scenario's time at the initial speed plus 100 m.
    const double duration = (run.endTimeStep - k0) * dt;
    route = followRoad(dmap, *startRef, std::max(problem.initial.velocity, 10.0) * duration + 100.0);
    if (!route) throw std::logic_error(where + ": no route along the road from lanelet " + std::to_string(startRef->id));
  }
  run.route = routeText(*route);
  setup.route = std::make_shared<const geometry::Route>(*route);
  setup.via = {route->start(), route->goal()};
  setup.start = start;
  setup.startSpeed = problem.initial.velocity;

  // The obstacles: replayed as recorded, or (reactive) the recorded vehicles as IDM agents from
  // their recorded states and the others replayed.
  geometry::Scenario replayed;  // the obstacles replayed as recorded
  replayed.file = scenario.file;
  replayed.timeStep = dt;
  const double t0 = k0 * dt;
  if (!options.reactive) {
    replayed.obstacles = scenario.obstacles;
  } else {
    for (const auto& o : scenario.obstacles) {
      if (!isVehicle(o)) {
        replayed.obstacles.push_back(o);
        continue;
      }
      std::vector<geometry::ObstacleState> states{o.initial};
      states.insert(states.end(), o.trajectory.begin(), o.trajectory.end());
      const auto first = std::find_if(states.begin(), states.end(), [&](const auto& s) { return s.timeStep >= k0; });
      RecordedVehicle r;
      if (first != states.end()) {
        r.initial.id = o.id;
        r.initial.type = *behaviors::objectTypeFromString(o.type);
        r.initial.length = o.shape.kind == geometry::Shape::Kind::Rectangle ? o.shape.length : 4.5;
        r.initial.width = o.shape.kind == geometry::Shape::Kind::Rectangle ? o.shape.width : 1.8;
        r.initial.pose = {first->position, first->orientation};
        r.initial.speed = first->velocity;
        r.appearAt = (first->timeStep - k0) * dt;
        for (auto it = first; it != states.end(); ++it) {
          const auto ref = dmap.locator().locate({it->position, it->orientation});
          if (ref && (r.lanes.empty() || r.lanes.back() != *ref)) r.lanes.push_back(*ref);
        }
      }
      if (r.lanes.empty()) {
        replayed.obstacles.push_back(o);  // on no lanelet along its way: replayed as recorded
      } else {
        setup.recordedVehicles.push_back(std::move(r));
      }
    }
  }

  SimulationConfig config;
  config.graph = options.graph;
  config.seed = options.seed;
  config.vehicle = commonRoadVehicle();
  config.traffic.vehicles = 0;
  config.traffic.pedestrians = 0;
  config.timeLimit = (run.endTimeStep - k0) * dt + 0.5 * config.decisionPeriod;
  config.settleTime = kInf;  // the run ends at the goal (by CommonRoad's semantics) or the time
  config.stuckTime = kInf;
  config.scenario = "commonroad";
  Simulation sim(std::move(setup), config, std::make_unique<Shifted>(recordedObstacles(replayed), t0));

  std::vector<double> obstacleDistance;  // per tick, from the trace's objects
  const auto egoBox = [&](const behaviors::EgoState& e) {
    return geometry::OrientedBox{e.pose.position, e.pose.yaw, config.vehicle.length(), config.vehicle.width()};
  };
  bool header = true;
  sim.setTraceSink([&](const std::string& line) {
    if (options.traceSink) options.traceSink(line);
    if (header) {
      header = false;
      return;
    }
    const auto tick = parseTick(line);
    double d = kInf;
    for (const auto& o : tick.objects) d = std::min(d, egoBox(tick.ego).distance(o.footprint()));
    obstacleDistance.push_back(d);
  });

  // Goal checks at each tick that falls on a time step of the file.
  const int perStep = std::max(1, static_cast<int>(std::lround(dt / config.decisionPeriod)));
  std::vector<double> tickMs;
  std::vector<std::size_t> stepRecords;  // the record index of each time step
  std::optional<std::pair<std::size_t, std::vector<std::string>>> closest;  // fewest failed parts
  geometry::ObstacleState closestState;
  std::size_t closestGoal = 0;
  while (!sim.finished()) {
    const auto a = std::chrono::steady_clock::now();
    sim.tick();
    tickMs.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - a).count());
    const std::size_t index = sim.records().size() - 1;
    if (index % static_cast<std::size_t>(perStep) != 0) continue;
    const auto& rec = sim.records()[index];
    const int k = k0 + static_cast<int>(index) / perStep;
    stepRecords.push_back(index);
    geometry::ObstacleState s;
    s.timeStep = k;
    s.position = rec.ego.pose.position;
    s.orientation = rec.ego.pose.yaw;
    s.velocity = rec.ego.speed;
    for (std::size_t g = 0; g < problem.goals.size(); ++g) {
      const auto parts = failedParts(problem.goals[g], s, dmap.map());
      if (parts.empty()) {
        run.goal.reached = true;
        run.goal.timeStep = k;
        break;
      }
      // The best miss: within the goal's time interval first, then the fewest failed parts.
      const bool inTime = std::find(parts.begin(), parts.end(), "time") == parts.end();
      const bool better = !closest || (inTime && std::find(closest->second.begin(), closest->second.end(), "time") !=
                                                     closest->second.end()) ||
                          (inTime == (std::find(closest->second.begin(), closest->second.end(), "time") ==
                                      closest->second.end()) &&
                           parts.size() < closest->second.size());
      if (better) {
        closest = {index, parts};
        closestState = s;
        closestGoal = g;
      }
    }
    if (run.goal.reached || k >= run.endTimeStep) break;
  }
  if (problem.goals.empty()) {
    run.goal.reached = true;  // no goal state: any trajectory reaches it
    run.goal.timeStep = k0;
  }
  const Summary summary = sim.summary();
  if (run.goal.reached) {
    run.goal.detail = "at time step " + std::to_string(*run.goal.timeStep);
    run.end = "goal reached";
  } else {
    run.end = "scenario time ended";
    const auto& goal = problem.goals[closestGoal];
    std::string text;
    for (const auto& part : closest->second) text += (text.empty() ? "" : "; ") + partText(part, goal, closestState);
    if (goal.timeStep && goal.timeStep->max < k0) {
      text = "time: the goal's interval " + intervalText(*goal.timeStep, 0) + " ended before the initial time step " +
             std::to_string(k0);
    }
    run.goal.detail = text + " (closest at time step " + std::to_string(closestState.timeStep) + ")";
  }

  // Scores.
  for (const auto& e : summary.collisionEvents) {
    const auto fault = collisionFault(e, config.vehicle.length(), config.vehicle.width());
    CollisionReport c;
    c.time = e.time;
    c.timeStep = k0 + static_cast<int>(std::lround(e.time / dt));
    c.obstacle = e.object.id;
    c.type = std::string(behaviors::toString(e.object.type));
    c.egoAtFault = fault.egoAtFault;
    c.reason = fault.reason;
    run.collisions.push_back(std::move(c));
  }
  run.offroadTicks = summary.offroadTicks;
  run.minDistance = summary.minDistance;
  run.minTtc = summary.minTtc;
  run.maxAbsJerk = summary.maxAbsJerk;
  run.ticks = summary.ticks;
  run.simTime = summary.simTime;
  run.ticksWithoutDecision = summary.ticksWithoutDecision;
  run.invariantViolations = summary.invariantViolations;
  run.contractBreaches = summary.contractBreaches;
  run.behaviors = summary.behaviors;
  {
    std::string last;
    for (const auto& rec : sim.records()) {
      const std::string now = (rec.decided ? rec.behavior : std::string("no decision")) + (rec.note.empty() ? "" : ": " + rec.note);
      if (now != last) run.timeline.push_back(fixed(rec.time, 1) + " s " + now);
      last = now;
    }
  }
  if (!tickMs.empty()) {
    double total = 0.0;
    for (const double m : tickMs) total += m;
    run.meanTickMs = total / static_cast<double>(tickMs.size());
    run.maxTickMs = *std::max_element(tickMs.begin(), tickMs.end());
  }

  // The trajectory, one KS state per time step, and the costs' inputs.
  CostInputs inputs;
  for (const auto& g : problem.goals) {
    if (g.velocity) inputs.goalVelocity = inputs.goalVelocity ? std::min(*inputs.goalVelocity, g.velocity->min) : g.velocity->min;
  }
  for (std::size_t i = 0; i < stepRecords.size(); ++i) {
    const auto& rec = sim.records()[stepRecords[i]];
    run.trajectory.push_back({k0 + static_cast<int>(i), rec.ego.pose.position.x, rec.ego.pose.position.y,
                              rec.ego.steeringAngle, rec.ego.speed, rec.ego.pose.yaw});
    double lateral = 0.0, orientation = 0.0;
    if (rec.lanelet) {
      const auto& centre = dmap.map().directedAt(*rec.lanelet).centre;
      const auto proj = centre.project(rec.ego.pose.position);
      lateral = proj.lateral;
      orientation = geometry::normalizeAngle(rec.ego.pose.yaw - centre.headingAt(proj.s));
    }
    inputs.laneCentreOffset.push_back(lateral);
    inputs.orientationOffset.push_back(orientation);
    inputs.obstacleDistance.push_back(stepRecords[i] < obstacleDistance.size() ? obstacleDistance[stepRecords[i]] : kInf);
  }
  run.costs = costFunctions(run.trajectory, dt, inputs);
  if (summaryOut != nullptr) {
    // The drive's own ending (its route's goal, the time limit) is not the scenario's: the
    // summary says what the run decided, by CommonRoad's goal.
    *summaryOut = summary;
    summaryOut->goalReached = run.goal.reached;
    summaryOut->end = run.end + (run.goal.reached ? " " + run.goal.detail : ": " + run.goal.detail);
  }
  return run;
}

CommonRoadRun runCommonRoad(const std::filesystem::path& file, const CommonRoadOptions& options, Summary* summary) {
  geometry::Scenario scenario;
  try {
    if (geometry::detectFormat(file) != geometry::MapFormat::CommonRoad) {
      throw CommonRoadInputError(file.string() + ": not a CommonRoad file (its root element is <osm>)");
    }
    scenario = geometry::loadCommonRoad(file);
  } catch (const CommonRoadInputError&) {
    throw;
  } catch (const std::exception& e) {
    const std::string what = e.what();
    throw CommonRoadInputError(what.rfind(file.string(), 0) == 0 ? what : file.string() + ": " + what);
  }
  return runCommonRoad(std::move(scenario), options, summary);
}

// ---------------------------------------------------------------------------------------------
// Output

std::string solutionXml(const CommonRoadRun& run, const std::string& costFunction) {
  std::ostringstream x;
  x << std::setprecision(10);
  x << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n";
  x << "<CommonRoadSolution benchmark_id=\"KS" << kCommonRoadVehicleType << ":" << costFunction << ":"
    << run.benchmarkId << ":" << (run.version.empty() ? "2020a" : run.version) << "\" computation_time=\""
    << run.meanTickMs * static_cast<double>(run.ticks) / 1000.0 << "\" processor_name=\"arbiter\">\n";
  x << "  <ksTrajectory planningProblem=\"" << run.planningProblem << "\">\n";
  for (const auto& s : run.trajectory) {
    x << "    <ksState>\n"
      << "      <x>" << s.x << "</x>\n"
      << "      <y>" << s.y << "</y>\n"
      << "      <steeringAngle>" << s.steeringAngle << "</steeringAngle>\n"
      << "      <velocity>" << s.velocity << "</velocity>\n"
      << "      <orientation>" << s.orientation << "</orientation>\n"
      << "      <time>" << s.timeStep << "</time>\n"
      << "    </ksState>\n";
  }
  x << "  </ksTrajectory>\n</CommonRoadSolution>\n";
  return x.str();
}

namespace {

using nlohmann::json;

json number(double v) { return std::isfinite(v) ? json(v) : json(nullptr); }
double numberOf(const json& j, const char* key) {
  if (!j.contains(key) || j.at(key).is_null()) return kInf;
  return j.at(key).get<double>();
}

json toJson(const CommonRoadRun& r) {
  json j;
  j["file"] = r.file;
  j["benchmark_id"] = r.benchmarkId;
  j["version"] = r.version;
  j["reactive"] = r.reactive;
  j["planning_problem"] = r.hasPlanningProblem ? json(r.planningProblem) : json(nullptr);
  j["planning_problems"] = r.planningProblems;
  j["note"] = r.note;
  j["error"] = r.error;
  j["passed"] = r.passed();
  if (!r.hasPlanningProblem) return j;
  j["route"] = r.route;
  j["goal_reached"] = r.goal.reached;
  j["goal_time_step"] = r.goal.timeStep ? json(*r.goal.timeStep) : json(nullptr);
  j["goal_detail"] = r.goal.detail;
  json cs = json::array();
  for (const auto& c : r.collisions) {
    cs.push_back({{"time_s", c.time}, {"time_step", c.timeStep}, {"obstacle", c.obstacle}, {"type", c.type},
                  {"ego_at_fault", c.egoAtFault}, {"reason", c.reason}});
  }
  j["collision"] = !r.collisions.empty();
  j["collisions"] = cs;
  j["at_fault_collisions"] = r.atFaultCollisions();
  j["offroad_ticks"] = r.offroadTicks;
  j["min_distance_m"] = number(r.minDistance);
  j["min_ttc_s"] = number(r.minTtc);
  j["max_abs_jerk"] = r.maxAbsJerk;
  j["costs"] = {{"JB1", r.costs.jb1}, {"WX1", r.costs.wx1}, {"SM1", r.costs.sm1}, {"partial", r.costs.partial}};
  j["ticks"] = r.ticks;
  j["sim_time_s"] = r.simTime;
  j["initial_time_step"] = r.initialTimeStep;
  j["end_time_step"] = r.endTimeStep;
  j["end"] = r.end;
  j["ticks_without_decision"] = r.ticksWithoutDecision;
  j["invariant_violations"] = r.invariantViolations;
  j["contract_breaches"] = r.contractBreaches;
  j["behaviors"] = r.behaviors;
  j["timeline"] = r.timeline;
  j["timing"] = {{"mean_tick_ms", r.meanTickMs}, {"max_tick_ms", r.maxTickMs}};
  return j;
}

CommonRoadRun fromJson(const json& j) {
  CommonRoadRun r;
  r.file = j.at("file").get<std::string>();
  r.benchmarkId = j.at("benchmark_id").get<std::string>();
  r.version = j.value("version", "");
  r.reactive = j.value("reactive", false);
  r.planningProblems = j.value("planning_problems", 0);
  r.note = j.value("note", "");
  r.error = j.value("error", "");
  r.hasPlanningProblem = !j.at("planning_problem").is_null();
  if (!r.hasPlanningProblem) return r;
  r.planningProblem = j.at("planning_problem").get<Id>();
  r.route = j.value("route", "");
  r.goal.reached = j.at("goal_reached").get<bool>();
  if (!j.at("goal_time_step").is_null()) r.goal.timeStep = j.at("goal_time_step").get<int>();
  r.goal.detail = j.value("goal_detail", "");
  for (const auto& c : j.at("collisions")) {
    r.collisions.push_back({c.at("time_s").get<double>(), c.at("time_step").get<int>(), c.at("obstacle").get<Id>(),
                            c.at("type").get<std::string>(), c.at("ego_at_fault").get<bool>(), c.at("reason").get<std::string>()});
  }
  r.offroadTicks = j.at("offroad_ticks").get<std::uint64_t>();
  r.minDistance = numberOf(j, "min_distance_m");
  r.minTtc = numberOf(j, "min_ttc_s");
  r.maxAbsJerk = j.at("max_abs_jerk").get<double>();
  const auto& cs = j.at("costs");
  r.costs.jb1 = cs.at("JB1").get<double>();
  r.costs.wx1 = cs.at("WX1").get<double>();
  r.costs.sm1 = cs.at("SM1").get<double>();
  r.costs.partial = cs.at("partial").get<std::map<std::string, double>>();
  r.ticks = j.at("ticks").get<std::uint64_t>();
  r.simTime = j.at("sim_time_s").get<double>();
  r.initialTimeStep = j.value("initial_time_step", 0);
  r.endTimeStep = j.at("end_time_step").get<int>();
  r.end = j.at("end").get<std::string>();
  r.ticksWithoutDecision = j.value("ticks_without_decision", std::uint64_t{0});
  r.invariantViolations = j.value("invariant_violations", std::uint64_t{0});
  r.contractBreaches = j.value("contract_breaches", std::uint64_t{0});
  r.behaviors = j.value("behaviors", std::map<std::string, double>{});
  r.timeline = j.value("timeline", std::vector<std::string>{});
  r.meanTickMs = j.at("timing").at("mean_tick_ms").get<double>();
  r.maxTickMs = j.at("timing").at("max_tick_ms").get<double>();
  return r;
}

}  // namespace

std::string runJson(const CommonRoadRun& run) { return toJson(run).dump(2) + "\n"; }

std::string resultsJson(const std::vector<CommonRoadRun>& runs) {
  json j;
  j["runs"] = json::array();
  int withProblem = 0, passed = 0;
  for (const auto& r : runs) {
    j["runs"].push_back(toJson(r));
    if (r.hasPlanningProblem) {
      ++withProblem;
      if (r.passed()) ++passed;
    }
  }
  j["summary"] = {{"scenarios", runs.size()}, {"with_planning_problem", withProblem}, {"passed", passed}};
  return j.dump(2) + "\n";
}

CommonRoadRun parseRun(const std::string& text, const std::string& source) {
  try {
    return fromJson(json::parse(text));
  } catch (const std::exception& e) {
    throw CommonRoadInputError(source + ": " + e.what());
  }
}

std::vector<CommonRoadRun> parseResults(const std::string& text, const std::string& source) {
  std::vector<CommonRoadRun> runs;
  try {
    const json j = json::parse(text);
    if (!j.is_object() || !j.contains("runs") || !j.at("runs").is_array()) {
      throw CommonRoadInputError(source + ": not a results.json of arbiter commonroad (no \"runs\" array)");
    }
    for (const auto& r : j.at("runs")) runs.push_back(fromJson(r));
  } catch (const CommonRoadInputError&) {
    throw;
  } catch (const std::exception& e) {
    throw CommonRoadInputError(source + ": " + e.what());
  }
  return runs;
}

std::string resultsTable(const std::vector<CommonRoadRun>& runs) {
  std::ostringstream t;
  t << "| scenario | pp | goal | collisions (at fault) | offroad ticks | min dist m | min TTC s | max jerk | JB1 | WX1 | SM1 | detail |\n";
  t << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  int withProblem = 0, passed = 0, bad = 0;
  double tickMs = 0.0, maxMs = 0.0;
  std::uint64_t ticks = 0;
  for (const auto& r : runs) {
    const std::string name = std::filesystem::path(r.file).filename().string();
    if (!r.error.empty()) {
      ++bad;
      t << "| " << name << " | - | bad input | - | - | - | - | - | - | - | - | " << r.error << " |\n";
      continue;
    }
    if (!r.hasPlanningProblem) {
      t << "| " << name << " | - | - | - | - | - | - | - | - | - | - | " << r.note << " |\n";
      continue;
    }
    ++withProblem;
    if (r.passed()) ++passed;
    tickMs += r.meanTickMs * static_cast<double>(r.ticks);
    maxMs = std::max(maxMs, r.maxTickMs);
    ticks += r.ticks;
    std::string detail = r.goal.detail;
    for (const auto& c : r.collisions) {
      detail += "; collision with " + c.type + " " + std::to_string(c.obstacle) + " at step " +
                std::to_string(c.timeStep) + ": " + c.reason;
    }
    t << "| " << name << " | " << r.planningProblem << " | " << (r.goal.reached ? "reached" : "missed") << " | "
      << r.collisions.size() << " (" << r.atFaultCollisions() << ") | " << r.offroadTicks << " | "
      << fixed(r.minDistance, 2) << " | " << fixed(r.minTtc, 2) << " | " << fixed(r.maxAbsJerk, 1) << " | "
      << fixed(r.costs.jb1, 2) << " | " << fixed(r.costs.wx1, 1) << " | " << fixed(r.costs.sm1, 1) << " | " << detail
      << " |\n";
  }
  t << "\n" << passed << " of " << withProblem << " scenarios with a planning problem reached the goal without an at-fault collision";
  const auto without = runs.size() - static_cast<std::size_t>(withProblem + bad);
  if (without > 0) t << "; " << without << " without a planning problem";
  if (bad > 0) t << "; " << bad << " with bad input";
  t << "\n";
  if (ticks > 0) {
    t << "computation per tick: mean " << fixed(tickMs / static_cast<double>(ticks), 1) << " ms, max " << fixed(maxMs, 1)
      << " ms over " << ticks << " ticks\n";
  }
  return t.str();
}

}  // namespace arbiter::simulation
