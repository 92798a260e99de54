#include "arbiter/behaviors/situation.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace arbiter::behaviors {

namespace {

std::string format(const char* fmt, double a, double b) {
  char buffer[96];
  std::snprintf(buffer, sizeof buffer, fmt, a, b);
  return buffer;
}

}  // namespace

std::optional<LaneletRef> locateEgo(const DrivingMap& map, const geometry::Route* route, const Pose2& pose,
                                    double maxHeadingError) {
  if (!std::isfinite(pose.position.x) || !std::isfinite(pose.position.y) || !std::isfinite(pose.yaw)) {
    return std::nullopt;
  }
  return map.locator().locate(pose, route, maxHeadingError);
}

bool isHighway(const geometry::Lanelet& lanelet) {
  const std::string& t = lanelet.subtype;
  if (t == "highway" || t == "mainCarriageWay" || t == "accessRamp" || t == "exitRamp" || t == "interstate") {
    return true;
  }
  const auto it = lanelet.attributes.find("highway");
  return it != lanelet.attributes.end() && it->second == "yes";
}

bool isHighway(const Environment& env, LaneletRef ref) {
  const auto* l = env.map->map().lanelet(ref.id);
  return l != nullptr && isHighway(*l);
}

std::optional<LaneletRef> changeTarget(const geometry::LaneletMap& map, LaneletRef from, geometry::Side side) {
  const geometry::DirectedLanelet* d = map.directed(from);
  if (d == nullptr) return std::nullopt;
  const auto& n = side == geometry::Side::Left ? d->leftNeighbour : d->rightNeighbour;
  if (!n || !n->sameDirection || !n->laneChangeAllowed) return std::nullopt;
  const geometry::DirectedLanelet* target = map.directed(n->lanelet);
  if (target == nullptr || !target->lanelet->vehicleAccess) return std::nullopt;
  return n->lanelet;
}

geometry::Corridor laneAround(const Environment& env, LaneletRef ref, double length, double behind) {
  geometry::CorridorOptions options;
  options.maxLength = length;
  options.from = env.ego.pose.position;
  options.behind = behind;
  return geometry::laneCorridor(env.map->map(), ref, options);
}

namespace {

std::vector<geometry::Id> laneIds(const Environment& env, const std::vector<LaneletRef>& lane) {
  std::vector<geometry::Id> ids;
  if (lane.empty()) return ids;
  const auto& map = env.map->map();
  // The rear of the ego may still be in a predecessor of the first lanelet.
  if (const auto* first = map.directed(lane.front())) {
    for (const auto& p : first->predecessors) ids.push_back(p.id);
  }
  for (const auto& ref : lane) ids.push_back(ref.id);
  if (const auto* last = map.directed(lane.back())) {
    for (const auto& s : last->successors) ids.push_back(s.id);
  }
  return ids;
}

}  // namespace

bool footprintInLane(const Environment& env, const std::vector<LaneletRef>& lane) {
  const auto ids = laneIds(env, lane);
  if (ids.empty()) return false;
  return env.map->locator().containsFootprint(ids, env.egoFootprint());
}

bool centreInLane(const Environment& env, const std::vector<LaneletRef>& lane) {
  const auto ids = laneIds(env, lane);
  return std::any_of(ids.begin(), ids.end(),
                     [&](geometry::Id id) { return env.map->locator().contains(id, env.ego.pose.position); });
}

geometry::LaneGaps gapsOn(const Environment& env, const geometry::Corridor& lane) {
  return geometry::laneGaps(lane, env.ego.pose, env.ego.speed, env.vehicle.shape(), env.predicted, env.time);
}

GapVerdict judgeGap(const geometry::LaneGaps& gaps, const GapAcceptance& a, double egoSpeed, double fraction) {
  GapVerdict v;
  if (gaps.leader) {
    if (gaps.leader->gap < a.minGapAhead * fraction) {
      v.why = format("gap ahead %.1f m < %.1f m", gaps.leader->gap, a.minGapAhead * fraction);
      return v;
    }
    if (gaps.leader->ttc < a.minTtcAhead * fraction) {
      v.why = format("TTC ahead %.1f s < %.1f s", gaps.leader->ttc, a.minTtcAhead * fraction);
      return v;
    }
  }
  if (gaps.follower) {
    if (gaps.follower->gap < a.minGapBehind * fraction) {
      v.why = format("gap behind %.1f m < %.1f m", gaps.follower->gap, a.minGapBehind * fraction);
      return v;
    }
    if (gaps.follower->ttc < a.minTtcBehind * fraction) {
      v.why = format("TTC behind %.1f s < %.1f s", gaps.follower->ttc, a.minTtcBehind * fraction);
      return v;
    }
    const double headway = gaps.follower->objectSpeed > 0.1 ? gaps.follower->gap / gaps.follower->objectSpeed
                                                             : std::numeric_limits<double>::infinity();
    if (headway < a.minTimeGapBehind * fraction) {
      v.why = format("follower headway %.1f s < %.1f s", headway, a.minTimeGapBehind * fraction);
      return v;
    }
  }
  (void)egoSpeed;
  v.safe = true;
  v.why = format("gap safe: ahead %.0f m, behind %.0f m", gaps.leader ? gaps.leader->gap : INFINITY,
                 gaps.follower ? gaps.follower->gap : INFINITY);
  return v;
}

