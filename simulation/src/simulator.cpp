#include "arbiter/simulation/simulator.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <set>
#include <sstream>

#include "arbiter/simulation/random.hpp"
#include "arbiter/simulation/recording.hpp"
#include "arbiter/simulation/runtime_checks.hpp"

namespace arbiter::simulation {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool segmentsCross(Point2 a, Point2 b, Point2 c, Point2 d) {
  const double d1 = geometry::cross(b - a, c - a), d2 = geometry::cross(b - a, d - a);
  const double d3 = geometry::cross(d - c, a - c), d4 = geometry::cross(d - c, b - c);
  return ((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0));
}

std::string describe(double t, const ObjectState& o) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << t << " s: " << behaviors::toString(o.type) << " " << o.id << " at (" << o.pose.position.x << ", "
    << o.pose.position.y << ")";
  return s.str();
}

}  // namespace

behaviors::Parameters driveBehaviorParameters() {
  behaviors::Parameters p;
  p.replanPeriod = 1.0;
  return p;
}

struct Simulation::Impl {
  Impl(DriveSetup s, SimulationConfig c, std::unique_ptr<Scenario> sc, std::unique_ptr<PredictionModel> pm)
      : setup(std::move(s)),
        config(std::move(c)),
        stack(behaviors::makeStack(config.graph, config.behaviors)),
        graph(config.makeGraph ? config.makeGraph(stack) : stack.graph()),
        checks(graph->structure()),
        vehicle(VehicleLimits::from(config.vehicle),
                KinematicBicycle::stateAt(setup.start, setup.startSpeed, VehicleLimits::from(config.vehicle))),
        controller(config.controller),
        scenario(std::move(sc)),
        prediction(pm ? std::move(pm) : std::make_unique<ConstantVelocityAlongLane>()),
        noise(Random(config.seed).fork(7)) {
    Random root(config.seed);
    traffic = std::make_unique<Traffic>(setup.map, config.traffic, root.fork(1).next());
    traffic->populate(egoView(std::nullopt));
    for (const auto& r : setup.recordedVehicles) traffic->addRecorded(r);
    sum.minDistance = kInf;
    lastProgress = setup.start.position;
    timeLimit = config.timeLimit > 0.0 ? config.timeLimit
                                       : 180.0 + (setup.route ? setup.route->length() : 1000.0) / 4.0;
    started = std::chrono::steady_clock::now();
  }

  DriveSetup setup;
  SimulationConfig config;
  behaviors::DrivingStack stack;
  std::unique_ptr<behaviors::DrivingGraph> graph;
  RuntimeChecks checks;
  KinematicBicycle vehicle;
  TrackingController controller;
  std::unique_ptr<Scenario> scenario;
  std::unique_ptr<PredictionModel> prediction;
  std::unique_ptr<Traffic> traffic;
  Random noise;
  std::function<void(const std::string&)> sink;
  TickWriter recorder;
  bool headerWritten = false;

  planners::Trajectory trajectory;
  double time = 0.0;
  std::uint64_t ticks = 0;
  std::vector<TickRecord> records;
  std::vector<LaneChangeEvent> laneChanges;
  std::vector<AgentTrack> tracks;
  std::map<Id, std::size_t> trackIndex;
  Summary sum;
  std::set<Id> touching;
  std::optional<geometry::LaneletRef> lastLanelet;
  std::string lastBehavior;
  double distance = 0.0;
  double lastAcceleration = 0.0;
  double goalSince = -1.0;
  bool goalLaneletReached = false;
  Point2 lastProgress;
  double lastProgressTime = 0.0;
  double timeLimit = 0.0;
  bool done = false;
  std::string end;
  std::chrono::steady_clock::time_point started;
  double wall = 0.0;

