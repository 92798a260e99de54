#include "arbiter/simulation/scenario.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <numbers>

namespace arbiter::simulation {

namespace {

using behaviors::ObjectType;
constexpr double kPi = std::numbers::pi;
constexpr Id kFirstScriptedId = 9001;

/// A lane as one polyline: the lanelet's centre and its straightest successors, `length` long.
geometry::Polyline lanePath(const geometry::LaneletMap& map, Id start, double length) {
  std::vector<Point2> points;
  const auto* d = map.directed({start, false});
  double covered = 0.0;
  for (int guard = 0; d != nullptr && guard < 30 && covered < length; ++guard) {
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
  return geometry::Polyline(std::move(points));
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

/// A pedestrian stepping out from the right kerb of `lane` at s, walking across at 1.5 m/s;
/// triggered when the ego's front is `ahead` metres before it.
std::unique_ptr<Scenario> steppingOut(const std::string& name, const TownInfo& town, const geometry::LaneletMap& map,
                                      bool truckBeside) {
  const geometry::Polyline lane = lanePath(map, town.place("A west lane 0 W-K1"), 340.0);
  const geometry::Polyline left = lanePath(map, town.place("A west lane 1 W-K1"), 340.0);
  constexpr double kAt = 150.0;     // m along the lane
  constexpr double kAhead = 25.0;   // m ahead of the ego's front when it steps out
  constexpr double kWalk = 1.5;     // m/s
  auto scenario = std::make_unique<TownScenario>(name, [=](TownScenario& sc, double t, const EgoView& ego) {
    const auto s = egoAlong(lane, ego);
    if (!s) return;
    if (truckBeside && !sc.actors[1].present && *s >= kAt - 150.0) {
      // The truck drives beside the ego from well before the pedestrian appears.
      auto& truck = sc.actors[1];
      truck.present = true;
      truck.s = left.project(ego.pose.position).s + 2.0;
      truck.state.speed = std::max(ego.speed, 8.0);
    }
    if (sc.triggered || *s + 0.5 * ego.length < kAt - kAhead) return;
    sc.triggered = true;
    auto& p = sc.actors[0];
    p.present = true;
    p.s = kAt;
    sc.report(format("a pedestrian steps out at %.1f s, %.1f m ahead of the ego's front", t, kAt - *s - 0.5 * ego.length) +
              format(", the ego at %.1f m/s", ego.speed) + (truckBeside ? ", a truck beside it" : ""));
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
  if (truckBeside) {
    Actor truck;
    truck.state = object(kFirstScriptedId + 1, ObjectType::Truck, 9.0, 2.5);
    truck.lane = left;
    truck.script = [](Actor& a, double, double dt, const EgoView&) { a.s += a.state.speed * dt; };
    scenario->actors.push_back(std::move(truck));
  }
  return scenario;
}

}  // namespace

std::vector<std::string> townScenarioNames() {
  return {"evade-pedestrian", "evade-blocked", "cut-in", "blocked-lane", "stalled-car"};
}

std::unique_ptr<Scenario> makeTownScenario(const std::string& name, const TownInfo& town,
                                           std::shared_ptr<const behaviors::DrivingMap> drivingMap) {
  const auto& map = drivingMap->map();
  if (name == "evade-pedestrian") return steppingOut(name, town, map, false);
  if (name == "evade-blocked") return steppingOut(name, town, map, true);
  if (name == "cut-in") {
    const geometry::Polyline right = lanePath(map, town.place("highway east right lane"), 1200.0);
    const geometry::Polyline left = lanePath(map, town.place("highway east left lane"), 1200.0);
    auto sc = std::make_unique<TownScenario>(name, [=](TownScenario& s, double t, const EgoView& ego) {
      if (s.triggered) return;
      const auto along = egoAlong(right, ego);
      if (!along || *along < 300.0 || ego.speed < 15.0) return;
      s.triggered = true;
      auto& car = s.actors[0];
      car.present = true;
      // 8 m bumper to bumper ahead of the ego, in the left lane, moving over into the ego's.
      car.s = *along + 0.5 * ego.length + 8.0 + 0.5 * car.state.length;
      car.lateral = right.project(left.pointAt(left.project(ego.pose.position).s)).lateral;
      car.state.speed = ego.speed - 15.0 / 3.6;
      s.report(format("a car cuts in at %.1f s, 8 m ahead, 15 km/h slower than the ego", t));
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
  if (name == "blocked-lane") {
    const geometry::Polyline lane = lanePath(map, town.place("A west lane 0 W-K1"), 340.0);
    auto sc = std::make_unique<TownScenario>(name, [](TownScenario& s, double, const EgoView&) {
      if (s.triggered) return;
      s.triggered = true;
      s.actors[0].present = true;
      s.report("a barrier closes A's right lane 150 m after K1 (present from the start)");
    });
    Actor barrier;
    barrier.state = object(kFirstScriptedId, ObjectType::Static, 3.0, 3.0);
    barrier.lane = lane;
    barrier.s = 150.0;
    sc->actors.push_back(std::move(barrier));
    return sc;
  }
  if (name == "stalled-car") {
    const geometry::Polyline lane = lanePath(map, town.place("E south lane 0 A-C"), 320.0);
    auto sc = std::make_unique<TownScenario>(name, [=](TownScenario& s, double t, const EgoView& ego) {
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
