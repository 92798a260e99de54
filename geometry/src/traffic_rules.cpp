// The traffic-rule index (traffic_rules.hpp): what the map's regulatory elements, signs, lights,
// stop lines and intersections say, per directed lanelet, plus the conflicts found from the
// lanelet geometry. Overlaps are measured with our own segment tests on cross-sections of the
// lanelets (no polygon Boolean operations: CGAL's are GPL).

#include "arbiter/geometry/traffic_rules.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <map>
#include <numbers>
#include <numeric>
#include <set>
#include <stdexcept>
#include <unordered_map>
#include <unordered_set>

#include "vehicle_rules.hpp"

namespace arbiter::geometry {

std::string toString(StopReason reason) {
  switch (reason) {
    case StopReason::TrafficLight: return "traffic_light";
    case StopReason::Yield: return "yield";
    case StopReason::Stop: return "stop";
    case StopReason::AllWayStop: return "all_way_stop";
    case StopReason::StopLine: return "stop_line";
  }
  return "stop_line";
}

std::string toString(RightOfWay who) {
  switch (who) {
    case RightOfWay::Unknown: return "unknown";
    case RightOfWay::Ours: return "ours";
    case RightOfWay::Theirs: return "theirs";
    case RightOfWay::BySignal: return "by_signal";
    case RightOfWay::AllWayStop: return "all_way_stop";
  }
  return "unknown";
}

std::string toString(PriorityBasis basis) {
  switch (basis) {
    case PriorityBasis::None: return "none";
    case PriorityBasis::RightOfWayElement: return "right_of_way_element";
    case PriorityBasis::AllWayStopElement: return "all_way_stop_element";
    case PriorityBasis::TrafficLights: return "traffic_lights";
    case PriorityBasis::Signs: return "signs";
    case PriorityBasis::RightBeforeLeft: return "right_before_left";
    case PriorityBasis::TurnRule: return "turn_rule";
  }
  return "none";
}

std::string toString(Turn turn) {
  switch (turn) {
    case Turn::Unknown: return "unknown";
    case Turn::Straight: return "straight";
    case Turn::Left: return "left";
    case Turn::Right: return "right";
  }
  return "unknown";
}

namespace {

constexpr double kDegree = std::numbers::pi / 180.0;

// --- Geometry: rings, containment, cross-sections -----------------------------------------------

/// A lanelet's outline: left bound, then the right bound backwards; consecutive duplicates gone.
struct Ring {
  std::vector<Point2> points;
  BoundingBox box;
};

Ring outline(const Polyline& left, const Polyline& right) {
  std::vector<Point2> pts = left.points();
  pts.insert(pts.end(), right.points().rbegin(), right.points().rend());
  pts = removeConsecutiveDuplicates(pts);
  while (pts.size() > 1 && distance(pts.front(), pts.back()) <= 1e-6) pts.pop_back();
  Ring r;
  for (const Point2& p : pts) r.box.extend(p);
  r.points = std::move(pts);
  return r;
}

/// Even-odd crossing test: valid for any ring, also a self-touching or self-crossing one (the
/// parts covered twice count as outside, which only matters for broken lanelets).
bool inside(const Ring& ring, Point2 p) {
  if (!ring.box.contains(p) || ring.points.size() < 3) return false;
  bool in = false;
  const std::size_t n = ring.points.size();
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const Point2 a = ring.points[i];
    const Point2 b = ring.points[j];
    if ((a.y > p.y) != (b.y > p.y)) {
      const double x = a.x + (p.y - a.y) * (b.x - a.x) / (b.y - a.y);
      if (p.x < x) in = !in;
    }
  }
  return in;
}

/// Parameter t in [0, 1] along ab where it meets cd (closed segments; parallel ones never).
std::optional<double> meet(Point2 a, Point2 b, Point2 c, Point2 d) {
  const Point2 r = b - a;
  const Point2 s = d - c;
  const double denom = cross(r, s);
  if (std::abs(denom) < 1e-12) return std::nullopt;
  const double t = cross(c - a, s) / denom;
  const double u = cross(c - a, r) / denom;
  constexpr double eps = 1e-9;
  if (t < -eps || t > 1.0 + eps || u < -eps || u > 1.0 + eps) return std::nullopt;
  return std::clamp(t, 0.0, 1.0);
}

/// Length of segment ab inside the ring: split at every crossing with the ring, then each piece
/// is inside or outside as its midpoint is (robust where ab ends on the ring).
double insideLength(const Ring& ring, Point2 a, Point2 b) {
  BoundingBox seg;
  seg.extend(a);
  seg.extend(b);
  if (!seg.intersects(ring.box)) return 0.0;
  std::vector<double> ts{0.0, 1.0};
  const std::size_t n = ring.points.size();
  for (std::size_t i = 0; i < n; ++i) {
    if (auto t = meet(a, b, ring.points[i], ring.points[(i + 1) % n])) ts.push_back(*t);
  }
  std::sort(ts.begin(), ts.end());
  const double len = distance(a, b);
  double total = 0.0;
  for (std::size_t i = 0; i + 1 < ts.size(); ++i) {
    if (ts[i + 1] - ts[i] < 1e-12) continue;
    if (inside(ring, lerp(a, b, 0.5 * (ts[i] + ts[i + 1])))) total += (ts[i + 1] - ts[i]) * len;
  }
  return total;
}

/// Cross-sections of a lanelet in its stored direction: at relative position f the segment from
/// the left bound to the right bound at the same fraction of their lengths (as the centre line
/// is built).
struct Sections {
  const Lanelet* lanelet;
  std::pair<Point2, Point2> at(double f) const {
    return {lanelet->left.pointAt(f * lanelet->left.length()),
            lanelet->right.pointAt(f * lanelet->right.length())};
  }
  double s(double f) const {
    const auto [l, r] = at(f);
    return lanelet->centre.project(lerp(l, r, 0.5)).s;
  }
};

/// Arc lengths along the lanelet (stored direction) where the ring covers more than minWidth of
/// its cross-section: the hull of all such places, or nullopt.
std::optional<Interval> overlapOn(const Lanelet& lanelet, const Ring& other,
                                  const TrafficRuleOptions& options) {
  const Sections sections{&lanelet};
  const double length = lanelet.centre.length();
  if (length <= 0.0) return std::nullopt;
  const int n = std::max(2, static_cast<int>(std::ceil(length / options.sampleSpacing)));
  auto covered = [&](double f) {
    const auto [l, r] = sections.at(f);
    return insideLength(other, l, r) > options.minOverlapWidth;
  };
  int first = -1;
  int last = -1;
  for (int k = 0; k <= n; ++k) {
    if (covered(static_cast<double>(k) / n)) {
      if (first < 0) first = k;
      last = k;
    }
  }
  if (first < 0) return std::nullopt;
  // Refine both ends by bisection between a covered and an uncovered section (to ~2 cm).
  const int steps = std::max(1, static_cast<int>(std::ceil(std::log2(options.sampleSpacing / 0.02))));
  auto refine = [&](double outside, double in) {
    for (int i = 0; i < steps; ++i) {
      const double mid = 0.5 * (outside + in);
      (covered(mid) ? in : outside) = mid;
    }
    return in;
  };
  const double f0 = first == 0 ? 0.0 : refine(static_cast<double>(first - 1) / n, static_cast<double>(first) / n);
  const double f1 = last == n ? 1.0 : refine(static_cast<double>(last + 1) / n, static_cast<double>(last) / n);
  const double s0 = f0 <= 0.0 ? 0.0 : sections.s(f0);
  const double s1 = f1 >= 1.0 ? length : sections.s(f1);
  // A corner that pokes in over a few centimetres of the lanelet's length is a touch too.
  if (std::abs(s1 - s0) < options.minOverlapWidth) return std::nullopt;
  return Interval{std::min(s0, s1), std::max(s0, s1)};
}

/// An interval of the stored direction seen from a directed lanelet.
Interval directed(Interval i, bool inverted, double length) {
  return inverted ? Interval{length - i.max, length - i.min} : i;
}

/// First arc length along the centre line where the line meets it.
std::optional<double> crossingS(const Polyline& centre, const Polyline& line) {
  std::optional<double> best;
  const auto& arc = centre.arcLengths();
  for (std::size_t i = 0; i + 1 < centre.size(); ++i) {
    for (std::size_t j = 0; j + 1 < line.size(); ++j) {
      if (auto t = meet(centre[i], centre[i + 1], line[j], line[j + 1])) {
        const double s = arc[i] + *t * (arc[i + 1] - arc[i]);
        if (!best || s < *best) best = s;
      }
    }
  }
  return best;
}

double headingNear(const Polyline& centre, bool atStart) {
  // Over the first (last) two metres, so that a kinked end vertex does not decide.
  const double len = centre.length();
  const double a = atStart ? 0.0 : std::max(0.0, len - 2.0);
  const double b = atStart ? std::min(len, 2.0) : len;
  const Point2 d = centre.pointAt(b) - centre.pointAt(a);
  return std::atan2(d.y, d.x);
}

bool isPedestrian(const Lanelet& l) {
  static const std::set<std::string> pedestrian{"crosswalk", "walkway", "sidewalk", "stairs"};
  if (pedestrian.count(l.subtype)) return true;
  const auto it = l.attributes.find("laneletType");  // CommonRoad: every type of the lanelet
  return it != l.attributes.end() &&
         (it->second.find("crosswalk") != std::string::npos || it->second.find("sidewalk") != std::string::npos);
}

bool isCrosswalk(const Lanelet& l) {
  if (l.subtype == "crosswalk") return true;
  const auto it = l.attributes.find("laneletType");
  return it != l.attributes.end() && it->second.find("crosswalk") != std::string::npos;
}

struct PairHash {
  std::size_t operator()(const std::pair<Id, Id>& p) const {
    return std::hash<Id>{}(p.first) * 1'000'003u ^ std::hash<Id>{}(p.second);
  }
};
std::pair<Id, Id> ordered(Id a, Id b) { return a < b ? std::pair{a, b} : std::pair{b, a}; }

bool lightShowsFor(const std::string& direction, Turn turn) {
  if (direction.empty() || direction == "all" || turn == Turn::Unknown) return true;
  switch (turn) {
    case Turn::Left: return direction.find("left") != std::string::npos || direction.find("Left") != std::string::npos;
    case Turn::Right: return direction.find("ight") != std::string::npos;
    case Turn::Straight: return direction.find("traight") != std::string::npos;
    case Turn::Unknown: return true;
  }
  return true;
}

/// What an intersection lanelet's approach is governed by.
struct Approach {
  std::vector<Id> lights;
  struct Role {
    Id element = 0;
    bool rightOfWay = false;
    bool fallback = false;
  };
  std::vector<Role> roles;       ///< Lanelet2 right_of_way memberships
  std::vector<Id> allWayStops;   ///< Lanelet2 all_way_stop elements
  detail::SignMeaning sign = detail::SignMeaning::None;
  std::optional<Id> signSource;
  const Intersection* intersection = nullptr;  ///< CommonRoad: the declared intersection...
  const IntersectionIncoming* incoming = nullptr;  ///< ...and the incoming it comes from
  Turn turn = Turn::Unknown;
  double heading = 0.0;  ///< heading where the conflicting lanelet (or its chain) starts
};

int rank(detail::SignMeaning m) {
  switch (m) {
    case detail::SignMeaning::Priority: return 2;
    case detail::SignMeaning::None: return 1;
    default: return 0;  // yield, stop, all-way stop
  }
}

void mergeSign(Approach& a, detail::SignMeaning m, Id source) {
  using detail::SignMeaning;
  auto strength = [](SignMeaning s) {
    switch (s) {
      case SignMeaning::AllWayStop: return 4;
      case SignMeaning::Stop: return 3;
      case SignMeaning::Yield: return 2;
      case SignMeaning::Priority: return 1;
      case SignMeaning::None: return 0;
    }
    return 0;
  };
  if (strength(m) > strength(a.sign)) {
    a.sign = m;
    a.signSource = source;
  }
}

}  // namespace

