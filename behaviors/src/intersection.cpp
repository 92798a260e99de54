// CrossIntersection: yields to traffic with right of way, stops for pedestrians at crosswalks,
// creeps at a blocked view (PAPER.md: "yield to super-ordinate traffic, care for vulnerable road
// users and occlusions").

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "lane_tools.hpp"

namespace arbiter::behaviors {

namespace {

bool isIntersectionRule(const RuleAhead& r) {
  return r.kind == RuleAhead::Kind::Conflict || r.kind == RuleAhead::Kind::Crosswalk ||
         r.kind == RuleAhead::Kind::StopLine || r.kind == RuleAhead::Kind::TrafficLight;
}

/// Distance from the ego's front to the rule (negative once the front passed it) and whether the
/// ego is still inside its zone.
double frontTo(const Environment& env, const RuleAhead& r) { return r.s - 0.5 * env.vehicle.length(); }
bool insideZone(const Environment& env, const RuleAhead& r) {
  const double half = 0.5 * env.vehicle.length();
  return r.s - half < 0.0 && r.sEnd + half > 0.0;
}

/// The approach to a conflict zone on the other lanelet: its centre line from the zone's start
/// backwards, through its first predecessors, up to `length` metres. Points run towards the zone.
geometry::Polyline approachOf(const geometry::LaneletMap& map, const RuleAhead& r, double length) {
  std::vector<Point2> reversed;
  const auto* d = map.directed(r.other);
  if (d == nullptr) return {};
  const auto part = d->centre.slice(0.0, std::max(0.0, r.otherS));
  for (auto it = part.points().rbegin(); it != part.points().rend(); ++it) reversed.push_back(*it);
  double covered = part.length();
  for (int guard = 0; guard < 10 && covered < length && !d->predecessors.empty(); ++guard) {
    const auto* prev = map.directed(d->predecessors.front());
    if (prev == nullptr) break;
    const auto& pts = prev->centre.points();
    for (auto it = pts.rbegin(); it != pts.rend(); ++it) {
      if (!reversed.empty() && geometry::distance(reversed.back(), *it) < 1e-6) continue;
      reversed.push_back(*it);
    }
    covered += prev->centre.length();
    d = prev;
  }
  std::reverse(reversed.begin(), reversed.end());
  geometry::Polyline line(std::move(reversed));
  if (line.length() > length) line = line.slice(line.length() - length, line.length());
  return line;
}

struct Approaching {
  Id id = 0;
  double distance = 0.0;  ///< m to the zone's start along the approach (0: inside the zone)
  double speed = 0.0;
};

/// Vehicles on the approach (centre within 2.5 m of its centre line, heading along it) or in the
/// conflict zone itself.
std::vector<Approaching> approachingVehicles(const Environment& env, const geometry::Polyline& approach,
                                             const RuleAhead& r) {
  std::vector<Approaching> out;
  const auto* other = env.map->map().directed(r.other);
  for (const auto& o : env.objects) {
    if (o.type == ObjectType::Pedestrian || o.type == ObjectType::Static) continue;
    // In the zone on the other lanelet?
    if (other != nullptr) {
      const auto p = other->centre.project(o.pose.position);
      if (p.distance < 2.0 && p.s >= r.otherS - 0.5 * o.length && p.s <= r.otherSEnd + 0.5 * o.length) {
        out.push_back({o.id, 0.0, o.speed});
        continue;
      }
    }
    if (approach.size() < 2) continue;
    const auto p = approach.project(o.pose.position);
    if (p.distance > 2.5) continue;
    const double heading = geometry::normalizeAngle(o.pose.yaw - approach.headingAt(p.s));
    if (std::abs(heading) > 0.8) continue;
    out.push_back({o.id, std::max(0.0, approach.length() - p.s - 0.5 * o.length), o.speed});
  }
  return out;
}

/// Seen from the ego's lane, does the other lanelet come from the right? (German StVO §8,
/// right before left, where the map gives no rule.)
bool fromTheRight(const Environment& env, const geometry::Corridor& corridor, double egoS, const RuleAhead& r) {
  const auto* other = env.map->map().directed(r.other);
  if (other == nullptr) return true;
  const double ours = corridor.reference.headingAt(egoS + r.s);
  const double theirs = other->centre.headingAt(r.otherS);
  return std::sin(theirs - ours) > 0.3;  // they drive towards our left: they come from our right
}

/// The first sight line from `eye` to points along the approach (from the zone outwards) that an
/// object or building blocks; returns the visible length of the approach.
double visibleLength(const Environment& env, Point2 eye, const geometry::Polyline& approach,
                     const std::vector<Approaching>& onApproach, double sight) {
  auto blocked = [&](Point2 target) {
    for (const auto& o : env.objects) {
      if (std::any_of(onApproach.begin(), onApproach.end(), [&](const Approaching& a) { return a.id == o.id; })) continue;
      const auto c = o.footprint().corners();
      for (std::size_t i = 0; i < 4; ++i) {
        const Point2 a = c[i], b = c[(i + 1) % 4];
        const double d1 = geometry::cross(target - eye, a - eye), d2 = geometry::cross(target - eye, b - eye);
        const double d3 = geometry::cross(b - a, eye - a), d4 = geometry::cross(b - a, target - a);
        if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return true;
      }
    }
    for (const auto& area : env.map->map().areas()) {
      if (area.subtype != "building") continue;
      for (const auto& ring : area.outer) {
        const auto& pts = ring.points();
        for (std::size_t i = 0; i + 1 < pts.size(); ++i) {
          const Point2 a = pts[i], b = pts[i + 1];
          const double d1 = geometry::cross(target - eye, a - eye), d2 = geometry::cross(target - eye, b - eye);
          const double d3 = geometry::cross(b - a, eye - a), d4 = geometry::cross(b - a, target - a);
          if (((d1 > 0) != (d2 > 0)) && ((d3 > 0) != (d4 > 0))) return true;
        }
      }
    }
    return false;
  };
  // Where the approach is shorter than the sight distance, seeing all of it is enough.
  for (double d = 5.0; d <= std::min(sight, approach.length()) + 1e-9; d += 5.0) {
    if (blocked(approach.pointAt(approach.length() - d))) return d - 5.0;
  }
  return sight;
}

}  // namespace

CrossIntersection::CrossIntersection(std::string name, std::shared_ptr<const Parameters> params,
                                     std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)) {}