double egoArcLength(const Environment& env, const geometry::Corridor& corridor) {
  if (corridor.reference.size() < 2) return 0.0;
  return corridor.reference.project(env.ego.pose.position).s;
}

std::vector<RelevantObject> objectsInCorridor(const Environment& env, const geometry::Corridor& corridor,
                                              ObjectRole role, double horizon, std::size_t limit) {
  std::vector<std::pair<double, RelevantObject>> found;  // (arc length where it enters, object)
  if (corridor.reference.size() < 2) return {};
  const double egoS = egoArcLength(env, corridor);
  for (const auto& o : env.predicted) {
    for (const auto& state : o.prediction) {
      if (state.t > env.time + horizon) break;
      const auto p = corridor.reference.project(state.pose.position);
      if (p.s <= egoS) continue;  // beside or behind the ego's centre: not to be followed
      if (p.distance > std::abs(p.lateral) + 0.5 * o.length) continue;  // beyond the corridor's end
      const auto [left, right] = corridor.lateralLimitsAt(p.s);
      const double halfWidth = 0.5 * o.width;
      if (p.lateral - halfWidth <= left && p.lateral + halfWidth >= right) {
        found.push_back({p.s, {o.id, role}});
        break;
      }
    }
  }
  std::stable_sort(found.begin(), found.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  if (found.size() > limit) found.resize(limit);
  std::vector<RelevantObject> out;
  for (const auto& f : found) out.push_back(f.second);
  return out;
}

int laneChangesNeededHere(const Environment& env) {
  if (!env.route || !env.egoLanelet) return 0;
  return env.route->laneChangesNeeded(*env.egoLanelet).value_or(0);
}

std::optional<geometry::Side> neededChangeSide(const Environment& env) {
  if (!env.route || !env.egoLanelet) return std::nullopt;
  const auto here = env.route->laneChangesNeeded(*env.egoLanelet);
  if (!here || *here == 0) return std::nullopt;
  for (const auto side : {geometry::Side::Left, geometry::Side::Right}) {
    const auto target = changeTarget(env.map->map(), *env.egoLanelet, side);
    if (!target) continue;
    const auto there = env.route->laneChangesNeeded(*target);
    if (there && *there < *here) return side;
  }
  return std::nullopt;
}

std::vector<geometry::TimedPose> timedPoses(const planners::Trajectory& trajectory, double horizon) {
  std::vector<geometry::TimedPose> out;
  if (trajectory.points.empty()) return out;
  const double start = trajectory.points.front().time;
  for (const auto& q : trajectory.points) {
    if (q.time > start + horizon + 1e-9) break;
    out.push_back({q.time, {{q.position.x(), q.position.y()}, q.heading}, q.speed});
  }
  return out;
}

std::optional<PredictedCollision> firstCollision(const Environment& env, const std::vector<geometry::TimedPose>& ego) {
  if (ego.empty()) return std::nullopt;
  std::vector<geometry::PredictedObject> objects = env.predicted;
  const geometry::CollisionChecker checker(geometry::CollisionOptions{.distanceLimit = 20.0, .computeDistance = false});
  for (std::size_t round = 0; round <= env.predicted.size(); ++round) {
    const auto report = checker.check(env.vehicle.shape(), ego, objects);
    if (!report.collision) return std::nullopt;
    const Id hit = *report.firstCollisionObject;
    const double t = *report.firstCollisionTime;
    const auto it = std::find_if(objects.begin(), objects.end(), [&](const auto& o) { return o.id == hit; });
    const auto egoState = std::find_if(ego.begin(), ego.end(), [&](const auto& s) { return s.t >= t - 1e-9; });
    const auto objectState = it != objects.end() ? geometry::stateAt(*it, t) : std::nullopt;
    if (objectState && egoState != ego.end()) {
      const Point2 rel = objectState->pose.position - egoState->pose.position;
      const double along = rel.x * std::cos(egoState->pose.yaw) + rel.y * std::sin(egoState->pose.yaw);
      const double heading = geometry::normalizeAngle(objectState->pose.yaw - egoState->pose.yaw);
      if (along < -0.25 * env.vehicle.length() && std::abs(heading) < 0.8 && objectState->speed > egoState->speed) {
        objects.erase(it);
        continue;
      }
    }
    return PredictedCollision{hit, t};
  }
  return std::nullopt;
}

bool drivableAt(const Environment& env, Point2 p) {
  if (!env.map) return false;
  const auto& locator = env.map->locator();
  const auto& map = env.map->map();
  for (const Id id : locator.containing(p)) {
    const auto* l = map.lanelet(id);
    if (l != nullptr && l->vehicleAccess) return true;
  }
  for (const Id id : locator.areasContaining(p)) {
    const auto* a = map.area(id);
    if (a != nullptr && (a->subtype == "parking" || a->subtype == "exit")) return true;
  }
  return false;
}

bool footprintDrivable(const Environment& env, const geometry::OrientedBox& box, double inset) {
  geometry::OrientedBox b = box;
  b.length = std::max(0.1, b.length - 2 * inset);
  b.width = std::max(0.1, b.width - 2 * inset);
  const auto c = b.corners();
  for (std::size_t i = 0; i < 4; ++i) {
    if (!drivableAt(env, c[i]) || !drivableAt(env, geometry::lerp(c[i], c[(i + 1) % 4], 0.5))) return false;
  }
  return true;
}

}  // namespace arbiter::behaviors