  EgoView egoView(const std::optional<geometry::LaneletRef>& lanelet) const {
    EgoView v;
    v.pose = vehicle.centre();
    v.speed = vehicle.state().speed;
    v.length = config.vehicle.length();
    v.width = config.vehicle.width();
    if (lanelet && setup.route && setup.route->contains(*lanelet)) {
      const auto& map = setup.map->map();
      double covered = 0.0;
      std::optional<geometry::LaneletRef> cur = lanelet;
      for (int guard = 0; cur && guard < 20 && covered < 200.0; ++guard) {
        v.ahead.push_back(*cur);
        covered += map.directedAt(*cur).centre.length();
        cur = setup.route->next(map, *cur);
      }
    }
    return v;
  }

  void writeHeader() {
    if (!sink || headerWritten) return;
    TraceHeader h;
    h.map = setup.mapName;
    h.origin = setup.origin;
    h.lenient = setup.lenient;
    h.graph = config.graph == behaviors::GraphKind::Full ? "full" : "experiment";
    h.via = setup.via;
    h.parkingGoal = setup.parkingGoal;
    h.replanPeriod = config.behaviors.replanPeriod;
    h.seed = config.seed;
    h.scenario = config.scenario;
    h.prediction = prediction->name();
    for (const auto& n : graph->structure()) h.nodes.push_back(n.name);
    sink(simulation::writeHeader(h));
    headerWritten = true;
  }

  bool onRoad(const geometry::OrientedBox& box) const {
    const auto& loc = setup.map->locator();
    const auto& map = setup.map->map();
    const auto corners = box.corners();
    std::vector<Point2> probes(corners.begin(), corners.end());
    for (std::size_t i = 0; i < 4; ++i) probes.push_back(geometry::lerp(corners[i], corners[(i + 1) % 4], 0.5));
    for (const auto& p : probes) {
      bool inside = false;
      for (const Id id : loc.containing(p)) {
        const auto* l = map.lanelet(id);
        if (l != nullptr && l->vehicleAccess) {
          inside = true;
          break;
        }
      }
      if (!inside) {
        for (const Id a : loc.areasContaining(p)) {
          const auto* area = map.area(a);
          if (area != nullptr && area->subtype == "parking") inside = true;
        }
      }
      if (!inside) return false;
    }
    return true;
  }

