#include "arbiter/simulation/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>
#include <stdexcept>

namespace arbiter::simulation {

namespace {

using behaviors::ObjectType;
using geometry::LaneletRef;
constexpr double kPi = std::numbers::pi;
constexpr double k50 = 50.0 / 3.6;
constexpr Id kFirstScriptedId = 9001;

/// A lane as one polyline: the lanelet's centre and its straightest successors, `length` long,
/// with the arc length at which each lanelet begins (to name the lanelet at a point).
struct LanePath {
  geometry::Polyline line;
  std::vector<std::pair<double, LaneletRef>> lanelets;

  LaneletRef at(double s) const {
    LaneletRef ref = lanelets.front().second;
    for (const auto& [start, r] : lanelets) {
      if (start <= s) ref = r;
    }
    return ref;
  }
};

LanePath lanePath(const geometry::LaneletMap& map, LaneletRef start, double length) {
  LanePath path;
  std::vector<Point2> points;
  const auto* d = map.directed(start);
  double covered = 0.0;
  for (int guard = 0; d != nullptr && guard < 30 && covered < length; ++guard) {
    path.lanelets.emplace_back(covered, d->ref);
    for (const auto& p : d->centre.points()) {
      if (!points.empty() && geometry::distance(points.back(), p) < 1e-6) continue;
      points.push_back(p);
    }
    covered += d->centre.length();
    const geometry::DirectedLanelet* next = nullptr;
    double straightest = 1e9;
    for (const auto& s : d->successors) {
      const auto* n = map.directed(s);
      if (n == nullptr || !n->lanelet->vehicleAccess) continue;
      const double turn = std::abs(geometry::normalizeAngle(n->centre.headingAt(n->centre.length()) - n->centre.headingAt(0)));
      if (turn < straightest) {
        straightest = turn;
        next = n;
      }
    }
    d = next;
  }
  if (path.lanelets.empty()) throw std::logic_error("town scenario: no lanelet " + std::to_string(start.id));
  path.line = geometry::Polyline(std::move(points));
  return path;
}

/// The lane to the left of `ref` in the same direction (the town's multi-lane roads have one).
LaneletRef leftOf(const geometry::LaneletMap& map, LaneletRef ref) {
  const auto* d = map.directed(ref);
  if (d == nullptr || !d->leftNeighbour || !d->leftNeighbour->sameDirection) {
    throw std::logic_error("town scenario: lanelet " + std::to_string(ref.id) + " has no lane to its left");
  }
  return d->leftNeighbour->lanelet;
}

Pose2 onLane(const geometry::Polyline& lane, double s, double lateral) {
  const double h = lane.headingAt(s);
  return {lane.pointAt(s) + Point2{-std::sin(h), std::cos(h)} * lateral, h};
}

/// The ego's arc length along a lane, if it drives on or beside it (within 6 m, aligned).
std::optional<double> egoAlong(const geometry::Polyline& lane, const EgoView& ego) {
  if (lane.size() < 2) return std::nullopt;
  const auto p = lane.project(ego.pose.position);
  if (p.distance > 6.0) return std::nullopt;
  if (std::abs(geometry::normalizeAngle(lane.headingAt(p.s) - ego.pose.yaw)) > 0.8) return std::nullopt;
  return p.s;
}

/// A scripted road user moving along a lane: position s, lateral offset, speed and acceleration
/// changed by its script each step.
struct Actor {
  ObjectState state;
  geometry::Polyline lane;
  double s = 0.0;
  double lateral = 0.0;
  double yawOffset = 0.0;  ///< a pedestrian faces across the lane
  bool present = false;
  /// Advances the actor by dt (the script); called only while present.
  std::function<void(Actor&, double t, double dt, const EgoView&)> script;
  double lastTime = -1.0;
  double brakeFrom = 1e9;  ///< s: when a scripted driver starts braking
};

class TownScenario final : public Scenario {
 public:
  TownScenario(std::string name, std::function<void(TownScenario&, double t, const EgoView&)> trigger)
      : name_(std::move(name)), trigger_(std::move(trigger)) {}
  std::string name() const override { return name_; }
  std::vector<ObjectState> objects(double t, const EgoView& ego) override {
    trigger_(*this, t, ego);
    std::vector<ObjectState> out;
    for (auto& a : actors) {
      if (!a.present) continue;
      const double dt = a.lastTime < 0.0 ? 0.0 : t - a.lastTime;
      a.lastTime = t;
      if (a.script && dt > 0.0) a.script(a, t, dt, ego);
      if (a.lane.size() >= 2) {
        a.state.pose = onLane(a.lane, a.s, a.lateral);
        a.state.pose.yaw = geometry::normalizeAngle(a.state.pose.yaw + a.yawOffset);
      }
      out.push_back(a.state);
    }
    return out;
  }
  std::string status() const override { return status_; }

