#include "arbiter/simulation/traffic.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

#include "arbiter/simulation/random.hpp"
#include "traffic_network.hpp"

namespace arbiter::simulation {

namespace {

using behaviors::ObjectType;
using behaviors::SignalColor;
using detail::Conflict;
using detail::LaneNode;
using detail::Network;
constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr Id kFirstVehicleId = 1001;
constexpr Id kFirstPedestrianId = 5001;
constexpr double kKerbStand = 0.6;  ///< m beyond a crosswalk's end where pedestrians wait

enum class Kind { Vehicle, Ego, External, Pedestrian };

/// Someone on a node: where along it, how fast along it, how long.
struct Occupant {
  Kind kind = Kind::Vehicle;
  int index = -1;  ///< vehicle, external or pedestrian index (-1: the ego)
  double s = 0.0;
  double speed = 0.0;
  double length = 0.0;
};

struct Leader {
  double gap = kInf;
  double speed = 0.0;
};

}  // namespace

struct Traffic::Impl {
  struct Vehicle {
    Id id = 0;
    ObjectType type = ObjectType::Car;
    double length = 4.5, width = 1.8;
    double factor = 1.0;      ///< desired speed / limit
    std::vector<int> path;    ///< path[0]: the current node
    double s = 0.0, speed = 0.0, accel = 0.0;
    double lateral = 0.0, lateral0 = 0.0, changeTime = -1.0;  ///< changing while changeTime >= 0
    double nextMobil = 0.0;
    double stoppedFor = 0.0;
    double escapeUntil = -1.0;
    Random rng;
    bool recorded = false;  ///< a recorded road user (RecordedVehicle): leaves at its road's end
    std::vector<int> plan;  ///< recorded: the nodes its recording passes, in order
    double appearAt = 0.0;
  };
  struct Pedestrian {
    Id id = 0;
    int crosswalk = -1;
    int dir = 1;
    double u = 0.0, speed = 1.3;
    enum class State { Waiting, Crossing, Away } state = State::Away;
    double timer = 0.0;   ///< Away: until it reappears; Waiting: how long it waited
  };

  Impl(std::shared_ptr<const behaviors::DrivingMap> m, TrafficParameters params, std::uint64_t seed)
      : map(std::move(m)), net(map->map()), p(params), rng(seed) {
    occupancy.resize(net.nodes().size());
    for (const auto& e : map->map().regulatoryElements()) {
      if (e.kind != geometry::RegulatoryElement::Kind::TrafficLight) continue;
      SignalLine sl;
      sl.element = e.id;
      if (const auto it = e.members.find("ref_line"); it != e.members.end() && !it->second.empty()) {
        if (const auto* l = map->map().lineString(it->second.front())) sl.line = l->polyline;
      }
      for (const auto& l : map->map().lanelets()) {
        if (std::find(l.regulatoryElements.begin(), l.regulatoryElements.end(), e.id) != l.regulatoryElements.end()) {
          sl.approaches.push_back(l.id);
        }
      }
      if (!sl.line.empty()) signalLines.push_back(std::move(sl));
    }
  }

  std::shared_ptr<const behaviors::DrivingMap> map;
  Network net;
  TrafficParameters p;
  Random rng;
  std::vector<Vehicle> vehicles;
  std::vector<Vehicle> arrivals;  ///< recorded vehicles that have not appeared yet
  std::vector<Pedestrian> pedestrians;
  std::vector<ObjectState> external;
  std::vector<std::vector<Occupant>> occupancy;
  std::vector<SignalLine> signalLines;
  EgoView ego;
  std::vector<int> egoAhead;
  double now = 0.0;

  const LaneNode& node(int i) const { return net.node(i); }

  // ----- signals ---------------------------------------------------------------------------

  SignalColor colorAt(Id element, double t) const {
    const int g = net.groupOf(element);
    if (g < 0) return SignalColor::Off;  // no phase plan (the element has no position): dark
    const auto& group = net.groups()[static_cast<std::size_t>(g)];
    const auto& st = p.signals;
    const double period = st.green + st.amber + st.allRed;
    const auto n = static_cast<double>(group.elements.size());
    const double cycle = n * period + st.pedestrian;
    double tau = std::fmod(t + group.offset, cycle);
    if (tau < 0) tau += cycle;
    const auto it = std::find(group.elements.begin(), group.elements.end(), element);
    const double start = period * static_cast<double>(it - group.elements.begin());
    if (tau >= start && tau < start + st.green) return SignalColor::Green;
    if (tau >= start + st.green && tau < start + st.green + st.amber) return SignalColor::Amber;
    double before = start - tau;
    if (before < 0) before += cycle;
    if (before > 0 && before <= st.redAmber) return SignalColor::RedAmber;
    return SignalColor::Red;
  }

  /// Seconds of pedestrian phase left at group g (0: not in it).
  double pedestrianPhaseLeft(int g, double t) const {
    const auto& group = net.groups()[static_cast<std::size_t>(g)];
    const auto& st = p.signals;
    const double period = st.green + st.amber + st.allRed;
    const double walk0 = static_cast<double>(group.elements.size()) * period;
    const double cycle = walk0 + st.pedestrian;
    double tau = std::fmod(t + group.offset, cycle);
    if (tau < 0) tau += cycle;
    return tau >= walk0 ? cycle - tau : 0.0;
  }

