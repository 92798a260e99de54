#include "arbiter/geometry/corridor.hpp"

#include <algorithm>
#include <cmath>

namespace arbiter::geometry {

double Corridor::speedLimitAt(double s) const {
  if (speedLimits.empty()) return 0.0;
  const auto& arc = reference.arcLengths();
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  const std::size_t i = it == arc.begin() ? 0 : static_cast<std::size_t>(it - arc.begin()) - 1;
  const std::size_t j = std::min(i + 1, speedLimits.size() - 1);
  return std::min(speedLimits[std::min(i, speedLimits.size() - 1)], speedLimits[j]);
}

std::pair<double, double> Corridor::lateralLimitsAt(double s) const {
  const Point2 p = reference.pointAt(s);
  return {left.project(p).distance, -right.project(p).distance};
}

namespace {

/// Concatenates the lanelets' oriented bounds and centre lines into a corridor.
void fillGeometry(const LaneletMap& map, const std::vector<LaneletRef>& lanelets, Corridor& c) {
  std::vector<Point2> centre;
  for (const LaneletRef& ref : lanelets) {
    const DirectedLanelet& d = map.directedAt(ref);
    c.left.append(d.left);
    c.right.append(d.right);
    for (const Point2& p : d.centre.points()) {
      if (!centre.empty() && distance(centre.back(), p) < 1e-6) {
        // Junction point: keep the lower of both limits there.
        c.speedLimits.back() = std::min(c.speedLimits.back(), d.lanelet->speedLimit);
        continue;
      }
      centre.push_back(p);
      c.speedLimits.push_back(d.lanelet->speedLimit);
    }
  }
  c.reference = Polyline(std::move(centre));
}

/// A same-direction neighbour across which the rules allow a lane change.
std::optional<LaneletRef> changeTarget(const LaneletMap& map, LaneletRef ref, Side side) {
  const DirectedLanelet& d = map.directedAt(ref);
  const auto& n = side == Side::Left ? d.leftNeighbour : d.rightNeighbour;
  if (!n || !n->sameDirection || !n->laneChangeAllowed) return std::nullopt;
  const DirectedLanelet* target = map.directed(n->lanelet);
  if (target == nullptr || !target->lanelet->vehicleAccess) return std::nullopt;
  return n->lanelet;
}

/// Lanelets of the lane from start along the route (FollowEgoLane's rule) and the lane changes
/// still needed at its end.
std::pair<std::vector<LaneletRef>, int> routeLane(const LaneletMap& map, const Route& route,
                                                  LaneletRef start, double maxLength) {
  const int needed = *route.laneChangesNeeded(start);
  std::vector<LaneletRef> lane{start};
  double length = map.directedAt(start).centre.length();
  // Where the needed lane change is possible: a neighbour with one change less to go.
  auto canReduce = [&](LaneletRef ref) {
    for (const Side side : {Side::Left, Side::Right}) {
      const auto target = changeTarget(map, ref, side);
      const auto n = target ? route.laneChangesNeeded(*target) : std::nullopt;
      if (n && *n < needed) return true;
    }
    return false;
  };
  // The last lanelet from which the change is possible; npos while none is known (the change may
  // lie beyond maxLength: then the corridor is not cut).
  constexpr std::size_t kNone = static_cast<std::size_t>(-1);
  std::size_t lastChange = canReduce(start) ? 0 : kNone;
  LaneletRef cur = start;
  while (length < maxLength) {
    const auto next = route.next(map, cur);
    // Successors never need fewer changes; one that needs more is past the last chance.
    if (!next || route.laneChangesNeeded(*next) != needed) break;
    lane.push_back(*next);
    length += map.directedAt(*next).centre.length();
    if (needed > 0 && canReduce(*next)) lastChange = lane.size() - 1;
    cur = *next;
  }
  if (needed > 0 && lastChange != kNone) lane.resize(lastChange + 1);
  return {lane, needed};
}

/// Drops the part of the corridor before arc length s0 of its reference; s = 0 is then s0.
void trim(Corridor& c, double s0) {
  if (s0 <= 0.0 || c.reference.size() < 2) return;
  s0 = std::min(s0, c.reference.length());
  const Point2 start = c.reference.pointAt(s0);
  Polyline reference = c.reference.slice(s0, c.reference.length());
  std::vector<double> speeds;
  speeds.reserve(reference.size());
  for (const double s : reference.arcLengths()) speeds.push_back(c.speedLimitAt(s0 + s));
  c.left = c.left.slice(c.left.project(start).s, c.left.length());
  c.right = c.right.slice(c.right.project(start).s, c.right.length());
  c.reference = std::move(reference);
  c.speedLimits = std::move(speeds);
  c.egoLaneEnd = std::max(0.0, c.egoLaneEnd - s0);
}

/// Arc length on the ego lanelet's centre line where the corridor starts.
double startOffset(const LaneletMap& map, LaneletRef ego, const CorridorOptions& options) {
  if (!options.from) return 0.0;
  return std::max(0.0, map.directedAt(ego).centre.project(*options.from).s - options.behind);
}

}  // namespace

std::optional<Corridor> followLaneCorridor(const LaneletMap& map, const Route& route,
                                           LaneletRef ego, const CorridorOptions& options) {
  if (!route.contains(ego) || map.directed(ego) == nullptr) return std::nullopt;
  Corridor c;
  c.kind = Corridor::Kind::FollowLane;
  const double offset = startOffset(map, ego, options);
  std::tie(c.lanelets, c.laneChangesNeeded) = routeLane(map, route, ego, options.maxLength + offset);
  fillGeometry(map, c.lanelets, c);
  c.egoLaneEnd = c.reference.length();
  trim(c, offset);
  return c;
}

Corridor laneCorridor(const LaneletMap& map, LaneletRef start, const CorridorOptions& options) {
  Corridor c;
  c.lanelets.push_back(start);
  double length = map.directedAt(start).centre.length() - startOffset(map, start, options);
  for (LaneletRef cur = start; length < options.maxLength;) {
    const DirectedLanelet& d = map.directedAt(cur);
    const auto next = std::find_if(d.successors.begin(), d.successors.end(), [&](const LaneletRef& s) {
      const DirectedLanelet* n = map.directed(s);
      return n != nullptr && n->lanelet->vehicleAccess &&
             std::find(c.lanelets.begin(), c.lanelets.end(), s) == c.lanelets.end();
    });
    if (next == d.successors.end()) break;
    cur = *next;
    c.lanelets.push_back(cur);
    length += map.directedAt(cur).centre.length();
  }
  fillGeometry(map, c.lanelets, c);
  c.egoLaneEnd = c.reference.length();
  trim(c, startOffset(map, start, options));
  return c;
}

std::optional<Corridor> laneChangeCorridor(const LaneletMap& map, const Route& route,
                                           LaneletRef ego, Side side, double cutAfter,
                                           const CorridorOptions& options) {
  if (map.directed(ego) == nullptr) return std::nullopt;
  const auto target = changeTarget(map, ego, side);
  if (!target) return std::nullopt;

  // Target lane: along the route if it is on it, else simply down the lane (untrimmed: the
  // whole corridor is trimmed at the end).
  CorridorOptions whole = options;
  whole.from.reset();
  const double offset = startOffset(map, ego, options);
  whole.maxLength += offset;
  if (options.from) cutAfter += map.directedAt(ego).centre.project(*options.from).s;
  Corridor targetLane;
  if (route.contains(*target)) {
    targetLane = *followLaneCorridor(map, route, *target, whole);
  } else {
    targetLane = laneCorridor(map, *target, whole);
  }
  // Ego lane up to the cut.
  Corridor egoLane;
  egoLane.lanelets.push_back(ego);
  double length = map.directedAt(ego).centre.length();
  for (LaneletRef cur = ego; length < cutAfter;) {
    std::optional<LaneletRef> next = route.contains(cur) ? route.next(map, cur) : std::nullopt;
    if (!next) {
      const auto& succ = map.directedAt(cur).successors;
      if (succ.empty()) break;
      next = succ.front();
    }
    cur = *next;
    egoLane.lanelets.push_back(cur);
    length += map.directedAt(cur).centre.length();
  }
  fillGeometry(map, egoLane.lanelets, egoLane);

  Corridor c;
  c.kind = side == Side::Left ? Corridor::Kind::LaneChangeLeft : Corridor::Kind::LaneChangeRight;
  c.lanelets = egoLane.lanelets;
  c.targetLanelets = targetLane.lanelets;
  c.reference = targetLane.reference;
  c.speedLimits = targetLane.speedLimits;
  c.laneChangesNeeded = targetLane.laneChangesNeeded;
  const Point2 cut = egoLane.reference.pointAt(std::min(cutAfter, egoLane.reference.length()));
  c.egoLaneEnd = c.reference.project(cut).s;
  // The far bound is the target lane's; the near one follows the ego lane's outer bound up to
  // the cut and then steps onto the target lane's (the shared line).
  const Polyline& egoOuter = side == Side::Left ? egoLane.right : egoLane.left;
  const Polyline& targetInner = side == Side::Left ? targetLane.right : targetLane.left;
  Polyline near = egoOuter.slice(0.0, egoOuter.project(cut).s);
  near.append(targetInner.slice(targetInner.project(cut).s, targetInner.length()));
  if (side == Side::Left) {
    c.left = targetLane.left;
    c.right = std::move(near);
  } else {
    c.right = targetLane.right;
    c.left = std::move(near);
  }
  if (options.from) {
    trim(c, std::max(0.0, c.reference.project(*options.from).s - options.behind));
  }
  return c;
}

}  // namespace arbiter::geometry
