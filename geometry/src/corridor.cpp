#include "arbiter/geometry/corridor.hpp"

#include <algorithm>
#include <cmath>
#include <optional>

#include "arbiter/geometry/locator.hpp"

namespace arbiter::geometry {

double Corridor::speedLimitAt(double s) const {
  if (speedLimits.empty()) return 0.0;
  const auto& arc = reference.arcLengths();
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  const std::size_t i = it == arc.begin() ? 0 : static_cast<std::size_t>(it - arc.begin()) - 1;
  const std::size_t j = std::min(i + 1, speedLimits.size() - 1);
  return std::min(speedLimits[std::min(i, speedLimits.size() - 1)], speedLimits[j]);
}

std::vector<Point2> Corridor::outline() const {
  std::vector<Point2> ring = left.points();
  ring.insert(ring.end(), right.points().rbegin(), right.points().rend());
  // A lane that starts or ends in a point (its bounds share the end node) closes on itself.
  ring = removeConsecutiveDuplicates(ring);
  while (ring.size() > 1 && distance(ring.front(), ring.back()) <= 1e-6) ring.pop_back();
  return ring;
}

std::pair<double, double> Corridor::lateralLimitsAt(double s) const {
  const Point2 p = reference.pointAt(s);
  return {left.project(p).distance, -right.project(p).distance};
}

namespace {

/// Concatenates the lanelets' oriented bounds and centre lines into a corridor.
void fillGeometry(const LaneletMap& map, const std::vector<LaneletRef>& lanelets, Corridor& c) {
  std::vector<Point2> centre;
  std::vector<Point2> left = c.left.points();
  std::vector<Point2> right = c.right.points();
  // Consecutive lanelets share their end points: each is taken once.
  auto append = [](std::vector<Point2>& to, const Polyline& from) {
    auto first = from.points().begin();
    if (!to.empty() && first != from.points().end() && distance(to.back(), *first) < 1e-6) ++first;
    to.insert(to.end(), first, from.points().end());
  };
  for (const LaneletRef& ref : lanelets) {
    const DirectedLanelet& d = map.directedAt(ref);
    append(left, d.left);
    append(right, d.right);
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
  c.left = Polyline(std::move(left));
  c.right = Polyline(std::move(right));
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
/// still needed at its end. A lanelet is never taken twice (in either direction): a route that
/// turns back over a two-way road ends the corridor before it comes back over itself.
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
  auto taken = [&](LaneletRef ref) {
    return std::any_of(lane.begin(), lane.end(), [&](const LaneletRef& r) { return r.id == ref.id; });
  };
  LaneletRef cur = start;
  while (length < maxLength) {
    const auto next = route.next(map, cur);
    // Successors never need fewer changes; one that needs more is past the last chance.
    if (!next || route.laneChangesNeeded(*next) != needed || taken(*next)) break;
    lane.push_back(*next);
    length += map.directedAt(*next).centre.length();
    if (needed > 0 && canReduce(*next)) lastChange = lane.size() - 1;
    cur = *next;
  }
  if (needed > 0 && lastChange != kNone) lane.resize(lastChange + 1);
  return {lane, needed};
}

/// Arc length on the bound where the ray from `from` along `direction` first meets it; the
/// bound's projection of `from` if the ray misses it.
double alongRay(const Polyline& bound, Point2 from, Point2 direction) {
  std::optional<std::pair<double, double>> best;  // ray parameter, arc length on the bound
  const auto& arc = bound.arcLengths();
  for (std::size_t i = 0; i + 1 < bound.size(); ++i) {
    const Point2 a = bound[i];
    const Point2 d = bound[i + 1] - a;
    const double denom = cross(direction, d);
    if (std::abs(denom) < 1e-12) continue;
    const double t = cross(a - from, d) / denom;          // along the ray
    const double u = cross(a - from, direction) / denom;  // along the segment
    if (t < -1e-9 || u < -1e-9 || u > 1.0 + 1e-9) continue;
    if (!best || t < best->first) best = std::pair{t, arc[i] + std::clamp(u, 0.0, 1.0) * (arc[i + 1] - arc[i])};
  }
  return best ? best->second : bound.project(from).s;
}

/// Where the cross-section of the corridor at arc length s of its reference meets a bound: the
/// ray along the reference's normal (to the left for the left bound).
double crossSection(const Polyline& reference, const Polyline& bound, double s, bool leftBound) {
  const double heading = reference.headingAt(s);
  const Point2 normal{-std::sin(heading), std::cos(heading)};
  return alongRay(bound, reference.pointAt(s), leftBound ? normal : normal * -1.0);
}

/// Arc length of p projected onto the first (or last) 25 m of the reference only: a corridor
/// around a roundabout almost closes a loop, and its far end must not catch a point of its start.
double nearEnd(const Polyline& reference, Point2 p, bool atStart) {
  constexpr double kReach = 25.0;
  const double length = reference.length();
  if (length <= kReach) return reference.project(p).s;
  if (atStart) return reference.slice(0.0, kReach).project(p).s;
  return length - kReach + reference.slice(length - kReach, length).project(p).s;
}

/// Keeps the part of the corridor between arc lengths s0 < s1 of its reference: the reference
/// and its speed limits are sliced, and both bounds are cut across the reference (along its
/// normals at s0 and s1), so that the corridor's closing edges pass through the reference's
/// ends. s = 0 is then s0.
void slice(Corridor& c, double s0, double s1) {
  if (c.reference.size() < 2 || c.left.size() < 2 || c.right.size() < 2) return;
  const double length = c.reference.length();
  // An end is kept as it is where the reference already ends on the closing edge (a lane's own
  // end edge, however skewed). Elsewhere it is cut across the reference, never before a bound
  // starts or after one ends, so that the cross-section meets both: lanelets side by side
  // rarely start on one line, and a kinked closing edge would leave the reference's end outside.
  auto onEdge = [](Point2 a, Point2 b, Point2 p) { return Polyline({a, b}).project(p).distance < 1e-6; };
  const bool cutStart = s0 > 1e-9 || !onEdge(c.left.front(), c.right.front(), c.reference.front());
  const bool cutEnd = s1 < length - 1e-9 || !onEdge(c.left.back(), c.right.back(), c.reference.back());
  if (!cutStart && !cutEnd) return;
  if (cutStart) {
    s0 = std::max({s0, nearEnd(c.reference, c.left.front(), true), nearEnd(c.reference, c.right.front(), true)});
  }
  if (cutEnd) {
    s1 = std::min({s1, nearEnd(c.reference, c.left.back(), false), nearEnd(c.reference, c.right.back(), false)});
  }
  s0 = std::clamp(s0, 0.0, length);
  s1 = std::clamp(s1, s0, length);
  const double l0 = cutStart ? crossSection(c.reference, c.left, s0, true) : 0.0;
  const double l1 = cutEnd ? crossSection(c.reference, c.left, s1, true) : c.left.length();
  const double r0 = cutStart ? crossSection(c.reference, c.right, s0, false) : 0.0;
  const double r1 = cutEnd ? crossSection(c.reference, c.right, s1, false) : c.right.length();
  Polyline reference = c.reference.slice(s0, s1);
  std::vector<double> speeds;
  speeds.reserve(reference.size());
  for (const double s : reference.arcLengths()) speeds.push_back(c.speedLimitAt(s0 + s));
  c.left = c.left.slice(l0, std::max(l0, l1));
  c.right = c.right.slice(r0, std::max(r0, r1));
  c.reference = std::move(reference);
  c.speedLimits = std::move(speeds);
  c.egoLaneEnd = std::clamp(c.egoLaneEnd - s0, 0.0, s1 - s0);
}

/// A simple polygon (CGAL) with the reference inside: its start inside (or, as both ends lie
/// on the closing edges, within a micrometre of the outline) and no crossing of the outline.
bool valid(const Corridor& c) {
  if (c.reference.size() < 2 || c.left.size() < 2 || c.right.size() < 2) return false;
  const std::vector<Point2> ring = c.outline();
  if (ring.size() < 3 || !isSimplePolygon(ring)) return false;
  std::vector<Point2> reference = c.reference.points();
  // Ends on the closing edges: step them a micrometre inwards along the reference, so that
  // rounding cannot put them outside.
  const double length = c.reference.length();
  if (length > 1e-5) {
    reference.front() = c.reference.pointAt(1e-6);
    reference.back() = c.reference.pointAt(length - 1e-6);
  }
  return polygonContainsPolyline(ring, reference);
}

/// Drops the lanelets of a list whose centre line starts beyond the corridor's end.
void dropBeyondEnd(const LaneletMap& map, const Polyline& before, double end, std::vector<LaneletRef>& lanelets) {
  while (lanelets.size() > 1 && before.project(map.directedAt(lanelets.back()).centre.front()).s > end + 1e-6) {
    lanelets.pop_back();
  }
}

/// Real maps have lanelets with bounds that cross (a curb's end bent back, a lane drawn over its
/// neighbour): a corridor that is not a simple polygon with its reference inside is shortened
/// to its longest prefix that is (bisection to 1 cm). false if not even its first metre is.
bool keepValidPrefix(const LaneletMap& map, Corridor& c) {
  if (valid(c)) return true;
  constexpr double kShortest = 1.0;
  const double length = c.length();
  auto prefix = [&](double s) {
    Corridor p = c;
    slice(p, 0.0, s);
    return p;
  };
  if (length < kShortest || !valid(prefix(kShortest))) return false;
  double good = kShortest;
  double bad = length;
  while (bad - good > 0.01) {
    const double mid = 0.5 * (good + bad);
    (valid(prefix(mid)) ? good : bad) = mid;
  }
  const Polyline before = c.reference;
  c = prefix(good);
  dropBeyondEnd(map, before, good, c.lanelets);
  dropBeyondEnd(map, before, good, c.targetLanelets);
  return true;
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
  slice(c, offset, c.reference.length());
  if (!keepValidPrefix(map, c)) return std::nullopt;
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
             std::none_of(c.lanelets.begin(), c.lanelets.end(), [&](const LaneletRef& r) { return r.id == s.id; });
    });
    if (next == d.successors.end()) break;
    cur = *next;
    c.lanelets.push_back(cur);
    length += map.directedAt(cur).centre.length();
  }
  fillGeometry(map, c.lanelets, c);
  c.egoLaneEnd = c.reference.length();
  slice(c, startOffset(map, start, options), c.reference.length());
  // A lane without a route is still a corridor: shortened where its geometry breaks, and empty
  // (no bounds) if even its first metre is broken.
  if (!keepValidPrefix(map, c)) c = Corridor{};
  return c;
}