  // ----- geometry of road users ------------------------------------------------------------

  Pose2 poseOf(const Vehicle& v) const {
    const auto& c = node(v.path.front()).lanelet->centre;
    const double h = c.headingAt(v.s);
    Pose2 pose{c.pointAt(v.s) + Point2{-std::sin(h), std::cos(h)} * v.lateral, h};
    if (v.changeTime >= 0.0) {
      const double tau = std::clamp(v.changeTime / p.laneChangeDuration, 0.0, 1.0);
      const double rate = -v.lateral0 * kPi / (2.0 * p.laneChangeDuration) * std::sin(kPi * tau);
      pose.yaw = geometry::normalizeAngle(h + std::atan2(rate, std::max(v.speed, 0.5)));
    }
    return pose;
  }

  Pose2 poseOf(const Pedestrian& w) const {
    const auto& c = net.crosswalks()[static_cast<std::size_t>(w.crosswalk)].centre;
    const double h = c.headingAt(w.u) + (w.dir < 0 ? kPi : 0.0);
    // Beyond the crosswalk's ends (a pedestrian waiting on the kerb): along the end segments.
    const double L = c.length();
    const double beyond = w.u < 0.0 ? w.u : (w.u > L ? w.u - L : 0.0);
    const double endHeading = c.headingAt(std::clamp(w.u, 0.0, L));
    const Point2 at = c.pointAt(w.u) + Point2{std::cos(endHeading), std::sin(endHeading)} * beyond;
    return {at, geometry::normalizeAngle(h)};
  }

  /// Arc length of p along c, extended beyond both ends along the end segments: an obstacle
  /// whose corner reaches into a lanelet that begins ahead of its centre sits at s < 0 there,
  /// not at the start (a standing ego 1 m before a crossing was "on" the junction's lanelets).
  static double signedArcLength(const geometry::Polyline& c, Point2 p) {
    const auto proj = c.project(p);
    if (c.size() < 2) return proj.s;
    if (proj.s <= 0.0) {
      const double h = c.headingAt(0.0);
      return std::cos(h) * (p.x - c.front().x) + std::sin(h) * (p.y - c.front().y);
    }
    if (proj.s >= c.length()) {
      const double h = c.headingAt(c.length());
      return c.length() + std::cos(h) * (p.x - c.back().x) + std::sin(h) * (p.y - c.back().y);
    }
    return proj.s;
  }

  /// Registers a box-shaped obstacle on every node under its corners or centre.
  void registerObstacle(Kind kind, int index, const Pose2& pose, double length, double width, double speed) {
    const geometry::OrientedBox box{pose.position, pose.yaw, length, width};
    std::vector<Point2> probes{pose.position};
    for (const auto& c : box.corners()) probes.push_back(c);
    std::vector<int> seen;
    for (const auto& q : probes) {
      for (const Id id : map->locator().containing(q)) {
        for (const bool inverted : {false, true}) {
          const int n = net.index({id, inverted});
          if (n < 0 || std::find(seen.begin(), seen.end(), n) != seen.end()) continue;
          seen.push_back(n);
          const auto& c = node(n).lanelet->centre;
          const double s = signedArcLength(c, pose.position);
          const double along = speed * std::cos(geometry::normalizeAngle(pose.yaw - c.headingAt(s)));
          occupancy[static_cast<std::size_t>(n)].push_back({kind, index, s, along, length});
        }
      }
    }
  }

  void rebuildOccupancy() {
    for (auto& o : occupancy) o.clear();
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      const auto& v = vehicles[i];
      if (v.path.empty()) continue;
      const int n = v.path.front();
      occupancy[static_cast<std::size_t>(n)].push_back({Kind::Vehicle, static_cast<int>(i), v.s, v.speed, v.length});
      // Half across during a lane change: also on the lane it comes from.
      const int side = v.lateral > 1.0 ? node(n).left : (v.lateral < -1.0 ? node(n).right : -1);
      if (side >= 0) {
        const double s = node(side).lanelet->centre.project(poseOf(v).position).s;
        occupancy[static_cast<std::size_t>(side)].push_back({Kind::Vehicle, static_cast<int>(i), s, v.speed, v.length});
      }
    }
    registerObstacle(Kind::Ego, -1, ego.pose, ego.length, ego.width, ego.speed);
    for (std::size_t i = 0; i < external.size(); ++i) {
      registerObstacle(Kind::External, static_cast<int>(i), external[i].pose, external[i].length, external[i].width,
                       external[i].speed);
    }
    for (std::size_t i = 0; i < pedestrians.size(); ++i) {
      if (pedestrians[i].state != Pedestrian::State::Crossing) continue;
      registerObstacle(Kind::Pedestrian, static_cast<int>(i), poseOf(pedestrians[i]), 0.6, 0.6, 0.0);
    }
  }