// --- The index -------------------------------------------------------------------------------

struct TrafficRuleIndex::Data {
  std::vector<LaneletRules> rules;
  std::map<LaneletRef, std::size_t> byRef;
  std::vector<TrafficLight> lights;
  std::unordered_map<Id, std::size_t> lightIndex;
  std::vector<IntersectionInfo> intersections;
  std::unordered_map<Id, std::size_t> intersectionIndex;
  std::vector<LoadIssue> issues;
};

namespace detail {

class TrafficRuleBuilder {
 public:
  TrafficRuleBuilder(const LaneletMap& map, const TrafficRuleOptions& options, TrafficRuleIndex::Data& out)
      : map_(map), options_(options), out_(out) {}

  void build() {
    for (const DirectedLanelet& d : map_.directedLanelets()) {
      LaneletRules r;
      r.lanelet = d.ref;
      r.speedLimit = d.lanelet->speedLimit;
      out_.byRef.emplace(d.ref, out_.rules.size());
      out_.rules.push_back(std::move(r));
    }
    indexDeclaredIntersections();
    buildLights();
    buildStopLines();
    buildOverlaps();
    buildIntersections();
    moveImplicitStopsInsideIntersections();
    buildPriorities();
    for (LaneletRules& r : out_.rules) {
      std::sort(r.stopLines.begin(), r.stopLines.end(),
                [](const StopLine& a, const StopLine& b) { return a.s < b.s; });
      std::sort(r.conflicts.begin(), r.conflicts.end(), [](const Conflict& a, const Conflict& b) {
        return std::tie(a.ours.min, a.other) < std::tie(b.ours.min, b.other);
      });
      std::sort(r.crosswalks.begin(), r.crosswalks.end(),
                [](const CrosswalkCrossing& a, const CrosswalkCrossing& b) { return a.s.min < b.s.min; });
    }
  }