  std::vector<Actor> actors;
  bool triggered = false;
  double triggerTime = 0.0;
  void report(const std::string& text) { status_ = text; }

 private:
  std::string name_;
  std::function<void(TownScenario&, double, const EgoView&)> trigger_;
  std::string status_ = "not triggered";
};

ObjectState object(Id id, ObjectType type, double length, double width) {
  ObjectState o;
  o.id = id;
  o.type = type;
  o.length = length;
  o.width = width;
  return o;
}

template <typename... Args>
std::string format(const char* fmt, Args... args) {
  char buffer[200];
  std::snprintf(buffer, sizeof buffer, fmt, args...);
  return buffer;
}

// Where the scenarios happen: lane paths from the town's named places, and along them the ego's
// start, the event and the route's end (m of arc length).
LanePath aWest(const TownInfo& town, const geometry::LaneletMap& map, int lane) {
  return lanePath(map, {town.place(lane == 0 ? "A west lane 0 W-K1" : "A west lane 1 W-K1"), false}, 340.0);
}
constexpr double kPedestrianAt = 150.0;  // A west lane 0: where the pedestrian steps out
constexpr double kFollowerGap = 18.0;    // m between the follower's front and the ego's rear
constexpr double kGhostAt = 100.0;       // A west lane 0: where the ego's front is when the ghost appears
constexpr double kGhostGap = 15.0;       // m from the ego's front to the ghost's rear
constexpr double kBarrierAt = 150.0;     // A west lane 0: the barrier
LanePath wNorth(const TownInfo& town, const geometry::LaneletMap& map, int lane) {
  LaneletRef ref{town.place("W north lane 0 after the right turn"), false};
  for (int k = 0; k < lane; ++k) ref = leftOf(map, ref);
  return lanePath(map, ref, 300.0);
}
constexpr double kJamAt = 110.0;   // W north: the standing cars' centres
constexpr double kJamSeen = 11.0;  // m from the ego's front to their rear when they come into view
LanePath highwayRight(const TownInfo& town, const geometry::LaneletMap& map) {
  return lanePath(map, {town.place("highway east right lane"), false}, 1200.0);
}
LanePath highwayLeft(const TownInfo& town, const geometry::LaneletMap& map) {
  return lanePath(map, {town.place("highway east left lane"), false}, 1200.0);
}
constexpr double kCutInFrom = 300.0;  // highway: the cut-in happens once the ego is past this
LanePath eSouth(const TownInfo& town, const geometry::LaneletMap& map) {
  return lanePath(map, {town.place("E south lane 0 A-C"), false}, 320.0);
}

/// A pedestrian stepping out from the right kerb of A's lane 0, walking across at 1.5 m/s;
/// triggered when the ego's front is 25 m before it. With `follower`, a car follows the ego
/// 18 m behind at its speed (predicted at constant speed, it would run into an emergency stop;
/// it brakes at 6 m/s^2 one second after the pedestrian appears). With `truckBeside`, a truck
/// drives in the lane to the left beside the ego (evading is blocked).
std::unique_ptr<Scenario> steppingOut(const std::string& name, const TownInfo& town, const geometry::LaneletMap& map,
                                      bool follower, bool truckBeside) {
  const geometry::Polyline lane = aWest(town, map, 0).line;
  const geometry::Polyline left = aWest(town, map, 1).line;
  constexpr double kAhead = 25.0;  // m ahead of the ego's front when it steps out
  constexpr double kWalk = 1.5;    // m/s
  auto scenario = std::make_unique<TownScenario>(name, [=](TownScenario& sc, double t, const EgoView& ego) {
    const auto s = egoAlong(lane, ego);
    if (!s) return;
    if (truckBeside && !sc.actors[1].present) {
      // The truck drives beside the ego (its centre 2 m ahead of the ego's) from the start.
      auto& truck = sc.actors[1];
      truck.present = true;
      truck.s = left.project(ego.pose.position).s + 2.0;
      truck.state.speed = std::max(ego.speed, 8.0);
    }
    if (follower && !sc.actors[1].present) {
      auto& car = sc.actors[1];
      car.present = true;
      car.s = *s - 0.5 * ego.length - kFollowerGap - 0.5 * car.state.length;
      car.state.speed = ego.speed;
    }
    if (sc.triggered || *s + 0.5 * ego.length < kPedestrianAt - kAhead) return;
    sc.triggered = true;
    sc.triggerTime = t;
    if (follower) sc.actors[1].brakeFrom = t + 1.0;  // a driver's reaction time
    auto& p = sc.actors[0];
    p.present = true;
    p.s = kPedestrianAt;
    sc.report(format("a pedestrian steps out at %.1f s, %.1f m ahead of the ego's front", t, kPedestrianAt - *s - 0.5 * ego.length) +
              format(", the ego at %.1f m/s", ego.speed) + (truckBeside ? ", a truck beside it" : "") +
              (follower ? ", a car following 18 m behind" : ""));
  });
  Actor pedestrian;
  pedestrian.state = object(kFirstScriptedId, ObjectType::Pedestrian, 0.6, 0.6);
  pedestrian.lane = lane;
  pedestrian.lateral = -3.0;  // on the kerb, right of lane 0
  pedestrian.state.speed = kWalk;
  pedestrian.yawOffset = kPi / 2;
  pedestrian.script = [](Actor& a, double, double dt, const EgoView&) {
    // Walks to the left across the road, 15 m, then stands on the far side.
    if (a.lateral < 12.0) a.lateral += kWalk * dt;
    else a.state.speed = 0.0;
  };
  scenario->actors.push_back(std::move(pedestrian));
  if (follower) {
    Actor car;
    car.state = object(kFirstScriptedId + 2, ObjectType::Car, 4.5, 1.8);
    car.lane = lane;
    car.script = [](Actor& a, double t, double dt, const EgoView&) {
      const double v1 = t >= a.brakeFrom ? std::max(0.0, a.state.speed - 6.0 * dt) : a.state.speed;
      a.s += 0.5 * (a.state.speed + v1) * dt;
      a.state.acceleration = v1 < a.state.speed ? -6.0 : 0.0;
      a.state.speed = v1;
    };
    scenario->actors.push_back(std::move(car));
  }
  if (truckBeside) {
    Actor truck;
    truck.state = object(kFirstScriptedId + 1, ObjectType::Truck, 9.0, 2.5);
    truck.lane = left;
    truck.script = [](Actor& a, double, double dt, const EgoView&) { a.s += a.state.speed * dt; };
    scenario->actors.push_back(std::move(truck));
  }
  return scenario;
}

/// Three cars standing across W's three lanes (the tail of a jam), in view only once the ego's
/// front is kJamSeen before them: braking cannot stop the ego in time, and every evasion meets one
/// of them.
std::unique_ptr<Scenario> unavoidable(const TownInfo& town, const geometry::LaneletMap& map) {
  std::vector<geometry::Polyline> lanes;
  for (int k = 0; k < 3; ++k) lanes.push_back(wNorth(town, map, k).line);
  auto sc = std::make_unique<TownScenario>("unavoidable", [=](TownScenario& s, double t, const EgoView& ego) {
    if (s.triggered) return;
    const auto along = egoAlong(lanes[1], ego);
    const double rear = kJamAt - 0.5 * s.actors[1].state.length;
    if (!along || *along + 0.5 * ego.length < rear - kJamSeen) return;
    s.triggered = true;
    for (auto& a : s.actors) a.present = true;
    s.report(format("three cars standing across the lanes come into view at %.1f s, %.1f m ahead of the ego's front", t,
                    rear - *along - 0.5 * ego.length) +
             format(", the ego at %.1f m/s", ego.speed));
  });
  for (int k = 0; k < 3; ++k) {
    Actor car;
    car.state = object(kFirstScriptedId + k, ObjectType::Car, 4.5, 1.8);
    car.lane = lanes[static_cast<std::size_t>(k)];
    car.s = kJamAt;
    sc->actors.push_back(std::move(car));
  }
  return sc;
}

/// A ghost: a car reported standing in the ego's lane kGhostGap ahead for one decision period
/// (0.1 s) and then never again, as a perception error would. The simulator's snapshot reads
/// the objects of the step before each decision, so exactly one snapshot holds it.
std::unique_ptr<Scenario> falseAlarm(const TownInfo& town, const geometry::LaneletMap& map) {
  const geometry::Polyline lane = aWest(town, map, 0).line;
  constexpr double kLifetime = 0.1;  // s: the decision period of the drive
  auto sc = std::make_unique<TownScenario>("false-alarm", [=](TownScenario& s, double t, const EgoView& ego) {
    auto& ghost = s.actors[0];
    if (s.triggered) {
      if (ghost.present && t >= s.triggerTime + kLifetime - 1e-6) ghost.present = false;
      return;
    }
    const auto along = egoAlong(lane, ego);
    if (!along || *along + 0.5 * ego.length < kGhostAt) return;
    s.triggered = true;
    s.triggerTime = t;
    ghost.present = true;
    ghost.s = *along + 0.5 * ego.length + kGhostGap + 0.5 * ghost.state.length;
    s.report(format("a ghost car stands %.1f m ahead of the ego's front from %.2f s to %.2f s, the ego at %.1f m/s", kGhostGap, t,
                    t + kLifetime, ego.speed));
  });
  Actor ghost;
  ghost.state = object(kFirstScriptedId, ObjectType::Car, 4.5, 1.8);
  ghost.lane = lane;
  sc->actors.push_back(std::move(ghost));
  return sc;
}

std::unique_ptr<Scenario> cutIn(const TownInfo& town, const geometry::LaneletMap& map) {
  const geometry::Polyline right = highwayRight(town, map).line;
  const geometry::Polyline left = highwayLeft(town, map).line;
  auto sc = std::make_unique<TownScenario>("cut-in", [=](TownScenario& s, double t, const EgoView& ego) {
    if (s.triggered) return;
    const auto along = egoAlong(right, ego);
    if (!along || *along < kCutInFrom || ego.speed < 15.0) return;
    s.triggered = true;
    auto& car = s.actors[0];
    car.present = true;
    // 8 m bumper to bumper ahead of the ego, in the left lane, moving over into the ego's.
    car.s = *along + 0.5 * ego.length + 8.0 + 0.5 * car.state.length;
    car.lateral = right.project(left.pointAt(left.project(ego.pose.position).s)).lateral;
    car.state.speed = ego.speed - 15.0 / 3.6;
    s.report(format("a car cuts in at %.1f s, 8 m ahead, 15 km/h slower than the ego (%.1f m/s)", t, ego.speed));
  });
  Actor car;
  car.state = object(kFirstScriptedId, ObjectType::Car, 4.5, 1.8);
  car.lane = right;
  car.script = [](Actor& a, double, double dt, const EgoView&) {
    a.s += a.state.speed * dt;
    a.lateral = std::max(0.0, a.lateral - 3.75 / 1.5 * dt);  // across in 1.5 s
  };
  sc->actors.push_back(std::move(car));
  return sc;
}

std::unique_ptr<Scenario> blockedLane(const TownInfo& town, const geometry::LaneletMap& map) {
  auto sc = std::make_unique<TownScenario>("blocked-lane", [](TownScenario& s, double, const EgoView&) {
    if (s.triggered) return;
    s.triggered = true;
    s.actors[0].present = true;
    s.report(format("a barrier closes A's right lane at %.0f m (present from the start)", kBarrierAt));
  });
  Actor barrier;
  barrier.state = object(kFirstScriptedId, ObjectType::Static, 3.0, 3.0);
  barrier.lane = aWest(town, map, 0).line;
  barrier.s = kBarrierAt;
  sc->actors.push_back(std::move(barrier));
  return sc;
}

std::unique_ptr<Scenario> stalledCar(const TownInfo& town, const geometry::LaneletMap& map) {
  const geometry::Polyline lane = eSouth(town, map).line;
  auto sc = std::make_unique<TownScenario>("stalled-car", [=](TownScenario& s, double t, const EgoView& ego) {
    if (s.triggered) return;
    const auto along = egoAlong(lane, ego);
    if (!along || *along < 20.0) return;
    s.triggered = true;
    auto& car = s.actors[0];
    car.present = true;
    car.s = *along + 45.0;
    car.state.speed = std::max(ego.speed, 8.0);
    s.report(format("the car ahead brakes to a standstill from %.1f s, 45 m ahead of the ego", t));
  });
  Actor car;
  car.state = object(kFirstScriptedId, ObjectType::Car, 4.5, 1.8);
  car.lane = lane;
  car.script = [](Actor& a, double, double dt, const EgoView&) {
    // Brakes at 3 m/s^2 and stays.
    const double v1 = std::max(0.0, a.state.speed - 3.0 * dt);
    a.s += 0.5 * (a.state.speed + v1) * dt;
    a.state.acceleration = v1 > 0.0 ? -3.0 : 0.0;
    a.state.speed = v1;
  };
  sc->actors.push_back(std::move(car));
  return sc;
}

/// A drive along one lane path: from `from` at `speed` to the lanelet at `to`.
TownScenarioDrive along(const LanePath& path, double from, double to, double speed) {
  TownScenarioDrive d;
  d.via = {path.at(from), path.at(std::min(to, path.line.length() - 1.0))};
  d.start = onLane(path.line, from, 0.0);
  d.startSpeed = speed;
  return d;
}

}  // namespace

const std::vector<TownScenarioInfo>& townScenarios() {
  static const std::vector<TownScenarioInfo> list{
      // Each drive starts a few seconds before its event and lasts until the outcome is settled.
      {"evade-pedestrian", "A, 50 km/h: a pedestrian steps out 25 m ahead; a car follows", 8.0},
      {"evade-blocked", "the same without the follower, a truck beside the ego", 8.0},
      {"unavoidable", "W, 50 km/h: cars standing across all 3 lanes, seen 11 m ahead", 7.0},
      {"false-alarm", "A, 50 km/h: a ghost car 15 m ahead for one tick (0.1 s)", 6.0},
      {"cut-in", "highway, 100 km/h: a car cuts in 8 m ahead, 15 km/h slower", 6.0},
      {"blocked-lane", "A, 50 km/h: a barrier closes the ego's lane 110 m ahead", 14.0},
      {"stalled-car", "E, 50 km/h: the car 45 m ahead brakes to a standstill", 15.0},
  };
  return list;
}

const TownScenarioInfo* findTownScenario(const std::string& name) {
  for (const auto& s : townScenarios()) {
    if (s.name == name) return &s;
  }
  return nullptr;
}

std::vector<std::string> townScenarioNames() {
  std::vector<std::string> names;
  for (const auto& s : townScenarios()) names.push_back(s.name);
  return names;
}

std::string townScenarioList() {
  std::string text;
  for (const auto& s : townScenarios()) text += (text.empty() ? "" : ", ") + s.name;
  return text;
}

std::optional<TownScenarioDrive> townScenarioDrive(const std::string& name, const TownInfo& town,
                                                   const geometry::LaneletMap& map) {
  // At the road's speed (the limits: A, W and E 50, the highway 100 km/h).
  if (name == "evade-pedestrian" || name == "evade-blocked") return along(aWest(town, map, 0), 90.0, 300.0, k50);
  if (name == "unavoidable") return along(wNorth(town, map, 1), 50.0, 250.0, k50);
  if (name == "false-alarm") return along(aWest(town, map, 0), 60.0, 300.0, k50);
  if (name == "cut-in") return along(highwayRight(town, map), 270.0, 700.0, 100.0 / 3.6);
  if (name == "blocked-lane") return along(aWest(town, map, 0), 40.0, 300.0, k50);
  if (name == "stalled-car") return along(eSouth(town, map), 2.0, 300.0, k50);
  return std::nullopt;
}

std::unique_ptr<Scenario> makeTownScenario(const std::string& name, const TownInfo& town,
                                           std::shared_ptr<const behaviors::DrivingMap> drivingMap) {
  const auto& map = drivingMap->map();
  if (name == "evade-pedestrian") return steppingOut(name, town, map, true, false);
  if (name == "evade-blocked") return steppingOut(name, town, map, false, true);
  if (name == "unavoidable") return unavoidable(town, map);
  if (name == "false-alarm") return falseAlarm(town, map);
  if (name == "cut-in") return cutIn(town, map);
  if (name == "blocked-lane") return blockedLane(town, map);
  if (name == "stalled-car") return stalledCar(town, map);
  return nullptr;
}

// ---------------------------------------------------------------------------------------------
// CommonRoad

namespace {

class Recorded final : public Scenario {
 public:
  explicit Recorded(const geometry::Scenario& s) : dt_(s.timeStep), file_(s.file) {
    for (const auto& o : s.obstacles) {
      Track t;
      t.state.id = o.id;
      t.state.type = behaviors::objectTypeFromString(o.type).value_or(ObjectType::Car);
      if (!o.dynamic) t.state.type = ObjectType::Static;
      switch (o.shape.kind) {
        case geometry::Shape::Kind::Rectangle:
          t.state.length = o.shape.length;
          t.state.width = o.shape.width;
          break;
        case geometry::Shape::Kind::Circle:
          t.state.length = t.state.width = 2.0 * o.shape.radius;
          break;
        case geometry::Shape::Kind::Polygon: {
          geometry::BoundingBox b;
          for (const auto& v : o.shape.vertices) b.extend(v);
          t.state.length = std::max(0.5, b.max.x - b.min.x);
          t.state.width = std::max(0.5, b.max.y - b.min.y);
          break;
        }
      }
      t.states.push_back(o.initial);
      for (const auto& st : o.trajectory) t.states.push_back(st);
      t.dynamic = o.dynamic;
      tracks_.push_back(std::move(t));
    }
  }
  std::string name() const override { return "recorded obstacles of " + file_; }
  std::vector<ObjectState> objects(double t, const EgoView&) override {
    std::vector<ObjectState> out;
    for (const auto& tr : tracks_) {
      const double t0 = tr.states.front().timeStep * dt_;
      const double t1 = tr.states.back().timeStep * dt_;
      if (tr.dynamic && (t < t0 - 1e-9 || t > t1 + 1e-9)) continue;
      ObjectState o = tr.state;
      std::size_t i = 0;
      while (i + 1 < tr.states.size() && tr.states[i + 1].timeStep * dt_ <= t) ++i;
      const auto& a = tr.states[i];
      if (i + 1 < tr.states.size() && tr.dynamic) {
        const auto& b = tr.states[i + 1];
        const double u = std::clamp((t - a.timeStep * dt_) / ((b.timeStep - a.timeStep) * dt_), 0.0, 1.0);
        o.pose = {geometry::lerp(a.position, b.position, u),
                  a.orientation + u * geometry::normalizeAngle(b.orientation - a.orientation)};
        o.speed = a.velocity + u * (b.velocity - a.velocity);
      } else {
        o.pose = {a.position, a.orientation};
        o.speed = tr.dynamic ? a.velocity : 0.0;
      }
      o.acceleration = a.acceleration;
      if (tr.dynamic) {
        for (std::size_t k = i + 1; k < tr.states.size(); ++k) {
          const auto& st = tr.states[k];
          o.knownFuture.push_back({st.timeStep * dt_, {st.position, st.orientation}, st.velocity});
        }
      }
      out.push_back(std::move(o));
    }
    return out;
  }
  std::string status() const override { return std::to_string(tracks_.size()) + " recorded obstacles replayed"; }

 private:
  struct Track {
    ObjectState state;
    std::vector<geometry::ObstacleState> states;
    bool dynamic = true;
  };
  double dt_;
  std::string file_;
  std::vector<Track> tracks_;
};

}  // namespace

std::unique_ptr<Scenario> recordedObstacles(const geometry::Scenario& scenario) { return std::make_unique<Recorded>(scenario); }

}  // namespace arbiter::simulation