  // ----- paths -----------------------------------------------------------------------------

  double remaining(const Vehicle& v) const {
    double r = node(v.path.front()).length - v.s;
    for (std::size_t k = 1; k < v.path.size(); ++k) r += node(v.path[k]).length;
    return r;
  }

  void extend(Vehicle& v) {
    while (remaining(v) < p.lookAhead && v.path.size() < 40) {
      const auto& succ = node(v.path.back()).successors;
      if (succ.empty()) return;
      if (v.recorded) {
        // Along its recording where it goes on: the planned node after the last one of the path.
        const auto at = std::find(v.plan.begin(), v.plan.end(), v.path.back());
        if (at != v.plan.end() && at + 1 != v.plan.end() && std::find(succ.begin(), succ.end(), *(at + 1)) != succ.end()) {
          v.path.push_back(*(at + 1));
          continue;
        }
      }
      double total = 0.0;
      for (const int s : succ) total += std::abs(node(s).turn) < 0.35 ? p.straightWeight : 1.0;
      double pick = v.rng.uniform() * total;
      int chosen = succ.back();
      for (const int s : succ) {
        pick -= std::abs(node(s).turn) < 0.35 ? p.straightWeight : 1.0;
        if (pick < 0) {
          chosen = s;
          break;
        }
      }
      v.path.push_back(chosen);
    }
  }

  // ----- spawning --------------------------------------------------------------------------

  bool freeSpot(int n, double s, double clearance) const {
    for (const auto& o : occupancy[static_cast<std::size_t>(n)]) {
      if (std::abs(o.s - s) < clearance) return false;
    }
    for (const auto& v : vehicles) {
      if (v.path.empty()) continue;
      const auto a = poseOf(v).position;
      if (geometry::distance(a, node(n).lanelet->centre.pointAt(s)) < clearance) return false;
    }
    return true;
  }

  bool place(Vehicle& v, double minEgoDistance) {
    const auto& nodes = net.nodes();
    for (int attempt = 0; attempt < 400; ++attempt) {
      const int n = static_cast<int>(rng.index(nodes.size()));
      const auto& nd = node(n);
      if (!nd.conflicts.empty() || nd.length < 20.0 || nd.successors.empty()) continue;
      const double s = rng.uniform(5.0, nd.length - 5.0);
      const Point2 at = nd.lanelet->centre.pointAt(s);
      if (geometry::distance(at, ego.pose.position) < minEgoDistance) continue;
      if (std::find(egoAhead.begin(), egoAhead.end(), n) != egoAhead.end() &&
          geometry::distance(at, ego.pose.position) < 2.0 * minEgoDistance) {
        continue;  // not right in the ego's way
      }
      if (!freeSpot(n, s, 20.0)) continue;
      v.path = {n};
      v.s = s;
      v.lateral = v.lateral0 = 0.0;
      v.changeTime = -1.0;
      v.speed = 0.6 * nd.speedLimit * v.factor;
      v.accel = 0.0;
      v.stoppedFor = 0.0;
      v.escapeUntil = -1.0;
      v.nextMobil = now + v.rng.uniform(0.0, p.mobilInterval);
      extend(v);
      return true;
    }
    return false;
  }

  Vehicle makeVehicle(Id id) {
    Vehicle v;
    v.id = id;
    v.rng = rng.fork(static_cast<std::uint64_t>(id));
    if (v.rng.uniform() < p.truckShare) {
      v.type = ObjectType::Truck;
      v.length = 9.0;
      v.width = 2.5;
      v.factor = 0.85;
    } else {
      v.factor = v.rng.uniform(1.0 - p.speedFactorSpread, 1.0 + p.speedFactorSpread);
    }
    return v;
  }

  void placePedestrian(Pedestrian& w) {
    const auto& cws = net.crosswalks();
    if (cws.empty()) {
      w.state = Pedestrian::State::Away;
      w.timer = 1e9;
      return;
    }
    w.crosswalk = static_cast<int>(rng.index(cws.size()));
    w.dir = rng.uniform() < 0.5 ? 1 : -1;
    const double L = cws[static_cast<std::size_t>(w.crosswalk)].centre.length();
    // Waiting on the kerb, just beyond the crosswalk's end: not in a lane (a waiting pedestrian
    // 0.75 m inside the end overlapped a turning lane's corridor and stopped the ego there).
    w.u = w.dir > 0 ? -kKerbStand : L + kKerbStand;
    w.speed = p.pedestrianSpeed + rng.uniform(-p.pedestrianSpeedSpread, p.pedestrianSpeedSpread);
    w.state = Pedestrian::State::Waiting;
    w.timer = 0.0;
  }

  // ----- driving ---------------------------------------------------------------------------