  void tick() {
    if (done) return;
    writeHeader();
    const double t = time;
    ++ticks;
    // 1. The snapshot.
    behaviors::Environment env;
    env.map = setup.map;
    env.route = setup.route;
    env.time = t;
    env.ego = vehicle.egoState();
    env.vehicle = config.vehicle;
    // The parking goal is handed to the behaviors once the ego has reached the route's goal
    // lanelet (as a mission layer would at the destination): on a loop route from a lot back to
    // it, ParkNearGoal (goal within r_max_parking) would otherwise park again at the start.
    if (setup.parkingGoal && (goalLaneletReached || !setup.route)) env.parkingGoal = setup.parkingGoal;
    env.trafficLights = traffic->lights(t);
    env.driving = trajectory;  // what the controller executes: the last decided trajectory
    const std::vector<ObjectState> truth = traffic->objects();
    env.objects = perceive(truth, env.ego.pose, *setup.map, t, *prediction, config.sensors);
    std::vector<bool> known;  // in perceive's order: the objects within range
    for (const auto& s : truth) {
      if (geometry::distance(s.pose.position, env.ego.pose.position) <= config.sensors.range) {
        known.push_back(s.knownFuture.size() >= 2);
      }
    }
    if (config.perceptionFault) {
      config.perceptionFault(t, env.objects);
      known.clear();  // the recorder's flags follow what is left, by id
      for (const auto& o : env.objects) {
        const auto it = std::find_if(truth.begin(), truth.end(), [&o](const ObjectState& s) { return s.id == o.id; });
        known.push_back(it != truth.end() && it->knownFuture.size() >= 2);
      }
    }
    env.prepare();
    if (setup.parkingGoal && !goalLaneletReached && setup.route && env.egoLanelet &&
        *env.egoLanelet == setup.route->goal() && (setup.route->start() != setup.route->goal() || distance > 50.0)) {
      goalLaneletReached = true;
      env.parkingGoal = setup.parkingGoal;
    }

    // 2. The decision and the kernel's run-time checks.
    const arbitration::GraphState before = graph->state();
    const auto decision = graph->tick(env, arbitration::Time{t});
    const auto& trace = graph->trace();
    for (const auto& v : checks.check(before, trace)) {
      ++sum.invariantViolations;
      if (sum.violationDetails.size() < 20) {
        sum.violationDetails.push_back("tick " + std::to_string(ticks) + " " + v.invariant + ": " + v.message);
      }
    }
    for (std::size_t i = 0; i < trace.nodes.size(); ++i) {
      if (trace.nodes[i].violations == arbitration::ContractViolation::None) continue;
      ++sum.contractBreaches;
      if (sum.violationDetails.size() < 20) {
        sum.violationDetails.push_back("tick " + std::to_string(ticks) + " contract of '" + graph->node(static_cast<std::int32_t>(i)).name() + "' breached");
      }
    }
    TickRecord rec;
    rec.tick = ticks;
    rec.time = t;
    rec.ego = env.ego;
    rec.lanelet = env.egoLanelet;
    rec.distance = distance;
    rec.decided = decision.decided();
    if (decision.decided()) {
      rec.behavior = graph->node(decision.leaf).name();
      rec.note = decision.command->note;
      if (decision.command->hasTrajectory()) {
        trajectory = decision.command->trajectory;
      }
    } else {
      ++sum.ticksWithoutDecision;
      if (sum.violationDetails.size() < 20) {
        sum.violationDetails.push_back("tick " + std::to_string(ticks) + ": " + decision.reason.str());
      }
    }
    rec.decisionPoint = rec.behavior != lastBehavior;
    lastBehavior = rec.behavior;
    if (!rec.behavior.empty()) sum.behaviors[rec.behavior] += config.decisionPeriod;
    if (sink) sink(recorder.write(env, known, trace, decision.decided() ? &*decision.command : nullptr, stack.memory.get()));

    // Measures of the tick: lane changes, leaving the road, time to collision, jerk.
    if (env.egoLanelet && lastLanelet && *env.egoLanelet != *lastLanelet) {
      const auto* prev = setup.map->map().directed(*lastLanelet);
      if (prev != nullptr) {
        for (const bool left : {true, false}) {
          const auto& n = left ? prev->leftNeighbour : prev->rightNeighbour;
          if (n && n->sameDirection && n->lanelet == *env.egoLanelet) {
            laneChanges.push_back({t, env.ego.pose.position, left});
          }
        }
      }
    }
    if (env.egoLanelet) lastLanelet = env.egoLanelet;
    const geometry::OrientedBox body{env.ego.pose.position, env.ego.pose.yaw, config.vehicle.length() - 0.2,
                                     config.vehicle.width() - 0.2};
    if (!onRoad(body)) ++sum.offroadTicks;
    {
      const geometry::OrientedBox footprint{env.ego.pose.position, env.ego.pose.yaw, config.vehicle.length(), config.vehicle.width()};
      for (const auto& o : truth) {
        const double d = footprint.distance({o.pose.position, o.pose.yaw, o.length, o.width});
        sum.minDistance = std::min(sum.minDistance, d);
      }
    }
    if (std::abs(env.ego.speed) > 1.0) {
      for (const auto& o : truth) {
        const Point2 d = o.pose.position - env.ego.pose.position;
        const double c = std::cos(env.ego.pose.yaw), s = std::sin(env.ego.pose.yaw);
        const double along = d.x * c + d.y * s;
        const double across = -d.x * s + d.y * c;
        if (along <= 0.0 || along > 80.0 || std::abs(across) > 0.5 * (config.vehicle.width() + o.width) + 0.2) continue;
        const double closing = env.ego.speed - o.speed * std::cos(o.pose.yaw - env.ego.pose.yaw);
        const double gap = along - 0.5 * (config.vehicle.length() + o.length);
        if (closing > 0.1 && gap > 0.0) sum.minTtc = std::min(sum.minTtc == 0.0 ? kInf : sum.minTtc, gap / closing);
      }
    }
    if (ticks > 1) sum.maxAbsJerk = std::max(sum.maxAbsJerk, std::abs(env.ego.acceleration - lastAcceleration) / config.decisionPeriod);
    lastAcceleration = env.ego.acceleration;
    if (ticks % 10 == 1) {
      for (const auto& o : truth) {
        auto [it, inserted] = trackIndex.emplace(o.id, tracks.size());
        if (inserted) tracks.push_back({o.id, o.type, {}});
        tracks[it->second].points.push_back(o.pose.position);
      }
    }

    // Goal and end.
    const bool standing = std::abs(env.ego.speed) < 0.1;
    bool atGoal = false;
    if (setup.parkingGoal) {
      const auto& g = setup.parkingGoal->pose;
      // Only once the goal was handed to the behaviors (the goal lanelet reached after driving):
      // a loop route's parking goal may lie beside the start, where the ego stands at first.
      atGoal = goalLaneletReached && standing &&
               geometry::distance(env.ego.pose.position, g.position) <= config.behaviors.parking.goalTolerance &&
               std::abs(geometry::normalizeAngle(env.ego.pose.yaw - g.yaw)) <= config.behaviors.parking.goalHeadingTolerance;
    } else if (setup.route) {
      atGoal = standing && env.egoLanelet && *env.egoLanelet == setup.route->goal() &&
               (setup.route->start() != setup.route->goal() || distance > 50.0);
    }
    if (atGoal && goalSince < 0.0) goalSince = t;
    if (!atGoal && !setup.parkingGoal) goalSince = -1.0;
    records.push_back(rec);

    // 3./4. The world up to the next decision.
    EgoView view = egoView(env.egoLanelet);
    const int steps = std::max(1, static_cast<int>(std::lround(config.decisionPeriod / config.step)));
    const double dt = config.decisionPeriod / steps;
    for (int k = 0; k < steps; ++k) {
      const double tk = t + k * dt;
      if (scenario) traffic->setExternal(scenario->objects(tk, view));
      traffic->step(tk, dt, view);
      ActuatorCommand cmd = controller.control(trajectory, vehicle, tk, dt);
      if (config.noise.acceleration > 0.0) cmd.acceleration += config.noise.acceleration * noise.normal();
      if (config.noise.steering > 0.0) cmd.steering += config.noise.steering * noise.normal();
      const auto c0 = vehicle.centre();
      const Point2 front0 = c0.position + Point2{std::cos(c0.yaw), std::sin(c0.yaw)} * (0.5 * config.vehicle.length());
      vehicle.step(cmd, dt);
      const auto c1 = vehicle.centre();
      const Point2 front1 = c1.position + Point2{std::cos(c1.yaw), std::sin(c1.yaw)} * (0.5 * config.vehicle.length());
      distance += geometry::distance(c0.position, c1.position);
      // Red lights: the front crossing a stop line whose light is red, coming along its approach.
      for (const auto& line : traffic->signalLines()) {
        const auto& pts = line.line.points();
        bool crossed = false;
        for (std::size_t i = 0; i + 1 < pts.size() && !crossed; ++i) crossed = segmentsCross(front0, front1, pts[i], pts[i + 1]);
        if (!crossed) continue;
        const bool approaching = lastLanelet && std::find(line.approaches.begin(), line.approaches.end(), lastLanelet->id) != line.approaches.end();
        const auto colour = traffic->color(line.element, tk + dt);
        if (approaching && (colour == behaviors::SignalColor::Red || colour == behaviors::SignalColor::RedAmber)) {
          ++sum.redLightViolations;
          if (sum.violationDetails.size() < 20) {
            sum.violationDetails.push_back("tick " + std::to_string(ticks) + ": crossed the stop line of red light " + std::to_string(line.element));
          }
        }
      }
      // Collisions: each object the ego's footprint starts to overlap.
      const auto body1 = vehicle.footprint();
      std::set<Id> now;
      for (const auto& o : traffic->objects()) {
        if (!body1.overlaps({o.pose.position, o.pose.yaw, o.length, o.width})) continue;
        now.insert(o.id);
        if (!touching.count(o.id)) {
          ++sum.collisions;
          sum.collisionDetails.push_back(describe(tk + dt, o));
          sum.collisionEvents.push_back({tk + dt, o, c1, vehicle.state().speed});
        }
      }
      touching = std::move(now);
      view.pose = c1;
      view.speed = vehicle.state().speed;
    }
    time = t + config.decisionPeriod;
    if (geometry::distance(vehicle.centre().position, lastProgress) > 1.0) {
      lastProgress = vehicle.centre().position;
      lastProgressTime = time;
    }
    if (goalSince >= 0.0 && time - goalSince >= config.settleTime) {
      done = true;
      end = setup.parkingGoal ? "parked at the goal" : "stopped at the route's goal";
    } else if (time >= timeLimit) {
      done = true;
      end = "time limit";
    } else if (time - lastProgressTime > config.stuckTime && goalSince < 0.0) {
      done = true;
      end = "no progress for " + std::to_string(static_cast<int>(config.stuckTime)) + " s";
    }
    wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
};

Simulation::Simulation(DriveSetup setup, SimulationConfig config, std::unique_ptr<Scenario> scenario,
                       std::unique_ptr<PredictionModel> prediction)
    : impl_(std::make_unique<Impl>(std::move(setup), std::move(config), std::move(scenario), std::move(prediction))) {}
Simulation::~Simulation() = default;

void Simulation::setTraceSink(std::function<void(const std::string&)> sink) { impl_->sink = std::move(sink); }
void Simulation::tick() { impl_->tick(); }
bool Simulation::finished() const { return impl_->done; }

void Simulation::run(const std::function<void(const TickRecord&)>& progress) {
  while (!impl_->done) {
    impl_->tick();
    if (progress) progress(impl_->records.back());
  }
}

const std::vector<TickRecord>& Simulation::records() const { return impl_->records; }
const planners::Trajectory& Simulation::trajectory() const { return impl_->trajectory; }
const std::vector<LaneChangeEvent>& Simulation::laneChanges() const { return impl_->laneChanges; }
const std::vector<AgentTrack>& Simulation::agentTracks() const { return impl_->tracks; }
const DriveSetup& Simulation::setup() const { return impl_->setup; }
const SimulationConfig& Simulation::config() const { return impl_->config; }
const arbitration::GraphStructure& Simulation::structure() const { return impl_->graph->structure(); }
const behaviors::DrivingGraph& Simulation::graph() const { return *impl_->graph; }

Summary Simulation::summary() const {
  const auto& m = *impl_;
  Summary s = m.sum;
  s.map = m.setup.mapName;
  s.graph = m.config.graph == behaviors::GraphKind::Full ? "full" : "experiment";
  s.scenario = m.config.scenario;
  s.scenarioStatus = m.scenario ? m.scenario->status() : "";
  s.seed = m.config.seed;
  s.trafficVehicles = static_cast<int>(m.traffic->vehicleCount());
  s.pedestrians = static_cast<int>(m.traffic->pedestrianCount());
  s.routeLength = m.setup.route ? m.setup.route->length() : 0.0;
  s.distance = m.distance;
  s.simTime = m.time;
  s.wallTime = m.wall;
  s.realtimeFactor = m.wall > 0.0 ? m.time / m.wall : 0.0;
  s.ticks = m.ticks;
  s.goalReached = m.goalSince >= 0.0;
  s.end = m.done ? m.end : "running";
  s.laneChanges = static_cast<int>(m.laneChanges.size());
  if (s.minTtc == 0.0) s.minTtc = kInf;
  return s;
}

}  // namespace arbiter::simulation