 private:
  LaneletRules& rules(LaneletRef ref) const { return out_.rules[out_.byRef.at(ref)]; }
  std::vector<LaneletRef> directions(Id id) const {
    std::vector<LaneletRef> refs;
    for (const bool inverted : {false, true}) {
      if (map_.directed({id, inverted}) != nullptr) refs.push_back({id, inverted});
    }
    return refs;
  }
  void warn(const char* element, Id id, std::string message) {
    out_.issues.push_back({LoadIssue::Severity::Warning, map_.source(), element, id, std::move(message), {}});
  }

  // CommonRoad intersections: which incoming a lanelet leads from, and which turn it is.
  void indexDeclaredIntersections() {
    for (const Intersection& x : map_.intersections()) {
      for (const IntersectionIncoming& in : x.incomings) {
        for (Id id : in.lanelets) incomingOf_[id] = {&x, &in};
        for (const auto& [list, turn] : {std::pair{&in.successorsRight, Turn::Right},
                                         std::pair{&in.successorsStraight, Turn::Straight},
                                         std::pair{&in.successorsLeft, Turn::Left}}) {
          for (Id id : *list) {
            turnOf_[id] = {&x, &in, turn};
            insideDeclared_[id] = x.id;
          }
        }
      }
    }
  }

  // --- Traffic lights ------------------------------------------------------------------------
  void buildLights() {
    for (const RegulatoryElement& e : map_.regulatoryElements()) {
      if (e.kind != RegulatoryElement::Kind::TrafficLight) continue;
      TrafficLight light;
      light.id = e.id;
      light.position = e.position;
      light.program = e.program;
      light.active = e.active;
      light.direction = e.direction;
      if (const auto it = e.members.find("refers"); it != e.members.end()) {
        light.bulbs = it->second;
        for (Id way : it->second) {
          const LineString* line = map_.lineString(way);
          if (line != nullptr && !line->polyline.empty() && !light.position) {
            light.position = line->polyline.pointAt(0.5 * line->polyline.length());
          }
        }
      }
      out_.lightIndex[e.id] = out_.lights.size();
      out_.lights.push_back(std::move(light));
    }
    for (const DirectedLanelet& d : map_.directedLanelets()) {
      for (Id id : lightsOf(*d.lanelet)) {
        const auto it = out_.lightIndex.find(id);
        if (it == out_.lightIndex.end()) continue;
        out_.lights[it->second].controls.push_back(d.ref);
        rules(d.ref).trafficLights.push_back(id);
      }
    }
  }

  /// Lights a lanelet itself stops at: Lanelet2 traffic_light elements it refers to, CommonRoad
  /// trafficLightRefs and the lights of its <stopLine>.
  std::vector<Id> lightsOf(const Lanelet& l) const {
    std::vector<Id> ids;
    auto add = [&](Id id) {
      if (std::find(ids.begin(), ids.end(), id) == ids.end()) ids.push_back(id);
    };
    for (Id id : l.regulatoryElements) {
      const RegulatoryElement* e = map_.regulatoryElement(id);
      if (e != nullptr && e->kind == RegulatoryElement::Kind::TrafficLight) add(id);
    }
    if (l.stopLine) {
      for (Id id : l.stopLine->lights) add(id);
    }
    return ids;
  }

  // --- Stop lines ----------------------------------------------------------------------------
  void addStop(const DirectedLanelet& d, const std::vector<const LineString*>& lines, StopLine base,
               const char* element, Id elementId) {
    bool placed = false;
    for (const LineString* line : lines) {
      std::optional<double> s = crossingS(d.centre, line->polyline);
      if (!s && line->polyline.size() >= 2) {
        // A line that stops just short of the centre line (drawn over the lane's width only).
        const double mid = 0.5 * line->polyline.length();
        const Polyline::Projection p = d.centre.project(line->polyline.pointAt(mid));
        if (p.distance <= 1.0) s = p.s;
      }
      if (!s) continue;
      StopLine stop = base;
      stop.line = line->polyline;
      stop.s = *s;
      rules(d.ref).stopLines.push_back(std::move(stop));
      placed = true;
    }
    if (placed) return;
    if (!lines.empty()) {
      warn(element, elementId,
           "none of its stop lines crosses lanelet " + std::to_string(d.ref.id) +
               (d.ref.inverted ? " (inverted)" : "") + "; the lanelet's end is taken as its stop line");
    }
    StopLine stop = base;
    stop.line = Polyline({d.left.back(), d.right.back()});
    stop.s = d.centre.length();
    stop.atLaneletEnd = true;
    rules(d.ref).stopLines.push_back(std::move(stop));
  }

  std::vector<const LineString*> refLines(const RegulatoryElement& e) const {
    std::vector<const LineString*> lines;
    if (const auto it = e.members.find("ref_line"); it != e.members.end()) {
      for (Id id : it->second) {
        if (const LineString* l = map_.lineString(id)) lines.push_back(l);
      }
    }
    return lines;
  }

  static bool member(const RegulatoryElement& e, const char* role, Id lanelet) {
    const auto it = e.members.find(role);
    return it != e.members.end() && std::find(it->second.begin(), it->second.end(), lanelet) != it->second.end();
  }