  double desiredSpeed(const Vehicle& v) const {
    // The limit times the driver's factor, lowered ahead of curves and lower limits so that the
    // IDM's free term brakes in time (comfortably, 1.5 m/s^2).
    double v0 = kInf;
    double d = -v.s;
    for (std::size_t k = 0; k < v.path.size() && d < 80.0; ++k) {
      const auto& n = node(v.path[k]);
      const double curve = std::sqrt(p.comfortLateralAcceleration / std::max(n.maxCurvature, 1e-4));
      const double target = std::min(n.speedLimit * v.factor, curve);
      v0 = std::min(v0, std::sqrt(target * target + 2.0 * 1.5 * std::max(0.0, d)));
      d += n.length;
    }
    return std::max(v0, 1.0);
  }

  /// The nearest occupant ahead along the path (excluding the vehicle itself).
  Leader leaderAlong(const std::vector<int>& path, double s, double length, int self, double maxDistance) const {
    Leader best;
    double d = -s;
    for (std::size_t k = 0; k < path.size() && d < maxDistance; ++k) {
      const int n = path[k];
      for (const auto& o : occupancy[static_cast<std::size_t>(n)]) {
        if (o.kind == Kind::Vehicle && o.index == self) continue;
        if (k == 0 && o.s <= s + 1e-6) continue;
        const double gap = d + o.s - 0.5 * (length + o.length);
        if (gap < best.gap) best = {gap, o.speed};
      }
      if (std::isfinite(best.gap)) break;
      d += node(n).length;
    }
    return best;
  }

  /// The nearest vehicle (or the ego) behind arc length s on node n, through first predecessors.
  struct Follower {
    double gap = kInf;
    double speed = 0.0;
    int vehicle = -1;  ///< -1: none or not a traffic vehicle
    bool exists = false;
  };
  Follower followerOn(int n, double s, double length) const {
    Follower best;
    double d = s;
    for (int guard = 0; guard < 4 && n >= 0 && d < 80.0; ++guard) {
      for (const auto& o : occupancy[static_cast<std::size_t>(n)]) {
        const double behind = guard == 0 ? s - o.s : d - o.s;
        if (guard == 0 && o.s >= s) continue;
        const double gap = behind - 0.5 * (length + o.length);
        if (gap < best.gap) best = {gap, o.speed, o.kind == Kind::Vehicle ? o.index : -1, true};
      }
      if (best.exists) break;
      const auto& preds = node(n).predecessors;
      n = preds.empty() ? -1 : preds.front();
      if (n >= 0) d += node(n).length;
    }
    return best;
  }

  double accelerationBehind(const Vehicle& v, double v0, const Leader& l) const {
    return idmAcceleration(vehicleIdm(v), v.speed, v0, l.gap, l.speed);
  }
  IdmParameters vehicleIdm(const Vehicle& v) const {
    IdmParameters q = p.idm;
    if (v.type == ObjectType::Truck) q.maxAcceleration = 0.7;
    return q;
  }

  /// Users of node j and its approaches that reach conflict zone [o0, o1] on j: the smallest
  /// arrival time (0 when inside) and whether someone is inside.
  struct ZoneUse {
    bool inside = false;
    double arrival = kInf;
    bool egoArrives = false;  ///< the ego is among those arriving first
    Id firstId = std::numeric_limits<Id>::max();
  };
  /// `movingOnly`: occupants standing (below 0.5 m/s) do not count.
  ZoneUse zoneUse(int j, double o0, double o1, int self, bool movingOnly = false) const {
    ZoneUse use;
    auto consider = [&](const Occupant& o, double distanceToZone, double passedAfter) {
      if (o.kind == Kind::Vehicle && o.index == self) return;
      if (o.kind == Kind::Pedestrian) return;
      if (movingOnly && std::abs(o.speed) < 0.5) return;
      const double front = distanceToZone - 0.5 * o.length;
      if (front <= 0.0) {
        if (passedAfter + 0.5 * o.length < 0.0) return;  // the rear has left the zone
        use.inside = true;
        use.arrival = 0.0;
        use.egoArrives = use.egoArrives || o.kind == Kind::Ego;
        return;
      }
      const double arrival = o.speed > 0.5 ? front / o.speed : (front < 2.0 ? 3.0 : kInf);
      const Id id = o.kind == Kind::Vehicle ? vehicles[static_cast<std::size_t>(o.index)].id : 0;
      if (arrival < use.arrival || (arrival == use.arrival && id < use.firstId)) {
        use.arrival = arrival;
        use.firstId = id;
        use.egoArrives = o.kind != Kind::Vehicle;
      }
    };
    for (const auto& o : occupancy[static_cast<std::size_t>(j)]) consider(o, o0 - o.s, o1 - o.s);
    // Approaches: predecessors of j whose occupants will enter j (up to two steps back).
    std::vector<std::pair<int, double>> frontier{{j, 0.0}};
    for (int level = 0; level < 2; ++level) {
      std::vector<std::pair<int, double>> next;
      for (const auto& [n, before] : frontier) {
        for (const int pr : node(n).predecessors) {
          const double offset = before + node(pr).length;
          if (offset > 70.0 + node(pr).length) continue;
          for (const auto& o : occupancy[static_cast<std::size_t>(pr)]) {
            bool enters = false;
            if (o.kind == Kind::Vehicle) {
              const auto& path = vehicles[static_cast<std::size_t>(o.index)].path;
              enters = std::find(path.begin(), path.begin() + std::min<std::ptrdiff_t>(4, static_cast<std::ptrdiff_t>(path.size())), j) !=
                       path.begin() + std::min<std::ptrdiff_t>(4, static_cast<std::ptrdiff_t>(path.size()));
            } else if (o.kind == Kind::Ego) {
              enters = std::find(egoAhead.begin(), egoAhead.end(), j) != egoAhead.end();
            }
            if (!enters) continue;
            const double toZone = (offset - o.s) + o0;
            consider(o, toZone, toZone + (o1 - o0));
          }
          if (level == 0 && node(pr).length < 40.0) next.emplace_back(pr, offset);
        }
      }
      frontier = std::move(next);
    }
    return use;
  }