bool CrossIntersection::invocation(const Environment& env, Time) {
  if (!env.map || !env.route || !env.egoLanelet || !env.route->contains(*env.egoLanelet)) return false;
  if (isHighway(env, *env.egoLanelet)) return false;
  // Lane changes come first (UrbanDriving); the intersection is crossed from the right lane.
  if (laneChangesNeededHere(env) != 0) return false;
  const double reach = params().intersection.approachDistance;
  return std::any_of(env.rules.ahead.begin(), env.rules.ahead.end(), [&](const RuleAhead& r) {
    return isIntersectionRule(r) && (insideZone(env, r) || (frontTo(env, r) >= -0.5 && frontTo(env, r) <= reach));
  });
}

bool CrossIntersection::commitment(const Environment& env, Time now) { return invocation(env, now); }

Command CrossIntersection::command(const Environment& env, Time) {
  if (!env.map || !env.route || !env.egoLanelet) return failed("not on a lanelet of the route");
  const auto& p = params().intersection;
  geometry::CorridorOptions options;
  options.maxLength = params().follow.corridorLength;
  options.from = env.ego.pose.position;
  options.behind = params().follow.corridorBehind;
  auto corridor = geometry::followLaneCorridor(env.map->map(), *env.route, *env.egoLanelet, options);
  if (!corridor) return failed("not on a lanelet of the route");
  const double egoS = egoArcLength(env, *corridor);
  CorridorRequest request;
  std::string note;
  auto stopBefore = [&](double zoneS, std::string id, std::string reason) {
    // The stop line of the zone when there is one just before it, else the zone's edge.
    double s = zoneS;
    for (const auto& r : env.rules.ahead) {
      if (r.kind == RuleAhead::Kind::StopLine && r.s <= zoneS && r.s >= zoneS - 15.0 && frontTo(env, r) > -0.5) s = r.s;
    }
    if (s - 0.5 * env.vehicle.length() < -0.5) return;  // already past it: clear the zone instead
    VirtualStop v;
    const double at = egoS + s - p.stopLineMargin;
    const auto point = corridor->reference.pointAt(at);
    v.stop.id = std::move(id);
    v.stop.position = {point.x, point.y};
    v.stop.heading = corridor->reference.headingAt(at);
    v.s = at;
    v.reason = std::move(reason);
    if (note.empty()) note = v.reason;
    request.extraStops.push_back(std::move(v));
  };

  for (const auto& r : env.rules.ahead) {
    if (frontTo(env, r) > p.approachDistance + 20.0) break;
    if (r.kind == RuleAhead::Kind::Crosswalk) {
      // Pedestrians and cyclists on or entering the crosswalk (now or within the horizon).
      for (const auto& o : env.predicted) {
        const auto* object = env.object(o.id);
        if (object == nullptr || !isVulnerable(object->type)) continue;
        bool blocks = false;
        // Someone standing on the kerb has not stepped out yet: only within 0.5 m of the lane
        // does a standing pedestrian block (2 m around a waiting pedestrian at a signalized
        // crossing, whose phase was too short to start, held the ego for ever).
        const double margin = std::abs(object->speed) < 0.3 ? std::min(0.5, p.pedestrianMargin) : p.pedestrianMargin;
        for (const auto& state : o.prediction) {
          if (state.t > env.time + p.pedestrianHorizon) break;
          const auto proj = corridor->reference.project(state.pose.position);
          const double rel = proj.s - egoS;
          const auto [left, right] = corridor->lateralLimitsAt(proj.s);
          if (rel >= r.s - p.pedestrianMargin && rel <= r.sEnd + p.pedestrianMargin &&
              proj.lateral <= left + margin && proj.lateral >= right - margin) {
            blocks = true;
            break;
          }
        }
        if (blocks) {
          request.extraObjects.push_back({o.id, ObjectRole::Pedestrian});
          stopBefore(r.s, "crosswalk " + std::to_string(r.element),
                     "pedestrian " + std::to_string(o.id) + " at crosswalk " + std::to_string(r.element));
        }
      }
      continue;
    }
    if (r.kind != RuleAhead::Kind::Conflict || r.sEnd + 0.5 * env.vehicle.length() < 0.0) continue;  // cleared
    Priority priority = r.priority;
    if (priority == Priority::Unknown) {
      priority = p.rightBeforeLeft ? (fromTheRight(env, *corridor, egoS, r) ? Priority::Other : Priority::Ego)
                                   : Priority::Other;
    }
    if (priority == Priority::Ego) continue;
    if (insideZone(env, r)) continue;  // inside the zone: clear it, never stop in it
    const auto approach = approachOf(env.map->map(), r, std::max(p.sightDistance, 100.0));
    const auto vehicles = approachingVehicles(env, approach, r);
    // Time the ego needs to clear the zone from here, accelerating comfortably from its speed.
    const double clearDistance = r.sEnd + 0.5 * env.vehicle.length();
    const double a = params().travel.comfortAcceleration;
    const double v0 = std::max(0.0, env.ego.speed);
    const double clearTime = (-v0 + std::sqrt(v0 * v0 + 2.0 * a * std::max(0.0, clearDistance))) / a;
    const double needed = std::max(p.acceptedGap, clearTime + p.clearanceMargin);
    for (const auto& v : vehicles) {
      const bool moving = v.speed > 0.5;
      const double arrival = v.distance <= 0.0 ? 0.0 : (moving ? v.distance / v.speed : 1e9);
      if (arrival < needed) {
        request.extraObjects.push_back({v.id, ObjectRole::Yield});
        char reason[96];
        std::snprintf(reason, sizeof reason, "yield to %lld at lanelet %lld (arrives in %.1f s)",
                      static_cast<long long>(v.id), static_cast<long long>(r.other.id), arrival);
        stopBefore(r.s, "yield " + std::to_string(v.id), reason);
        break;
      }
    }
    if (p.handleOcclusion && approach.size() >= 2) {
      const auto front = env.ego.pose.position +
                         Point2{std::cos(env.ego.pose.yaw), std::sin(env.ego.pose.yaw)} * (0.5 * env.vehicle.length());
      const double seen = visibleLength(env, front, approach, vehicles, p.sightDistance);
      if (seen + 1e-9 < p.sightDistance && frontTo(env, r) < 25.0) {
        // Creep to the zone's edge until the view clears.
        request.speedCap = p.creepSpeed;
        char reason[96];
        std::snprintf(reason, sizeof reason, "view blocked: %.0f of %.0f m visible up lanelet %lld, creeping", seen,
                      p.sightDistance, static_cast<long long>(r.other.id));
        VirtualStop v;
        const double at = egoS + r.s - p.stopLineMargin;
        const auto point = corridor->reference.pointAt(at);
        v.stop.id = "creep " + std::to_string(r.other.id);
        v.stop.position = {point.x, point.y};
        v.stop.heading = corridor->reference.headingAt(at);
        v.s = at;
        v.reason = reason;
        if (note.empty()) note = v.reason;
        request.extraStops.push_back(std::move(v));
      }
    }
  }
  request.corridor = std::move(*corridor);
  request.note = note.empty() ? "right of way clear" : note;
  return corridorCommand(env, std::move(request));
}

}  // namespace arbiter::behaviors