  /// The strongest right-of-way meaning among an element's signs.
  static detail::SignMeaning meaningOf(const RegulatoryElement& e) {
    Approach a;
    for (const std::string& sign : e.signs) mergeSign(a, detail::signMeaning(sign), e.id);
    return a.sign;
  }

  void buildStopLines() {
    for (const DirectedLanelet& d : map_.directedLanelets()) {
      const Lanelet& l = *d.lanelet;
      std::set<Id> lightsWithLine;
      if (l.stopLine) {
        // CommonRoad <stopLine>: one line, as many reasons as it references.
        std::vector<StopLine> stops;
        for (Id light : l.stopLine->lights) {
          stops.push_back({{}, 0.0, StopReason::TrafficLight, light, light, false, false});
          lightsWithLine.insert(light);
        }
        for (Id sign : l.stopLine->signs) {
          const RegulatoryElement* e = map_.regulatoryElement(sign);
          const auto m = e != nullptr ? meaningOf(*e) : detail::SignMeaning::None;
          if (m == detail::SignMeaning::Stop) stops.push_back({{}, 0.0, StopReason::Stop, {}, sign, false, false});
          if (m == detail::SignMeaning::Yield) stops.push_back({{}, 0.0, StopReason::Yield, {}, sign, false, false});
          if (m == detail::SignMeaning::AllWayStop) stops.push_back({{}, 0.0, StopReason::AllWayStop, {}, sign, false, false});
        }
        if (stops.empty()) stops.push_back({{}, 0.0, StopReason::StopLine, {}, l.id, false, false});
        LineString line;
        line.polyline = l.stopLine->line;
        std::vector<const LineString*> lines;
        if (line.polyline.size() >= 2) lines.push_back(&line);
        for (const StopLine& s : stops) addStop(d, lines, s, "lanelet", l.id);
      }
      for (Id id : l.regulatoryElements) {
        const RegulatoryElement* e = map_.regulatoryElement(id);
        if (e == nullptr) continue;
        const bool fallback = e->attributes.count("fallback") && e->attributes.at("fallback") == "yes";
        switch (e->kind) {
          case RegulatoryElement::Kind::TrafficLight:
            if (!lightsWithLine.count(id)) {
              addStop(d, refLines(*e), {{}, 0.0, StopReason::TrafficLight, id, id, false, false}, "regulatory element", id);
            }
            break;
          case RegulatoryElement::Kind::RightOfWay:
            if (member(*e, "yield", l.id)) {
              const bool stopSign = meaningOf(*e) == detail::SignMeaning::Stop;
              addStop(d, refLines(*e), {{}, 0.0, stopSign ? StopReason::Stop : StopReason::Yield, {}, id, false, fallback},
                      "regulatory element", id);
            }
            break;
          case RegulatoryElement::Kind::AllWayStop:
            addStop(d, refLines(*e), {{}, 0.0, StopReason::AllWayStop, {}, id, false, fallback}, "regulatory element", id);
            break;
          case RegulatoryElement::Kind::TrafficSign: {
            if (l.stopLine && std::find(l.stopLine->signs.begin(), l.stopLine->signs.end(), id) != l.stopLine->signs.end()) {
              break;  // already placed on the lanelet's <stopLine>
            }
            const auto m = meaningOf(*e);
            // A stop or yield sign without a line: stop at the lanelet's end (or its ref_line).
            const bool commonRoad = map_.format().rfind("commonroad", 0) == 0;
            if (m == detail::SignMeaning::Stop || m == detail::SignMeaning::Yield || m == detail::SignMeaning::AllWayStop) {
              // CommonRoad signs refer to the lanelets they stand on; only an incoming lanelet
              // (or one that leads nowhere else) ends at the intersection.
              if (commonRoad && !incomingOf_.count(l.id) && !d.successors.empty()) break;
              const StopReason reason = m == detail::SignMeaning::Stop    ? StopReason::Stop
                                        : m == detail::SignMeaning::Yield ? StopReason::Yield
                                                                          : StopReason::AllWayStop;
              addStop(d, refLines(*e), {{}, 0.0, reason, {}, id, false, fallback}, "regulatory element", id);
            }
            break;
          }
          default: break;
        }
      }
    }
  }