  /// Virtual stops ahead of vehicle i: red lights, right of way, crosswalks, the lane's end.
  std::vector<double> stopsFor(int i) const {
    const auto& v = vehicles[static_cast<std::size_t>(i)];
    std::vector<double> stops;  // distance of the stop point ahead of the vehicle's centre
    const double front = 0.5 * v.length;
    double d = -v.s;
    const double brake = v.speed * v.speed / (2.0 * 3.0);
    const bool escaping = now < v.escapeUntil;
    for (std::size_t k = 0; k < v.path.size() && d < 80.0; ++k) {
      const int n = v.path[k];
      const auto& nd = node(n);
      // Traffic light at the end of an approach.
      if (nd.light != 0 && d + nd.length - front > -0.5) {
        const auto c = colorAt(nd.light, now);
        const double toLine = d + nd.length - front;
        if (c == SignalColor::Red || c == SignalColor::RedAmber || c == SignalColor::Unknown ||
            (c == SignalColor::Amber && toLine > brake)) {
          stops.push_back(d + nd.length);
        }
      }
      // Conflict zones.
      for (const Conflict& c : nd.conflicts) {
        const double zs = d + c.s0, ze = d + c.s1;
        if (zs - front < 0.0 || ze > 70.0) continue;  // entered already (keep going) or far
        const ZoneUse use = zoneUse(c.other, c.o0, c.o1, i);
        const double toClear = ze + front;
        const double clearTime = v.speed > 3.0 ? toClear / v.speed : std::sqrt(2.0 * toClear / 1.0);
        const double arrive = v.speed > 0.5 ? (zs - front) / v.speed : kInf;
        bool blocked = use.inside;
        if (!blocked) {
          if (c.yield > 0) {
            blocked = use.arrival < std::max(p.acceptedGap, clearTime + 1.5);
            if (escaping && use.arrival > 2.0) blocked = false;
          } else if (c.yield < 0) {
            // With right of way, it still lets the ego (or a scripted object) go first when
            // that is already on its way in.
            blocked = use.egoArrives && use.arrival < arrive && use.arrival < 2.5;
          } else {
            blocked = use.arrival < arrive - 0.3 || (std::abs(use.arrival - arrive) <= 0.3 && use.firstId < v.id);
            blocked = blocked && use.arrival < 6.0;
          }
        }
        if (blocked) {
          // Stop at the junction's entry when still before it, else before the zone.
          const double at = (k > 0 && d - front > 0.5) ? d - 0.5 : zs - 1.0;
          stops.push_back(at);
        }
      }
      // Crosswalks with a pedestrian on or entering the lane.
      for (const auto& cc : nd.crosswalks) {
        const double at = d + cc.s;
        if (at - front < 0.5 || at > 50.0) continue;
        for (const auto& w : pedestrians) {
          if (w.crosswalk != cc.crosswalk || w.state != Pedestrian::State::Crossing) continue;
          const double ahead = (cc.u - w.u) * w.dir;  // > 0: still walking towards this lane
          if (std::abs(w.u - cc.u) < 0.5 * nd.width + 1.5 || (ahead > 0.0 && ahead < w.speed * 2.5 + 0.5 * nd.width)) {
            stops.push_back(at - 3.0);
            break;
          }
        }
      }
      d += nd.length;
    }
    // The end of a lane that leads nowhere (an acceleration lane): stop before it.
    if (node(v.path.back()).successors.empty()) stops.push_back(remaining(v));
    return stops;
  }