std::optional<Corridor> laneChangeCorridor(const LaneletMap& map, const Route& route,
                                           LaneletRef ego, Side side, double cutAfter,
                                           const CorridorOptions& options) {
  if (map.directed(ego) == nullptr) return std::nullopt;
  const auto target = changeTarget(map, ego, side);
  if (!target) return std::nullopt;

  // Target lane: along the route if it is on it, else simply down the lane (untrimmed: the
  // whole corridor is sliced at the end).
  CorridorOptions whole = options;
  whole.from.reset();
  const double offset = startOffset(map, ego, options);
  whole.maxLength += offset;
  if (options.from) cutAfter += map.directedAt(ego).centre.project(*options.from).s;
  std::optional<Corridor> targetLane;
  if (route.contains(*target)) targetLane = followLaneCorridor(map, route, *target, whole);
  if (!targetLane) targetLane = laneCorridor(map, *target, whole);
  if (targetLane->reference.size() < 2) return std::nullopt;
  // Ego lane up to the cut (never a lanelet twice).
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
    if (std::any_of(egoLane.lanelets.begin(), egoLane.lanelets.end(), [&](const LaneletRef& r) { return r.id == next->id; })) {
      break;
    }
    cur = *next;
    egoLane.lanelets.push_back(cur);
    length += map.directedAt(cur).centre.length();
  }
  fillGeometry(map, egoLane.lanelets, egoLane);

  Corridor c;
  c.kind = side == Side::Left ? Corridor::Kind::LaneChangeLeft : Corridor::Kind::LaneChangeRight;
  c.lanelets = egoLane.lanelets;
  c.targetLanelets = targetLane->lanelets;
  c.reference = targetLane->reference;
  c.speedLimits = targetLane->speedLimits;
  c.laneChangesNeeded = targetLane->laneChangesNeeded;
  // Along the target lane's reference: where the ego lane starts, where it is cut (never past
  // the end of either lane: a target lane shorter than the cut ends the ego part with it).
  const Polyline& tc = c.reference;
  const double targetLength = tc.length();
  const double start = std::clamp(tc.project(egoLane.reference.front()).s, 0.0, targetLength);
  const Point2 cutPoint = egoLane.reference.pointAt(std::min(cutAfter, egoLane.reference.length()));
  const double egoEnd = tc.project(egoLane.reference.back()).s;
  const double cut = std::clamp(std::min(tc.project(cutPoint).s, egoEnd), start, targetLength);
  // The far bound is the target lane's; the near one follows the ego lane's outer bound up to
  // the cut's cross-section and then the target lane's inner bound (the shared line).
  const bool left = side == Side::Left;
  const Polyline& egoOuter = left ? egoLane.right : egoLane.left;
  const Polyline& targetInner = left ? targetLane->right : targetLane->left;
  Polyline near = egoOuter.slice(0.0, crossSection(tc, egoOuter, cut, !left));
  near.append(targetInner.slice(crossSection(tc, targetInner, cut, !left), targetInner.length()));
  (left ? c.left : c.right) = left ? targetLane->left : targetLane->right;
  (left ? c.right : c.left) = std::move(near);
  c.egoLaneEnd = cut;
  // Start where both lanes run side by side, then (with options.from) behind the ego.
  slice(c, start, targetLength);
  if (options.from) slice(c, c.reference.project(*options.from).s - options.behind, c.reference.length());
  if (!keepValidPrefix(map, c)) return std::nullopt;
  return c;
}

}  // namespace arbiter::geometry