  // --- Overlaps: conflicts and crosswalks ---------------------------------------------------
  void buildOverlaps() {
    const auto& lanelets = map_.lanelets();
    std::vector<Ring> rings;
    rings.reserve(lanelets.size());
    for (const Lanelet& l : lanelets) rings.push_back(outline(l.left, l.right));

    // Related pairs are never conflicts; pairs sharing a predecessor diverge (not a conflict).
    std::unordered_set<std::pair<Id, Id>, PairHash> related;
    for (const DirectedLanelet& d : map_.directedLanelets()) {
      for (const auto* list : {&d.successors, &d.predecessors}) {
        for (const LaneletRef& r : *list) related.insert(ordered(d.ref.id, r.id));
      }
      for (std::size_t i = 0; i < d.successors.size(); ++i) {
        for (std::size_t j = i + 1; j < d.successors.size(); ++j) {
          related.insert(ordered(d.successors[i].id, d.successors[j].id));
        }
      }
      for (const auto& n : {d.leftNeighbour, d.rightNeighbour}) {
        if (n) related.insert(ordered(d.ref.id, n->lanelet.id));
      }
    }

    // Sweep over x: only pairs whose boxes overlap are measured.
    std::vector<std::size_t> order(lanelets.size());
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return rings[a].box.min.x < rings[b].box.min.x; });
    for (std::size_t oi = 0; oi < order.size(); ++oi) {
      const std::size_t i = order[oi];
      for (std::size_t oj = oi + 1; oj < order.size(); ++oj) {
        const std::size_t j = order[oj];
        if (rings[j].box.min.x > rings[i].box.max.x) break;
        if (!rings[i].box.intersects(rings[j].box)) continue;
        const Lanelet& a = lanelets[i];
        const Lanelet& b = lanelets[j];
        if (a.id == b.id || related.count(ordered(a.id, b.id))) continue;
        const bool pa = isPedestrian(a);
        const bool pb = isPedestrian(b);
        if (pa && pb) continue;
        if (pa || pb) {
          const Lanelet& road = pa ? b : a;
          const Lanelet& walk = pa ? a : b;
          if (!isCrosswalk(walk)) continue;
          const auto on = overlapOn(road, rings[pa ? i : j], options_);
          if (!on) continue;
          for (const LaneletRef& r : directions(road.id)) {
            rules(r).crosswalks.push_back(
                {walk.id, directed(*on, r.inverted, road.centre.length()), rings[pa ? i : j].points});
          }
          crosswalksOf_[road.id].push_back(walk.id);
          continue;
        }
        const auto onA = overlapOn(a, rings[j], options_);
        if (!onA) continue;
        const auto onB = overlapOn(b, rings[i], options_);
        if (!onB) continue;
        for (const LaneletRef& ra : directions(a.id)) {
          for (const LaneletRef& rb : directions(b.id)) {
            addConflict(ra, rb, directed(*onA, ra.inverted, a.centre.length()),
                        directed(*onB, rb.inverted, b.centre.length()));
            addConflict(rb, ra, directed(*onB, rb.inverted, b.centre.length()),
                        directed(*onA, ra.inverted, a.centre.length()));
          }
        }
        conflictPairs_.emplace_back(a.id, b.id);
      }
    }
  }

  void addConflict(LaneletRef self, LaneletRef other, Interval ours, Interval theirs) {
    const DirectedLanelet& d = map_.directedAt(self);
    const DirectedLanelet& o = map_.directedAt(other);
    Conflict c;
    c.other = other;
    c.ours = ours;
    c.theirs = theirs;
    const bool merging = std::any_of(d.successors.begin(), d.successors.end(), [&](const LaneletRef& s) {
      return std::find(o.successors.begin(), o.successors.end(), s) != o.successors.end();
    });
    c.kind = merging ? Conflict::Kind::Merging : Conflict::Kind::Crossing;
    rules(self).conflicts.push_back(std::move(c));
  }

  // --- Intersections -------------------------------------------------------------------------
  /// Intersections are the clusters of conflicting lanelets (union-find over the conflict
  /// pairs). A cluster that holds lanelets a CommonRoad <intersection> declares inside belongs
  /// to it (intersections are often split into several lanelets in a row, and the file lists
  /// only the first ones); the others are derived (Lanelet2). A derived intersection reaches
  /// back to the stop lines of its approaches, and those approaches are its incoming lanelets.
  void buildIntersections() {
    std::unordered_map<Id, Id> parent;
    std::function<Id(Id)> root = [&](Id id) {
      auto [it, inserted] = parent.try_emplace(id, id);
      if (it->second == id) return id;
      const Id r = root(it->second);
      parent[id] = r;
      return r;
    };
    auto unite = [&](Id a, Id b) {
      const Id ra = root(a);
      const Id rb = root(b);
      if (ra != rb) parent[std::max(ra, rb)] = std::min(ra, rb);
    };
    std::unordered_set<Id> declaredIncoming;
    for (const Intersection& x : map_.intersections()) {
      std::optional<Id> first;
      for (const IntersectionIncoming& in : x.incomings) {
        declaredIncoming.insert(in.lanelets.begin(), in.lanelets.end());
        for (const auto* list : {&in.successorsRight, &in.successorsStraight, &in.successorsLeft}) {
          for (Id id : *list) {
            if (first) unite(*first, id);
            else first = root(id);
          }
        }
      }
    }
    for (const auto& [a, b] : conflictPairs_) {
      if (declaredIncoming.count(a) || declaredIncoming.count(b)) continue;  // they lead in
      unite(a, b);
    }
    // Reach back from every conflicting lanelet, over at most intersectionReach metres of
    // lanelets without conflicts, to its approach's stop line or to another conflicting
    // lanelet: the lanelets in between (a crosswalk, the first metres after the stop line, a
    // piece of a turn between two conflict zones) are inside the same intersection.
    std::vector<Id> conflicting;
    for (const auto& [id, p] : parent) conflicting.push_back(id);
    for (Id id : conflicting) {
      if (insideDeclared_.count(id)) continue;
      for (const LaneletRef& ref : directions(id)) {
        for (const LaneletRef& p : map_.directedAt(ref).predecessors) {
          if (declaredIncoming.count(p.id)) continue;
          std::vector<Id> between;
          LaneletRef cur = p;
          double behind = 0.0;
          while (rules(cur).stopLines.empty() && !parent.count(cur.id) &&
                 map_.directedAt(cur).predecessors.size() == 1) {
            behind += map_.directedAt(cur).centre.length();
            if (behind > options_.intersectionReach) break;
            between.push_back(cur.id);
            cur = map_.directedAt(cur).predecessors.front();
          }
          const bool conflictBehind = parent.count(cur.id) > 0 && !declaredIncoming.count(cur.id);
          if (behind > options_.intersectionReach || (!conflictBehind && rules(cur).stopLines.empty())) continue;
          for (Id b : between) unite(id, b);
          if (conflictBehind) unite(id, cur.id);
        }
      }
    }
    std::map<Id, std::vector<Id>> clusters;
    for (const auto& [id, p] : parent) clusters[root(id)].push_back(id);

    // Declared intersections first, in file order, with the clusters of their lanelets.
    std::set<Id> claimed;
    for (const Intersection& x : map_.intersections()) {
      std::set<Id> inside;
      for (const auto& [id, owner] : insideDeclared_) {
        if (owner != x.id) continue;
        for (Id member : clusters[root(id)]) {
          const auto other = insideDeclared_.find(member);
          if ((other == insideDeclared_.end() || other->second == x.id) && claimed.insert(member).second) inside.insert(member);
        }
      }
      std::set<LaneletRef> incoming;
      for (const IntersectionIncoming& in : x.incomings) {
        for (Id id : in.lanelets) {
          for (const LaneletRef& r : directions(id)) incoming.insert(r);
        }
      }
      std::set<Id> crosswalks(x.crossings.begin(), x.crossings.end());
      addIntersection(x.id, true, inside, incoming, crosswalks);
    }
    for (auto& [r, members] : clusters) {
      if (claimed.count(members.front())) continue;
      std::set<Id> inside(members.begin(), members.end());
      if (std::any_of(inside.begin(), inside.end(), [&](Id id) { return claimed.count(id) > 0; })) continue;
      std::set<LaneletRef> incoming;
      for (Id id : members) {
        for (const LaneletRef& ref : directions(id)) {
          for (const LaneletRef& p : map_.directedAt(ref).predecessors) {
            if (!inside.count(p.id)) incoming.insert(p);
          }
        }
      }
      addIntersection(*inside.begin(), false, inside, incoming, {});
    }
  }

  void addIntersection(Id id, bool declared, const std::set<Id>& inside, const std::set<LaneletRef>& incoming,
                       std::set<Id> crosswalks) {
    if (out_.intersectionIndex.count(id)) {
      warn("intersection", id, "derived intersection has the id of a declared one; left out");
      return;
    }
    IntersectionInfo info;
    info.id = id;
    info.declared = declared;
    std::set<Id> lights;
    for (Id member : inside) {
      for (const LaneletRef& r : directions(member)) {
        info.lanelets.push_back(r);
        rules(r).intersection = id;
      }
      if (const auto it = crosswalksOf_.find(member); it != crosswalksOf_.end()) {
        crosswalks.insert(it->second.begin(), it->second.end());
      }
    }
    for (const LaneletRef& r : incoming) {
      info.incoming.push_back(r);
      if (!rules(r).approaches && rules(r).intersection != id) rules(r).approaches = id;
      for (Id light : lightsOf(*map_.directedAt(r).lanelet)) lights.insert(light);
    }
    info.trafficLights.assign(lights.begin(), lights.end());
    info.crosswalks.assign(crosswalks.begin(), crosswalks.end());
    out_.intersectionIndex[id] = out_.intersections.size();
    out_.intersections.push_back(std::move(info));
  }

  /// A stop line the map leaves implicit lies at the lanelet's end; on a lanelet inside an
  /// intersection (maps put yield roles and lights on those too) that end lies past the
  /// conflicts, so its start is taken instead.
  void moveImplicitStopsInsideIntersections() {
    for (LaneletRules& r : out_.rules) {
      if (!r.intersection) continue;
      const DirectedLanelet& d = map_.directedAt(r.lanelet);
      for (StopLine& stop : r.stopLines) {
        if (!stop.atLaneletEnd) continue;
        stop.atLaneletEnd = false;
        stop.atLaneletStart = true;
        stop.s = 0.0;
        stop.line = Polyline({d.left.front(), d.right.front()});
      }
    }
  }

  // --- Approaches and turns ------------------------------------------------------------------
  /// The declared turn: CommonRoad successorsLeft/Right/Straight (of this lanelet or of the
  /// intersection lanelets it continues), or a Lanelet2 turn_direction tag.
  std::optional<Turn> declaredTurn(LaneletRef ref) const {
    for (const LaneletRef& r : chainBack(ref)) {
      if (const auto it = turnOf_.find(r.id); it != turnOf_.end() && !r.inverted) return it->second.turn;
      const Lanelet& l = *map_.directedAt(r).lanelet;
      if (const auto t = l.attributes.find("turn_direction"); t != l.attributes.end()) {
        if (t->second == "left") return Turn::Left;
        if (t->second == "right") return Turn::Right;
        if (t->second == "straight") return Turn::Straight;
      }
    }
    return std::nullopt;
  }

  /// ref and the intersection lanelets before it, as long as each has a single predecessor
  /// inside the intersection (nearest first).
  std::vector<LaneletRef> chainBack(LaneletRef ref) const {
    std::vector<LaneletRef> chain{ref};
    std::set<LaneletRef> seen{ref};
    for (;;) {
      const auto& preds = map_.directedAt(chain.back()).predecessors;
      if (preds.size() != 1 || !rules(preds.front()).intersection || !seen.insert(preds.front()).second) break;
      chain.push_back(preds.front());
    }
    return chain;
  }

  /// The last intersection lanelet on from ref (single successors inside the intersection).
  LaneletRef chainEnd(LaneletRef ref) const {
    std::set<LaneletRef> seen{ref};
    for (;;) {
      const auto& succ = map_.directedAt(ref).successors;
      if (succ.size() != 1 || !rules(succ.front()).intersection || !seen.insert(succ.front()).second) return ref;
      ref = succ.front();
    }
  }

  // --- Priorities ----------------------------------------------------------------------------
  /// What one lanelet says about its intersection, added to a; which kinds it says (kFound*).
  static constexpr int kLights = 1, kRoles = 2, kAllWayStops = 4, kSigns = 8, kIncoming = 16;
  int gather(LaneletRef ref, Approach& a) const {
    const Lanelet& l = *map_.directedAt(ref).lanelet;
    int found = 0;
    for (Id id : lightsOf(l)) {
      if (std::find(a.lights.begin(), a.lights.end(), id) == a.lights.end()) a.lights.push_back(id);
      found |= kLights;
    }
    for (Id id : l.regulatoryElements) {
      const RegulatoryElement* e = map_.regulatoryElement(id);
      if (e == nullptr) continue;
      const bool fallback = e->attributes.count("fallback") && e->attributes.at("fallback") == "yes";
      if (e->kind == RegulatoryElement::Kind::RightOfWay) {
        if (member(*e, "right_of_way", l.id)) a.roles.push_back({id, true, fallback});
        else if (member(*e, "yield", l.id)) a.roles.push_back({id, false, fallback});
        else continue;
        found |= kRoles;
      } else if (e->kind == RegulatoryElement::Kind::AllWayStop) {
        a.allWayStops.push_back(id);
        found |= kAllWayStops;
      } else if (e->kind == RegulatoryElement::Kind::TrafficSign) {
        const auto m = meaningOf(*e);
        if (m == detail::SignMeaning::None) continue;
        mergeSign(a, m, id);
        found |= kSigns;
      }
    }
    if (l.stopLine) {
      for (Id sign : l.stopLine->signs) {
        if (const RegulatoryElement* e = map_.regulatoryElement(sign)) {
          const auto m = meaningOf(*e);
          if (m != detail::SignMeaning::None) {
            mergeSign(a, m, sign);
            found |= kSigns;
          }
        }
      }
    }
    if (const auto it = incomingOf_.find(l.id); it != incomingOf_.end() && !ref.inverted) {
      a.intersection = it->second.first;
      a.incoming = it->second.second;
      found |= kIncoming;
    }
    return found;
  }

  /// The approach of a lanelet: what the lanelets behind it say, the heading with which it
  /// enters and how it turns. Inside an intersection the search runs back through the
  /// intersection's lanelets to the first ones outside it (its incoming lanelets) and no
  /// further, and each kind of rule (lights, right-of-way roles, all-way stops, signs, the
  /// CommonRoad incoming) comes from the nearest lanelets that have it: maps put lights on the
  /// approach and right-of-way elements on the intersection lanelets, or the other way round.
  /// Outside intersections the nearest lanelets behind it (itself first) that say anything
  /// decide. Never more than approachDistance metres back.
  const Approach& approach(LaneletRef ref) {
    if (const auto it = approaches_.find(ref); it != approaches_.end()) return it->second;
    Approach a;
    if (const auto it = turnOf_.find(ref.id); it != turnOf_.end() && !ref.inverted) {
      a.intersection = it->second.intersection;
      a.incoming = it->second.incoming;
    }
    const std::optional<Id> inside = rules(ref).intersection;
    std::vector<std::pair<LaneletRef, double>> level{{ref, 0.0}};  // lanelet, metres behind ref's start
    std::set<LaneletRef> seen{ref};
    int found = 0;
    std::optional<LaneletRef> foundAt;   // outside intersections: where the rules came from
    std::optional<LaneletRef> entry;     // inside: the first incoming lanelet reached
    while (!level.empty()) {
      Approach here;
      int said = 0;
      for (const auto& [l, behind] : level) {
        const int s = gather(l, here);
        if (s != 0 && !foundAt) foundAt = l;
        said |= s;
      }
      const int fresh = said & ~found;
      if (fresh & kLights) a.lights = here.lights;
      if (fresh & kRoles) a.roles = here.roles;
      if (fresh & kAllWayStops) a.allWayStops = here.allWayStops;
      if (fresh & kSigns) {
        a.sign = here.sign;
        a.signSource = here.signSource;
      }
      if ((fresh & kIncoming) && a.incoming == nullptr) {
        a.intersection = here.intersection;
        a.incoming = here.incoming;
      }
      found |= said;
      if (!inside && found != 0) break;
      std::vector<std::pair<LaneletRef, double>> next;
      for (const auto& [l, behind] : level) {
        // Inside: only the intersection's own lanelets lead further back.
        if (inside && rules(l).intersection != inside) continue;
        for (const LaneletRef& p : map_.directedAt(l).predecessors) {
          const double further = behind + map_.directedAt(p).centre.length();
          if (further > options_.approachDistance || !seen.insert(p).second) continue;
          if (inside && rules(p).intersection != inside && !entry) entry = p;
          next.emplace_back(p, further);
        }
      }
      level = std::move(next);
    }
    // Entering heading: where the approach ends (the incoming lanelet, or the lanelet whose
    // rules were found), else where the chain of intersection lanelets starts.
    const std::optional<LaneletRef> approachLanelet = inside ? entry : (foundAt && *foundAt != ref ? foundAt : std::nullopt);
    a.heading = approachLanelet ? headingNear(map_.directedAt(*approachLanelet).centre, false)
                                : headingNear(map_.directedAt(chainBack(ref).back()).centre, true);
    if (inside) {
      if (const auto declared = declaredTurn(ref)) {
        a.turn = *declared;
      } else {
        const double change = normalizeAngle(headingNear(map_.directedAt(chainEnd(ref)).centre, false) - a.heading);
        a.turn = change > 35.0 * kDegree ? Turn::Left : change < -35.0 * kDegree ? Turn::Right : Turn::Straight;
      }
    }
    // A CommonRoad light may show for some directions only.
    std::erase_if(a.lights, [&](Id id) {
      const auto it = out_.lightIndex.find(id);
      return it != out_.lightIndex.end() && !lightShowsFor(out_.lights[it->second].direction, a.turn);
    });
    return approaches_.emplace(ref, std::move(a)).first->second;
  }

  /// Priority from everything but the lights. equalStanding: the caller knows the two have the
  /// same standing (both green), which lets the turn rule apply.
  Priority decide(const Approach& a, const Approach& b, bool equalStanding, bool withFallback) const {
    // Lanelet2 right_of_way: one in the right_of_way role, the other in the yield role.
    {
      for (const bool fallbackPass : {false, true}) {
        if (fallbackPass && !withFallback) break;
        for (const Approach::Role& ra : a.roles) {
          if (ra.fallback != fallbackPass) continue;
          for (const Approach::Role& rb : b.roles) {
            if (ra.element != rb.element) continue;
            if (ra.rightOfWay && !rb.rightOfWay) return {RightOfWay::Ours, PriorityBasis::RightOfWayElement, ra.element};
            if (!ra.rightOfWay && rb.rightOfWay) return {RightOfWay::Theirs, PriorityBasis::RightOfWayElement, ra.element};
            equalStanding = true;
          }
        }
      }
      for (Id x : a.allWayStops) {
        if (std::find(b.allWayStops.begin(), b.allWayStops.end(), x) != b.allWayStops.end()) {
          return {RightOfWay::AllWayStop, PriorityBasis::AllWayStopElement, x};
        }
      }
    }
    using detail::SignMeaning;
    const bool bothStop = (a.sign == SignMeaning::Stop || a.sign == SignMeaning::AllWayStop) &&
                          (b.sign == SignMeaning::Stop || b.sign == SignMeaning::AllWayStop);
    if (bothStop) return {RightOfWay::AllWayStop, PriorityBasis::Signs, a.signSource};
    if (rank(a.sign) > rank(b.sign)) {
      return {RightOfWay::Ours, PriorityBasis::Signs, a.sign != SignMeaning::None ? a.signSource : b.signSource};
    }
    if (rank(a.sign) < rank(b.sign)) {
      return {RightOfWay::Theirs, PriorityBasis::Signs, b.sign != SignMeaning::None ? b.signSource : a.signSource};
    }
    if (a.sign != SignMeaning::None) equalStanding = true;
    if (a.intersection != nullptr && a.intersection == b.intersection && a.incoming != nullptr &&
        b.incoming != nullptr && a.incoming != b.incoming) {
      if (a.incoming->leftOf == b.incoming->id) return {RightOfWay::Ours, PriorityBasis::RightBeforeLeft, a.intersection->id};
      if (b.incoming->leftOf == a.incoming->id) return {RightOfWay::Theirs, PriorityBasis::RightBeforeLeft, a.intersection->id};
      equalStanding = true;
    }
    if (equalStanding) return turnRule(a, b);
    return {};
  }

  /// Between opposite approaches (headings over 135 degrees apart) a left turn yields to
  /// traffic going straight or turning right.
  static Priority turnRule(const Approach& a, const Approach& b) {
    if (std::abs(normalizeAngle(b.heading - a.heading)) <= 135.0 * kDegree) return {};
    const bool aLeft = a.turn == Turn::Left;
    const bool bLeft = b.turn == Turn::Left;
    const bool aOther = a.turn == Turn::Straight || a.turn == Turn::Right;
    const bool bOther = b.turn == Turn::Straight || b.turn == Turn::Right;
    if (aLeft && bOther) return {RightOfWay::Theirs, PriorityBasis::TurnRule, std::nullopt};
    if (bLeft && aOther) return {RightOfWay::Ours, PriorityBasis::TurnRule, std::nullopt};
    return {};
  }

  void buildPriorities() {
    std::map<std::pair<Id, Id>, bool> lightConflicts;  // (light, other) -> all permissive so far
    for (LaneletRules& r : out_.rules) {
      if (r.intersection) r.turn = approach(r.lanelet).turn;
    }
    for (LaneletRules& r : out_.rules) {
      for (Conflict& c : r.conflicts) {
        const Approach& a = approach(r.lanelet);
        const Approach& b = approach(c.other);
        c.ourLights = a.lights;
        c.theirLights = b.lights;
        if (!a.lights.empty() && !b.lights.empty()) {
          c.bothGreen = turnRule(a, b);
          c.lightsOff = decide(a, b, false, /*withFallback=*/true);
          const bool shared = std::any_of(a.lights.begin(), a.lights.end(), [&](Id l) {
            return std::find(b.lights.begin(), b.lights.end(), l) != b.lights.end();
          });
          // One light for both: it never separates them, so the rule for both green holds.
          c.priority = shared ? c.bothGreen : Priority{RightOfWay::BySignal, PriorityBasis::TrafficLights, std::nullopt};
          for (Id la : a.lights) {
            for (Id lb : b.lights) {
              if (la == lb) continue;
              auto [it, inserted] = lightConflicts.try_emplace({la, lb}, true);
              it->second = it->second && c.bothGreen.basis == PriorityBasis::TurnRule;
            }
          }
        } else {
          c.priority = decide(a, b, false, /*withFallback=*/true);
        }
      }
    }
    for (const auto& [pair, permissive] : lightConflicts) {
      out_.lights[out_.lightIndex.at(pair.first)].conflicting.push_back({pair.second, permissive});
    }
    checkLeftOf();
  }

  /// isLeftOf against the geometry: the incoming named must come from the left.
  void checkLeftOf() {
    for (const Intersection& x : map_.intersections()) {
      for (const IntersectionIncoming& in : x.incomings) {
        if (!in.leftOf || in.lanelets.empty()) continue;
        const auto other = std::find_if(x.incomings.begin(), x.incomings.end(),
                                        [&](const IntersectionIncoming& o) { return o.id == *in.leftOf; });
        if (other == x.incomings.end() || other->lanelets.empty()) continue;
        const Lanelet* l = map_.lanelet(in.lanelets.front());
        const Lanelet* o = map_.lanelet(other->lanelets.front());
        if (l == nullptr || o == nullptr) continue;
        // Coming from our left, the other drives towards our right: its heading is ours - 90°.
        const double r = normalizeAngle(headingNear(o->centre, false) - headingNear(l->centre, false));
        if (r > -45.0 * kDegree || r < -135.0 * kDegree) {
          warn("intersection", x.id,
               "incoming " + std::to_string(in.id) + ": isLeftOf names incoming " + std::to_string(*in.leftOf) +
                   ", which does not come from its left (heading difference " +
                   std::to_string(static_cast<int>(std::lround(r / kDegree))) +
                   " degrees); right-before-left follows the file");
        }
      }
    }
  }

  struct TurnOf {
    const Intersection* intersection = nullptr;
    const IntersectionIncoming* incoming = nullptr;
    Turn turn = Turn::Unknown;
  };

  const LaneletMap& map_;
  const TrafficRuleOptions& options_;
  TrafficRuleIndex::Data& out_;
  std::unordered_map<Id, std::pair<const Intersection*, const IntersectionIncoming*>> incomingOf_;
  std::unordered_map<Id, TurnOf> turnOf_;
  std::unordered_map<Id, Id> insideDeclared_;
  std::unordered_map<Id, std::vector<Id>> crosswalksOf_;
  std::vector<std::pair<Id, Id>> conflictPairs_;
  std::map<LaneletRef, Approach> approaches_;
};

}  // namespace detail