  void drive(double dt) {
    // Accelerations first (everyone sees the same snapshot), then the motion.
    std::vector<double> accel(vehicles.size(), 0.0);
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      auto& v = vehicles[i];
      if (v.path.empty()) continue;
      const double v0 = desiredSpeed(v);
      const int self = static_cast<int>(i);
      double a = accelerationBehind(v, v0, leaderAlong(v.path, v.s, v.length, self, p.lookAhead));
      for (const double stop : stopsFor(self)) {
        a = std::min(a, accelerationBehind(v, v0, {stop - 0.5 * v.length, 0.0}));
      }
      accel[i] = a;
      considerLaneChange(v, self, v0, a);
    }
    for (std::size_t i = 0; i < vehicles.size(); ++i) {
      auto& v = vehicles[i];
      if (v.path.empty()) {
        if (!v.recorded) place(v, p.spawnDistance);  // waiting for a free place
        continue;
      }
      v.accel = accel[i];
      const double v1 = std::max(0.0, v.speed + v.accel * dt);
      v.s += 0.5 * (v.speed + v1) * dt;
      v.speed = v1;
      v.stoppedFor = v.speed < 0.1 ? v.stoppedFor + dt : 0.0;
      if (v.stoppedFor > 20.0 && v.escapeUntil < now) v.escapeUntil = now + 5.0;  // break a deadlock
      if (v.changeTime >= 0.0) {
        v.changeTime += dt;
        const double tau = v.changeTime / p.laneChangeDuration;
        if (tau >= 1.0) {
          v.lateral = 0.0;
          v.changeTime = -1.0;
        } else {
          v.lateral = v.lateral0 * 0.5 * (1.0 + std::cos(kPi * tau));
        }
      }
      while (!v.path.empty() && v.s > node(v.path.front()).length) {
        if (v.path.size() == 1) {
          v.path.clear();
          break;
        }
        v.s -= node(v.path.front()).length;
        v.path.erase(v.path.begin());
      }
      if (!v.path.empty()) extend(v);
      // Reached the end of the road, or stuck for two minutes: reappears elsewhere.
      // A recorded vehicle leaves at the end of its road.
      if (v.recorded) continue;
      if (v.path.empty() || v.stoppedFor > 120.0) {
        v.path.clear();
        place(v, p.spawnDistance);  // when no place is free it tries again next step
      }
    }
  }

  void considerLaneChange(Vehicle& v, int self, double v0, double aNow) {
    if (v.changeTime >= 0.0 || now < v.nextMobil) return;
    v.nextMobil = now + p.mobilInterval;
    const int n = v.path.front();
    const auto& nd = node(n);
    if (!nd.conflicts.empty() || v.speed < 2.0) return;
    // Lane ending ahead (an acceleration lane): the change is mandatory, only safety counts.
    const bool mustLeave = node(v.path.back()).successors.empty() && remaining(v) < 250.0;
    const auto pose = poseOf(v);
    for (const bool left : {true, false}) {
      const int t = left ? nd.left : nd.right;
      if (t < 0) continue;
      if (mustLeave && !left) continue;
      const auto& tn = node(t);
      const double st = tn.lanelet->centre.project(pose.position).s;
      if (tn.length - st < v.speed * p.laneChangeDuration) continue;  // finish on the target lanelet
      std::vector<int> targetPath{t};
      for (int k = t, guard = 0; guard < 6; ++guard) {
        const auto& succ = node(k).successors;
        if (succ.empty()) break;
        k = succ.front();
        targetPath.push_back(k);
      }
      const Leader leaderThere = leaderAlong(targetPath, st, v.length, self, p.lookAhead);
      const Follower newFollower = followerOn(t, st, v.length);
      if (newFollower.exists && newFollower.gap < 2.0) continue;
      const Follower oldFollower = followerOn(n, v.s, v.length);
      const Leader leaderHere = leaderAlong(v.path, v.s, v.length, self, p.lookAhead);
      MobilInputs in;
      in.self = aNow;
      in.selfAfter = accelerationBehind(v, v0, leaderThere);
      if (newFollower.exists) {
        const double vf = newFollower.speed;
        const double gapBefore = leaderThere.gap + v.length + newFollower.gap;
        in.newFollower = idmAcceleration(p.idm, vf, vf + 1.0, gapBefore, leaderThere.speed);
        in.newFollowerAfter = idmAcceleration(p.idm, vf, vf + 1.0, newFollower.gap, v.speed);
      }
      if (oldFollower.exists) {
        const double vo = oldFollower.speed;
        in.oldFollower = idmAcceleration(p.idm, vo, vo + 1.0, oldFollower.gap, v.speed);
        in.oldFollowerAfter = idmAcceleration(p.idm, vo, vo + 1.0, oldFollower.gap + v.length + leaderHere.gap, leaderHere.speed);
      }
      MobilDecision d = mobil(p.mobil, in, left);
      if (mustLeave) d.change = d.safe;
      if (!d.change) continue;
      // Start the change: the vehicle now belongs to the target lane, offset to where it is.
      const auto proj = tn.lanelet->centre.project(pose.position);
      v.path = {t};
      v.s = proj.s;
      v.lateral = v.lateral0 = proj.lateral;
      v.changeTime = 0.0;
      extend(v);
      return;
    }
  }

  /// Whether a box covers part of the crossing's area (within its half depth of the centre
  /// line, between its ends): perimeter samples every 0.3 m and the centre.
  static bool covers(const detail::Crosswalk& cw, double halfDepth, const geometry::OrientedBox& box) {
    const auto corners = box.corners();
    std::vector<Point2> probes{box.centre};
    for (std::size_t k = 0; k < corners.size(); ++k) {
      const Point2 a = corners[k], b = corners[(k + 1) % corners.size()];
      const double len = geometry::distance(a, b);
      const int n = std::max(1, static_cast<int>(std::ceil(len / 0.3)));
      for (int i = 0; i < n; ++i) probes.push_back(a + (b - a) * (static_cast<double>(i) / n));
    }
    for (const auto& q : probes) {
      const auto p = cw.centre.project(q);
      if (p.s > 0.0 && p.s < cw.centre.length() && std::abs(p.lateral) <= halfDepth) return true;
    }
    return false;
  }

  /// Whether a standing vehicle, the ego or an external object stands on the crossing.
  bool standingOnCrossing(const detail::Crosswalk& cw) const {
    const auto* l = map->map().lanelet(cw.lanelet);
    if (l == nullptr || l->left.empty() || l->right.empty()) return false;
    const Point2 mid = cw.centre.pointAt(0.5 * cw.centre.length());
    const double halfDepth = 0.5 * (l->left.project(mid).distance + l->right.project(mid).distance);
    const auto standingOn = [&](const Pose2& pose, double length, double width, double speed) {
      return std::abs(speed) < 0.5 && covers(cw, halfDepth, {pose.position, pose.yaw, length, width});
    };
    if (standingOn(ego.pose, ego.length, ego.width, ego.speed)) return true;
    for (const auto& v : vehicles) {
      if (!v.path.empty() && standingOn(poseOf(v), v.length, v.width, v.speed)) return true;
    }
    for (const auto& e : external) {
      if (standingOn(e.pose, e.length, e.width, e.speed)) return true;
    }
    return false;
  }

  /// Whether q lies within `margin` of a vehicle's, the ego's or an external object's box.
  bool vehicleNear(Point2 q, double margin) const {
    const auto near = [&](const Pose2& pose, double length, double width) {
      const double dx = q.x - pose.position.x, dy = q.y - pose.position.y;
      const double c = std::cos(pose.yaw), sn = std::sin(pose.yaw);
      return std::abs(c * dx + sn * dy) <= 0.5 * length + margin && std::abs(-sn * dx + c * dy) <= 0.5 * width + margin;
    };
    if (near(ego.pose, ego.length, ego.width)) return true;
    for (const auto& v : vehicles) {
      if (!v.path.empty() && near(poseOf(v), v.length, v.width)) return true;
    }
    for (const auto& e : external) {
      if (near(e.pose, e.length, e.width)) return true;
    }
    return false;
  }

  void walk(double dt) {
    const auto& cws = net.crosswalks();
    for (auto& w : pedestrians) {
      switch (w.state) {
        case Pedestrian::State::Away:
          w.timer -= dt;
          if (w.timer <= 0.0) placePedestrian(w);
          break;
        case Pedestrian::State::Waiting: {
          w.timer += dt;
          const auto& cw = cws[static_cast<std::size_t>(w.crosswalk)];
          const double L = cw.centre.length();
          bool go = w.timer > 1.0;
          if (go && cw.group >= 0) {
            go = pedestrianPhaseLeft(cw.group, now) > (L + 2.0 * kKerbStand) / w.speed;
          } else if (go) {
            // A zebra crossing: no moving vehicle (nor the ego) on it or arriving at it within
            // 4 s, and nobody standing on the crossing itself. A vehicle standing before it
            // waits for the pedestrian (counting it too left both waiting for ever).
            for (const auto& [n, s] : cw.lanes) {
              const ZoneUse use = zoneUse(n, s - 3.0, s + 3.0, -1, true);
              if (use.inside || use.arrival < 4.0) go = false;
            }
            if (go && standingOnCrossing(cw)) go = false;
          }
          if (go) w.state = Pedestrian::State::Crossing;
          break;
        }
        case Pedestrian::State::Crossing: {
          const double L = cws[static_cast<std::size_t>(w.crosswalk)].centre.length();
          // Nobody walks into a car: a vehicle in the way (on the crossing, within 0.5 m of the
          // next step) makes the pedestrian wait until it has gone.
          Pedestrian next = w;
          next.u += w.dir * w.speed * dt;
          if (vehicleNear(poseOf(next).position, 0.5 + 0.3)) break;
          w.u = next.u;
          if ((w.dir > 0 && w.u > L + kKerbStand) || (w.dir < 0 && w.u < -kKerbStand)) {
            w.state = Pedestrian::State::Away;
            w.timer = rng.uniform(10.0, 40.0);
          }
          break;
        }
      }
    }
  }
};

Traffic::Traffic(std::shared_ptr<const behaviors::DrivingMap> map, TrafficParameters params, std::uint64_t seed)
    : impl_(std::make_unique<Impl>(std::move(map), params, seed)) {}
Traffic::~Traffic() = default;

void Traffic::populate(const EgoView& ego) {
  auto& m = *impl_;
  m.ego = ego;
  m.egoAhead.clear();
  for (const auto& r : ego.ahead) {
    const int n = m.net.index(r);
    if (n >= 0) m.egoAhead.push_back(n);
  }
  m.rebuildOccupancy();
  for (int k = 0; k < m.p.vehicles; ++k) {
    auto v = m.makeVehicle(kFirstVehicleId + k);
    if (m.place(v, 40.0)) m.vehicles.push_back(std::move(v));
  }
  for (int k = 0; k < m.p.pedestrians; ++k) {
    Impl::Pedestrian w;
    w.id = kFirstPedestrianId + k;
    m.placePedestrian(w);
    // Staggered: some start away, reappearing at random times.
    if (m.rng.uniform() < 0.5) {
      w.state = Impl::Pedestrian::State::Away;
      w.timer = m.rng.uniform(0.0, 30.0);
    }
    m.pedestrians.push_back(w);
  }
  m.rebuildOccupancy();
}