TrafficRuleIndex::TrafficRuleIndex(const LaneletMap& map, const TrafficRuleOptions& options)
    : data_(std::make_unique<Data>()) {
  if (!(options.minOverlapWidth >= 0.0) || !(options.sampleSpacing > 0.0) || !(options.approachDistance >= 0.0)) {
    throw std::invalid_argument("TrafficRuleOptions: minOverlapWidth >= 0, sampleSpacing > 0 and approachDistance >= 0 needed");
  }
  detail::TrafficRuleBuilder(map, options, *data_).build();
}

TrafficRuleIndex::~TrafficRuleIndex() = default;
TrafficRuleIndex::TrafficRuleIndex(TrafficRuleIndex&&) noexcept = default;
TrafficRuleIndex& TrafficRuleIndex::operator=(TrafficRuleIndex&&) noexcept = default;

const LaneletRules& TrafficRuleIndex::at(LaneletRef lanelet) const {
  const LaneletRules* r = find(lanelet);
  if (r == nullptr) {
    throw std::out_of_range("traffic rules: lanelet " + std::to_string(lanelet.id) +
                            (lanelet.inverted ? " (inverted)" : "") + " is not drivable in the map");
  }
  return *r;
}

const LaneletRules* TrafficRuleIndex::find(LaneletRef lanelet) const {
  const auto it = data_->byRef.find(lanelet);
  return it == data_->byRef.end() ? nullptr : &data_->rules[it->second];
}

const std::vector<LaneletRules>& TrafficRuleIndex::lanelets() const { return data_->rules; }
const std::vector<TrafficLight>& TrafficRuleIndex::trafficLights() const { return data_->lights; }

const TrafficLight* TrafficRuleIndex::trafficLight(Id id) const {
  const auto it = data_->lightIndex.find(id);
  return it == data_->lightIndex.end() ? nullptr : &data_->lights[it->second];
}

const std::vector<IntersectionInfo>& TrafficRuleIndex::intersections() const { return data_->intersections; }

const IntersectionInfo* TrafficRuleIndex::intersection(Id id) const {
  const auto it = data_->intersectionIndex.find(id);
  return it == data_->intersectionIndex.end() ? nullptr : &data_->intersections[it->second];
}

const std::vector<LoadIssue>& TrafficRuleIndex::issues() const { return data_->issues; }

}  // namespace arbiter::geometry