bool Traffic::addRecorded(const RecordedVehicle& r) {
  auto& m = *impl_;
  std::vector<int> plan;
  for (const auto& ref : r.lanes) {
    const int n = m.net.index(ref);
    if (n >= 0 && (plan.empty() || plan.back() != n)) plan.push_back(n);
  }
  if (plan.empty()) return false;
  Impl::Vehicle v = m.makeVehicle(r.initial.id);
  v.type = r.initial.type;
  v.length = r.initial.length;
  v.width = r.initial.width;
  v.recorded = true;
  v.appearAt = r.appearAt;
  v.plan = plan;
  const auto& nd = m.node(plan.front());
  const auto proj = nd.lanelet->centre.project(r.initial.pose.position);
  v.path = {plan.front()};
  v.s = proj.s;
  v.speed = std::max(0.0, r.initial.speed);
  // Its desired speed: the recorded one where it is faster than the limit (a driver's own pace).
  v.factor = nd.speedLimit > 0.0 ? std::clamp(v.speed / nd.speedLimit, 1.0, 1.5) : 1.0;
  // It starts where it was recorded, and blends onto the lane's centre as in a lane change.
  v.lateral = v.lateral0 = proj.lateral;
  v.changeTime = std::abs(proj.lateral) > 0.1 ? 0.0 : -1.0;
  v.nextMobil = r.appearAt + m.p.mobilInterval;
  m.extend(v);
  if (r.appearAt <= m.now) {
    m.vehicles.push_back(std::move(v));
  } else {
    m.arrivals.push_back(std::move(v));
  }
  return true;
}

void Traffic::setExternal(std::vector<ObjectState> external) { impl_->external = std::move(external); }

void Traffic::step(double time, double dt, const EgoView& ego) {
  auto& m = *impl_;
  m.now = time;
  m.ego = ego;
  m.egoAhead.clear();
  for (const auto& r : ego.ahead) {
    const int n = m.net.index(r);
    if (n >= 0) m.egoAhead.push_back(n);
  }
  for (auto it = m.arrivals.begin(); it != m.arrivals.end();) {
    if (it->appearAt <= time + 1e-9) {
      m.vehicles.push_back(std::move(*it));
      it = m.arrivals.erase(it);
    } else {
      ++it;
    }
  }
  m.rebuildOccupancy();
  m.drive(dt);
  m.walk(dt);
}

std::vector<ObjectState> Traffic::objects() const {
  const auto& m = *impl_;
  std::vector<ObjectState> out;
  out.reserve(m.vehicles.size() + m.pedestrians.size() + m.external.size());
  for (const auto& v : m.vehicles) {
    if (v.path.empty()) continue;
    ObjectState o;
    o.id = v.id;
    o.type = v.type;
    o.length = v.length;
    o.width = v.width;
    o.pose = m.poseOf(v);
    o.speed = v.speed;
    o.acceleration = v.accel;
    out.push_back(std::move(o));
  }
  for (const auto& w : m.pedestrians) {
    if (w.state == Impl::Pedestrian::State::Away) continue;
    ObjectState o;
    o.id = w.id;
    o.type = ObjectType::Pedestrian;
    o.length = 0.6;
    o.width = 0.6;
    o.pose = m.poseOf(w);
    o.speed = w.state == Impl::Pedestrian::State::Crossing ? w.speed : 0.0;
    out.push_back(std::move(o));
  }
  for (const auto& e : m.external) out.push_back(e);
  return out;
}

behaviors::SignalColor Traffic::color(geometry::Id element, double time) const { return impl_->colorAt(element, time); }

std::vector<behaviors::TrafficLightState> Traffic::lights(double time) const {
  std::vector<behaviors::TrafficLightState> out;
  for (std::size_t g = 0; g < impl_->net.groups().size(); ++g) {
    const auto& group = impl_->net.groups()[g];
    for (std::size_t k = 0; k < group.elements.size(); ++k) {
      const auto c = impl_->colorAt(group.elements[k], time);
      out.push_back({group.elements[k], c});
      for (const Id way : group.lights[k]) out.push_back({way, c});
    }
  }
  return out;
}

const std::vector<Traffic::SignalLine>& Traffic::signalLines() const { return impl_->signalLines; }
std::size_t Traffic::vehicleCount() const { return impl_->vehicles.size(); }
std::size_t Traffic::pedestrianCount() const { return impl_->pedestrians.size(); }
const TrafficParameters& Traffic::parameters() const { return impl_->p; }

}  // namespace arbiter::simulation
