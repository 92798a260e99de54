#include "town_builder.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace arbiter::simulation::detail {

namespace {

constexpr double kPi = std::numbers::pi;

double wrap(double a) { return geometry::normalizeAngle(a); }
Point2 unit(double h) { return {std::cos(h), std::sin(h)}; }
Point2 leftNormal(double h) { return {-std::sin(h), std::cos(h)}; }

OsmMember way(Id id, std::string role) { return {OsmMember::Type::Way, id, std::move(role)}; }
OsmMember rel(Id id, std::string role) { return {OsmMember::Type::Relation, id, std::move(role)}; }

void referTo(OsmDocument& doc, const std::vector<Id>& lanelets, Id element) {
  for (const Id l : lanelets) doc.addMember(l, rel(element, "regulatory_element"));
}

}  // namespace

// ---------------------------------------------------------------------------------------------
// Paths

void Path::push(Point2 p, double h) {
  if (!points.empty() && geometry::distance(points.back(), p) < 1e-9) {
    headings.back() = h;
    return;
  }
  arc.push_back(points.empty() ? 0.0 : arc.back() + geometry::distance(points.back(), p));
  points.push_back(p);
  headings.push_back(h);
}

Pose Path::at(double s) const {
  if (points.empty()) return {};
  if (s <= 0.0) return {points.front(), headings.front()};
  if (s >= length()) return {points.back(), headings.back()};
  const auto it = std::upper_bound(arc.begin(), arc.end(), s);
  const std::size_t j = static_cast<std::size_t>(it - arc.begin());
  const std::size_t i = j - 1;
  const double t = (s - arc[i]) / (arc[j] - arc[i]);
  const double dh = wrap(headings[j] - headings[i]);
  return {geometry::lerp(points[i], points[j], t), headings[i] + t * dh};
}

Path straightPath(Point2 a, Point2 b) {
  Path p;
  const double h = std::atan2(b.y - a.y, b.x - a.x);
  p.push(a, h);
  p.push(b, h);
  return p;
}

Path arcPath(Point2 centre, double radius, double a0, double a1, double step) {
  Path p;
  const double sweep = a1 - a0;
  const int n = std::max(2, static_cast<int>(std::ceil(std::abs(sweep) * radius / step)) + 1);
  const double turn = sweep > 0 ? kPi / 2 : -kPi / 2;
  for (int i = 0; i < n; ++i) {
    const double a = a0 + sweep * i / (n - 1);
    p.push(centre + unit(a) * radius, a + turn);
  }
  return p;
}

namespace {

Path hermitePath(Pose from, Pose to, double step) {
  const double chord = geometry::distance(from.p, to.p);
  const Point2 m0 = unit(from.h) * chord;
  const Point2 m1 = unit(to.h) * chord;
  const int n = std::max(3, static_cast<int>(std::ceil(chord / step)) + 1);
  Path p;
  for (int i = 0; i < n; ++i) {
    const double t = static_cast<double>(i) / (n - 1);
    const double t2 = t * t, t3 = t2 * t;
    const Point2 q = from.p * (2 * t3 - 3 * t2 + 1) + m0 * (t3 - 2 * t2 + t) + to.p * (-2 * t3 + 3 * t2) +
                     m1 * (t3 - t2);
    const Point2 d = from.p * (6 * t2 - 6 * t) + m0 * (3 * t2 - 4 * t + 1) + to.p * (-6 * t2 + 6 * t) +
                     m1 * (3 * t2 - 2 * t);
    p.push(q, i == 0 ? from.h : i == n - 1 ? to.h : std::atan2(d.y, d.x));
  }
  return p;
}

}  // namespace

Path connectPath(Pose from, Pose to, double step) {
  const double delta = wrap(to.h - from.h);
  const Point2 d0 = unit(from.h);
  const Point2 d1 = unit(to.h);
  const Point2 dp = to.p - from.p;
  if (std::abs(delta) < 1e-3) {
    // Parallel: a straight line when aligned, else an S-curve.
    if (std::abs(geometry::cross(d0, dp)) < 1e-6 && geometry::dot(d0, dp) > 0) return straightPath(from.p, to.p);
    return hermitePath(from, to, step);
  }
  const double det = geometry::cross(d0, d1);
  const double a = geometry::cross(dp, d1) / det;
  const double b = geometry::cross(d0, dp) / det;
  if (a < 0.01 || b < 0.01 || std::abs(delta) > kPi - 0.05) return hermitePath(from, to, step);
  const double t = std::min(a, b);
  const double r = t / std::tan(std::abs(delta) / 2);
  const Point2 corner = from.p + d0 * a;
  const Point2 t0 = corner - d0 * t;
  const Point2 t1 = corner + d1 * t;
  Path p;
  p.push(from.p, from.h);
  p.push(t0, from.h);
  const double side = delta > 0 ? 1.0 : -1.0;
  const Point2 centre = t0 + leftNormal(from.h) * (side * r);
  const double a0 = std::atan2(t0.y - centre.y, t0.x - centre.x);
  const Path arc = arcPath(centre, r, a0, a0 + delta, step);
  for (std::size_t i = 0; i < arc.points.size(); ++i) p.push(arc.points[i], arc.headings[i]);
  p.push(t1, to.h);
  p.push(to.p, to.h);
  return p;
}

std::vector<Point2> offsetPath(const Path& path, double startOffset, double endOffset) {
  std::vector<Point2> out;
  out.reserve(path.points.size());
  const double length = std::max(path.length(), 1e-9);
  for (std::size_t i = 0; i < path.points.size(); ++i) {
    const double offset = startOffset + (endOffset - startOffset) * path.arc[i] / length;
    out.push_back(path.points[i] + leftNormal(path.headings[i]) * offset);
  }
  return out;
}

Tags laneletTags(const std::string& subtype, const std::string& location, int speedKmh) {
  return {{"type", "lanelet"},
          {"subtype", subtype},
          {"location", location},
          {"one_way", "yes"},
          {"region", "de"},
          {"speed_limit", std::to_string(speedKmh)}};
}

// ---------------------------------------------------------------------------------------------
// Roads

Id Road::laneletAt(bool forwardDirection, int lane, double u) const {
  const auto& segments = lanelets[forwardDirection ? 0 : 1].at(static_cast<std::size_t>(lane));
  const std::size_t n = segments.size();
  for (std::size_t k = 0; k < n; ++k) {
    // Segment k in driving order spans [u0, u1] of the driving distance.
    const std::size_t i = forwardDirection ? k : n - 1 - k;
    const double s0 = stations[i], s1 = stations[i + 1];
    const double u0 = forwardDirection ? s0 : length - s1;
    const double u1 = forwardDirection ? s1 : length - s0;
    if (u >= u0 - 1e-9 && u <= u1 + 1e-9) return segments[k];
  }
  throw std::out_of_range("town: road " + name + " has no lanelet at " + std::to_string(u) + " m");
}

Road buildRoad(OsmDocument& doc, const RoadSpec& spec) {
  if (spec.reference.size() < 2) throw std::logic_error("town: road " + spec.name + " needs a reference line");
  Road road;
  road.name = spec.name;
  road.forward = spec.forward;
  road.backward = spec.backward;
  road.width = spec.width;
  road.speedKmh = spec.speedKmh;
  for (std::size_t i = 0; i + 1 < spec.reference.size(); ++i) {
    const Point2 a = spec.reference[i], b = spec.reference[i + 1];
    const double h = std::atan2(b.y - a.y, b.x - a.x);
    if (i == 0) road.reference.push(a, h);
    road.reference.push(b, h);
  }
  const double L = road.reference.length();
  road.length = L;

  // Stations: the ends, the default marking changes of both directions, the extra ones.
  std::vector<double> st{0.0, L};
  if (!spec.marking && L > 60.0 && (spec.forward > 1 || spec.backward > 1)) {
    for (const double s : {10.0, L - 30.0, L - 10.0, 30.0}) st.push_back(s);
  }
  for (const double s : spec.stations) st.push_back(s);
  for (const auto& f : spec.frontages) {
    st.push_back(f.s0);
    st.push_back(f.s1);
  }
  std::sort(st.begin(), st.end());
  // Segments no longer than maxSegment (corridors are built from whole lanelets).
  {
    std::vector<double> split = st;
    for (std::size_t i = 0; i + 1 < st.size(); ++i) {
      const double gap = st[i + 1] - st[i];
      const int parts = static_cast<int>(std::ceil(gap / spec.maxSegment - 1e-9));
      for (int k = 1; k < parts; ++k) split.push_back(st[i] + gap * k / parts);
    }
    std::sort(split.begin(), split.end());
    st = split;
  }
  std::vector<double> stations;
  for (const double s : st) {
    if (s < -1e-9 || s > L + 1e-9) throw std::logic_error("town: station outside road " + spec.name);
    if (stations.empty() || s - stations.back() > 0.5) stations.push_back(std::clamp(s, 0.0, L));
  }
  if (L - stations.back() > 1e-9) stations.back() = L;
  road.stations = stations;
  const std::size_t segments = stations.size() - 1;

  auto marking = [&](bool forward, int divider, double u0, double u1) {
    if (spec.marking) return spec.marking(forward, divider, u0, u1, L);
    return (u0 >= 10.0 - 1e-6 && u1 <= L - 30.0 + 1e-6) ? Marking::Dashed : Marking::Solid;
  };
  auto isFrontage = [&](bool forwardSide, double s0, double s1) -> int {
    for (std::size_t k = 0; k < spec.frontages.size(); ++k) {
      const auto& f = spec.frontages[k];
      if (f.forward == forwardSide && s0 >= f.s0 - 1e-6 && s1 <= f.s1 + 1e-6) return static_cast<int>(k);
    }
    return -1;
  };
  road.frontageWays.resize(spec.frontages.size());

  // Vertices of a curved reference strictly inside (s0, s1).
  auto interior = [&](double s0, double s1) {
    std::vector<double> out;
    for (const double s : road.reference.arc) {
      if (s > s0 + 0.5 && s < s1 - 0.5) out.push_back(s);
    }
    return out;
  };
  auto pointAt = [&](double s, double offset) {
    const Pose p = road.reference.at(s);
    return p.p + leftNormal(p.h) * offset;
  };

  const std::array<int, 2> lanes{spec.forward, spec.backward};
  for (int side = 0; side < 2; ++side) {
    const int n = lanes[static_cast<std::size_t>(side)];
    auto& nodes = road.nodes[static_cast<std::size_t>(side)];
    auto& ways = road.ways[static_cast<std::size_t>(side)];
    nodes.assign(static_cast<std::size_t>(n) + 1, {});
    ways.assign(static_cast<std::size_t>(n) + 1, {});
    if (side == 1 && n == 0) continue;
    const double sign = side == 0 ? -1.0 : 1.0;
    for (int j = 0; j <= n; ++j) {
      if (j == 0 && side == 1) {
        nodes[0] = road.nodes[0][0];
        ways[0] = road.ways[0][0];
        continue;
      }
      const double offset = sign * j * spec.width;
      auto& column = nodes[static_cast<std::size_t>(j)];
      for (std::size_t i = 0; i < stations.size(); ++i) {
        if (i == 0 && side == 0 && !spec.startNodes.empty()) {
          column.push_back(spec.startNodes.at(static_cast<std::size_t>(j)));
        } else {
          column.push_back(doc.node(pointAt(stations[i], offset)));
        }
      }
      for (std::size_t i = 0; i < segments; ++i) {
        std::vector<Id> wayNodes{column[i]};
        for (const double s : interior(stations[i], stations[i + 1])) wayNodes.push_back(doc.node(pointAt(s, offset)));
        wayNodes.push_back(column[i + 1]);
        Tags tags;
        if (j == 0) {
          tags = {{"type", spec.centreType}};
          if (!spec.centreSubtype.empty()) tags.emplace_back("subtype", spec.centreSubtype);
        } else if (j == n) {
          const int f = isFrontage(side == 0, stations[i], stations[i + 1]);
          if (f >= 0) {
            tags = {{"type", "curbstone"}, {"subtype", "low"}};
          } else {
            tags = {{"type", spec.outerType}};
            if (!spec.outerSubtype.empty()) tags.emplace_back("subtype", spec.outerSubtype);
          }
        } else {
          const bool forward = side == 0;
          const double u0 = forward ? stations[i] : L - stations[i + 1];
          const double u1 = forward ? stations[i + 1] : L - stations[i];
          const Marking m = marking(forward, n - 1 - j, u0, u1);
          tags = {{"type", spec.dividerType}, {"subtype", m == Marking::Dashed ? "dashed" : "solid"}};
        }
        const Id w = doc.way(std::move(wayNodes), std::move(tags));
        ways[static_cast<std::size_t>(j)].push_back(w);
        if (j == n) {
          const int f = isFrontage(side == 0, stations[i], stations[i + 1]);
          if (f >= 0) {
            auto& fw = road.frontageWays[static_cast<std::size_t>(f)];
            if (fw.way != 0) throw std::logic_error("town: a frontage of " + spec.name + " spans several segments");
            fw = {w, column[i], column[i + 1]};
          }
        }
      }
    }
  }

  // Lanelets, one per lane and segment.
  for (int side = 0; side < 2; ++side) {
    const int n = lanes[static_cast<std::size_t>(side)];
    auto& out = road.lanelets[static_cast<std::size_t>(side)];
    out.assign(static_cast<std::size_t>(n), std::vector<Id>(segments, 0));
    const auto& ways = road.ways[static_cast<std::size_t>(side)];
    for (int k = 0; k < n; ++k) {
      const int fromRight = n - 1 - k;
      Tags tags = laneletTags(spec.subtype, spec.location, spec.speedKmh);
      if (spec.laneTags) {
        for (auto& t : spec.laneTags(side == 0, fromRight)) tags.push_back(t);
      }
      for (std::size_t i = 0; i < segments; ++i) {
        const Id left = ways[static_cast<std::size_t>(k)][i];
        const Id right = ways[static_cast<std::size_t>(k) + 1][i];
        const Id l = doc.relation({way(left, "left"), way(right, "right")}, tags);
        const std::size_t order = side == 0 ? i : segments - 1 - i;
        out[static_cast<std::size_t>(fromRight)][order] = l;
      }
    }
  }

  // Lane ends, rightmost first.
  const std::size_t last = stations.size() - 1;
  for (int r = 0; r < spec.forward; ++r) {
    const auto k = static_cast<std::size_t>(spec.forward - 1 - r);
    const auto& nodes = road.nodes[0];
    road.startOut.push_back({nodes[k][0], nodes[k + 1][0], road.lanelets[0][static_cast<std::size_t>(r)].front(), spec.width});
    road.endIn.push_back({nodes[k][last], nodes[k + 1][last], road.lanelets[0][static_cast<std::size_t>(r)].back(), spec.width});
  }
  for (int r = 0; r < spec.backward; ++r) {
    const auto k = static_cast<std::size_t>(spec.backward - 1 - r);
    const auto& nodes = road.nodes[1];
    road.endOut.push_back({nodes[k][last], nodes[k + 1][last], road.lanelets[1][static_cast<std::size_t>(r)].front(), spec.width});
    road.startIn.push_back({nodes[k][0], nodes[k + 1][0], road.lanelets[1][static_cast<std::size_t>(r)].back(), spec.width});
  }
  return road;
}

// ---------------------------------------------------------------------------------------------
// Connectors and junctions

Id buildConnector(OsmDocument& doc, const LaneEnd& a, const LaneEnd& b, double headingA, double headingB, Tags tags,
                  const std::string& leftType, const std::string& rightType) {
  const Point2 a0 = geometry::lerp(doc.position(a.left), doc.position(a.right), 0.5);
  const Point2 b0 = geometry::lerp(doc.position(b.left), doc.position(b.right), 0.5);
  const Path centre = connectPath({a0, headingA}, {b0, headingB});
  const double wa = geometry::distance(doc.position(a.left), doc.position(a.right)) / 2;
  const double wb = geometry::distance(doc.position(b.left), doc.position(b.right)) / 2;
  auto bound = [&](double sign, Id first, Id lastNode, const std::string& type) {
    const auto points = offsetPath(centre, sign * wa, sign * wb);
    std::vector<Id> nodes{first};
    for (std::size_t i = 1; i + 1 < points.size(); ++i) {
      // Skip samples that nearly repeat the end nodes (a zero-length straight part).
      if (geometry::distance(points[i], doc.position(first)) < 0.05 ||
          geometry::distance(points[i], doc.position(lastNode)) < 0.05) {
        continue;
      }
      nodes.push_back(doc.node(points[i]));
    }
    nodes.push_back(lastNode);
    return doc.way(std::move(nodes), {{"type", type}});
  };
  const Id left = bound(1.0, a.left, b.left, leftType);
  const Id right = bound(-1.0, a.right, b.right, rightType);
  return doc.relation({way(left, "left"), way(right, "right")}, std::move(tags));
}

std::vector<LaneEnd> Arm::in() const { return atStart ? road->startIn : road->endIn; }
std::vector<LaneEnd> Arm::out() const { return atStart ? road->startOut : road->endOut; }
double Arm::inHeading() const {
  return atStart ? wrap(road->reference.headings.front() + kPi) : road->reference.headings.back();
}
Point2 Arm::endPoint() const { return atStart ? road->reference.points.front() : road->reference.points.back(); }

Id Junction::movement(int fromArm, int toArm, int fromLane) const {
  for (const auto& m : movements) {
    if (m.fromArm == fromArm && m.toArm == toArm && m.fromLane == fromLane) return m.lanelet;
  }
  return 0;
}

namespace {

struct Target {
  int arm = -1;
  int lanes = 0;
};

const char* turnName(Turn t) {
  switch (t) {
    case Turn::Straight: return "straight";
    case Turn::Left: return "left";
    case Turn::Right: return "right";
  }
  return "straight";
}

/// Which movements each incoming lane may take (PAPER-style urban lane use): the rightmost lane
/// turns right, the leftmost turns left, the lanes between go straight; a middle lane of three
/// also turns right when the road turned into has two lanes or more (a double right turn).
std::vector<std::pair<int, Turn>> laneUse(int n, const Target& right, const Target& straight, const Target& left) {
  const bool R = right.arm >= 0, S = straight.arm >= 0, L = left.arm >= 0;
  std::vector<std::pair<int, Turn>> use;
  auto add = [&](int lane, Turn t) { use.emplace_back(lane, t); };
  const int kinds = (R ? 1 : 0) + (S ? 1 : 0) + (L ? 1 : 0);
  if (kinds == 0) return use;
  if (kinds == 1 || n == 1) {
    for (int i = 0; i < n; ++i) {
      if (R && (kinds == 1 || i == 0)) add(i, Turn::Right);
      if (S) add(i, Turn::Straight);
      if (L && (kinds == 1 || i == n - 1)) add(i, Turn::Left);
    }
    return use;
  }
  if (n == 2) {
    if (R) add(0, Turn::Right);
    if (S) {
      add(0, Turn::Straight);
      add(1, Turn::Straight);
    }
    if (L) add(1, Turn::Left);
    return use;
  }
  if (n == 3) {
    // Lane 0: right (and straight); lane 2: left (and straight); lane 1: straight, or with no
    // straight movement the turn that can take two lanes (right first).
    if (R) add(0, Turn::Right);
    if (S) {
      add(0, Turn::Straight);
      add(1, Turn::Straight);
      add(2, Turn::Straight);
    }
    if (R && right.lanes >= 2) add(1, Turn::Right);
    else if (!S && L && left.lanes >= 2) add(1, Turn::Left);
    if (L) add(2, Turn::Left);
    if (!S && !R) add(0, Turn::Left);
    if (!S && !L) add(2, Turn::Right);
    return use;
  }
  throw std::logic_error("town: approaches of more than three lanes are not supported");
}

}  // namespace

Junction buildJunction(OsmDocument& doc, const JunctionSpec& spec) {
  Junction j;
  j.name = spec.name;
  j.centre = spec.centre;
  j.signalized = spec.signalized;
  j.arms = static_cast<int>(spec.arms.size());
  j.armList = spec.arms;
  const int nArms = static_cast<int>(spec.arms.size());

  // Movements.
  for (int a = 0; a < nArms; ++a) {
    const Arm& from = spec.arms[static_cast<std::size_t>(a)];
    const auto in = from.in();
    if (in.empty()) continue;
    Target right, straight, left;
    for (int b = 0; b < nArms; ++b) {
      if (b == a) continue;
      const Arm& to = spec.arms[static_cast<std::size_t>(b)];
      const auto out = to.out();
      if (out.empty()) continue;
      const double delta = wrap(to.inHeading() + kPi - from.inHeading());
      const double deg = delta * 180.0 / kPi;
      const Target t{b, static_cast<int>(out.size())};
      if (std::abs(deg) <= 35.0) straight = t;
      else if (deg > 35.0 && deg < 150.0) left = t;
      else if (deg < -35.0 && deg > -150.0) right = t;
    }
    const auto use = laneUse(static_cast<int>(in.size()), right, straight, left);
    for (const Turn turn : {Turn::Right, Turn::Straight, Turn::Left}) {
      std::vector<int> lanes;
      for (const auto& [lane, t] : use) {
        if (t == turn) lanes.push_back(lane);
      }
      if (lanes.empty()) continue;
      const Target& target = turn == Turn::Right ? right : turn == Turn::Left ? left : straight;
      const Arm& to = spec.arms[static_cast<std::size_t>(target.arm)];
      const auto out = to.out();
      const int m = static_cast<int>(out.size());
      const int k = static_cast<int>(lanes.size());
      for (int i = 0; i < k; ++i) {
        // Right turns keep to the right; straight and left align at the left.
        int toLane = 0;
        if (turn == Turn::Right) {
          if (i >= m) continue;
          toLane = i;
        } else {
          toLane = m - k + i;
          if (toLane < 0) continue;
        }
        const int fromLane = lanes[static_cast<std::size_t>(i)];
        const int speed = std::min(from.road->speedKmh, to.road->speedKmh);
        Tags tags = laneletTags("road", "urban", speed);
        tags.emplace_back("turn_direction", turnName(turn));
        const Id l = buildConnector(doc, in[static_cast<std::size_t>(fromLane)], out[static_cast<std::size_t>(toLane)],
                                    from.inHeading(), wrap(to.inHeading() + kPi), std::move(tags));
        j.movements.push_back({a, target.arm, fromLane, toLane, turn, l});
      }
    }
  }

  // Approaches, stop lines.
  std::vector<std::vector<Id>> approaches(static_cast<std::size_t>(nArms));
  std::vector<Id> stopLine(static_cast<std::size_t>(nArms), 0);
  int maxRank = 0;
  for (const auto& arm : spec.arms) maxRank = std::max(maxRank, arm.rank);
  for (int a = 0; a < nArms; ++a) {
    const auto in = spec.arms[static_cast<std::size_t>(a)].in();
    for (const auto& lane : in) approaches[static_cast<std::size_t>(a)].push_back(lane.lanelet);
    j.approaches.insert(j.approaches.end(), approaches[static_cast<std::size_t>(a)].begin(),
                        approaches[static_cast<std::size_t>(a)].end());
    const bool needsLine = !in.empty() && nArms >= 3 && (spec.signalized || spec.arms[static_cast<std::size_t>(a)].rank < maxRank);
    if (!needsLine) continue;
    std::vector<Id> nodes{in.front().right};
    for (const auto& lane : in) nodes.push_back(lane.left);
    stopLine[static_cast<std::size_t>(a)] = doc.way(std::move(nodes), {{"type", "stop_line"}});
    j.stopLines.push_back(stopLine[static_cast<std::size_t>(a)]);
  }

  // Traffic lights: one per incoming arm, at the right kerb by the stop line.
  if (spec.signalized) {
    for (int a = 0; a < nArms; ++a) {
      const Arm& arm = spec.arms[static_cast<std::size_t>(a)];
      const auto in = arm.in();
      if (in.empty()) continue;
      const Point2 kerb = doc.position(in.front().right);
      const Point2 outward = leftNormal(arm.inHeading()) * -1.0;
      const Id n0 = doc.node(kerb + outward * 1.0);
      const Id n1 = doc.node(kerb + outward * 1.5);
      const Id light = doc.way({n0, n1}, {{"type", "traffic_light"}, {"subtype", "red_yellow_green"}, {"height", "3"}});
      const Id element = doc.relation({way(stopLine[static_cast<std::size_t>(a)], "ref_line"), way(light, "refers")},
                                      {{"type", "regulatory_element"}, {"subtype", "traffic_light"}});
      referTo(doc, approaches[static_cast<std::size_t>(a)], element);
      j.lightWays.push_back(light);
      j.trafficLights.push_back(element);
    }
  }

  // Right of way (at signals as the fallback for lights that are off, as in Lanelet2's example).
  auto rightOfWay = [&](const std::vector<Id>& yield, const std::vector<Id>& priority, Id line) {
    if (yield.empty() || priority.empty()) return;
    std::vector<OsmMember> members;
    for (const Id l : priority) members.push_back(rel(l, "right_of_way"));
    for (const Id l : yield) members.push_back(rel(l, "yield"));
    if (line != 0) members.push_back(way(line, "ref_line"));
    Tags tags{{"type", "regulatory_element"}, {"subtype", "right_of_way"}};
    if (spec.signalized) tags.emplace_back("fallback", "yes");
    const Id element = doc.relation(std::move(members), std::move(tags));
    referTo(doc, yield, element);
    referTo(doc, priority, element);
    j.rightOfWay.push_back(element);
  };
  if (nArms >= 3) {
    std::vector<Id> major;
    for (int a = 0; a < nArms; ++a) {
      if (spec.arms[static_cast<std::size_t>(a)].rank == maxRank) {
        major.insert(major.end(), approaches[static_cast<std::size_t>(a)].begin(),
                     approaches[static_cast<std::size_t>(a)].end());
      }
    }
    for (int a = 0; a < nArms; ++a) {
      if (spec.arms[static_cast<std::size_t>(a)].rank < maxRank) {
        rightOfWay(approaches[static_cast<std::size_t>(a)], major, stopLine[static_cast<std::size_t>(a)]);
      }
    }
    // Left turns yield to the oncoming straight and right-turning traffic of the same class.
    for (int a = 0; a < nArms; ++a) {
      const Arm& arm = spec.arms[static_cast<std::size_t>(a)];
      for (int b = 0; b < nArms; ++b) {
        const Arm& other = spec.arms[static_cast<std::size_t>(b)];
        if (b == a || other.rank != arm.rank) continue;
        if (std::abs(wrap(other.inHeading() - arm.inHeading() - kPi)) > 0.5) continue;
        std::vector<Id> lefts, oncoming;
        for (const auto& m : j.movements) {
          if (m.fromArm == a && m.turn == Turn::Left) lefts.push_back(m.lanelet);
          if (m.fromArm == b && m.turn != Turn::Left) oncoming.push_back(m.lanelet);
        }
        rightOfWay(lefts, oncoming, 0);
      }
    }
  }

  // Crosswalks across the given arms, 1 to 5 m inside the junction.
  for (const int a : spec.crosswalkArms) {
    const Arm& arm = spec.arms.at(static_cast<std::size_t>(a));
    const auto in = arm.in();
    const auto out = arm.out();
    Point2 p0, p1;
    if (!in.empty() && !out.empty()) {
      p0 = doc.position(in.front().right);
      p1 = doc.position(out.front().right);
    } else if (!in.empty()) {
      p0 = doc.position(in.front().right);
      p1 = doc.position(in.back().left);
    } else {
      p0 = doc.position(out.back().left);
      p1 = doc.position(out.front().right);
    }
    const Point2 inward = unit(arm.inHeading());
    const Point2 along = (p1 - p0) * (1.0 / geometry::distance(p0, p1));
    auto line = [&](double depth) {
      const Id n0 = doc.node(p0 + inward * depth - along * 1.5);
      const Id n1 = doc.node(p1 + inward * depth + along * 1.5);
      return doc.way({n0, n1}, {{"type", "pedestrian_marking"}});
    };
    const Id left = line(1.0);
    const Id right = line(5.0);
    const Id crosswalk = doc.relation({way(left, "left"), way(right, "right")},
                                      {{"type", "lanelet"},
                                       {"subtype", "crosswalk"},
                                       {"location", "urban"},
                                       {"one_way", "no"},
                                       {"region", "de"},
                                       {"participant:pedestrian", "yes"}});
    j.crosswalks.push_back(crosswalk);
  }
  return j;
}

// ---------------------------------------------------------------------------------------------
// Roundabout

Roundabout buildRoundabout(OsmDocument& doc, const RoundaboutSpec& spec) {
  Roundabout r;
  r.name = spec.name;
  r.centre = spec.centre;
  constexpr double kOffset = 35.0 * kPi / 180.0;  // entries and exits this far around from an arm's axis
  struct Split {
    double angle;
    int arm;
    bool entry;
  };
  std::vector<Split> splits;
  for (int a = 0; a < static_cast<int>(spec.arms.size()); ++a) {
    const Arm& arm = spec.arms[static_cast<std::size_t>(a)];
    const Point2 d = arm.endPoint() - spec.centre;
    const double phi = std::atan2(d.y, d.x);
    auto norm = [](double x) { return std::fmod(x + 4 * kPi, 2 * kPi); };
    if (!arm.out().empty()) splits.push_back({norm(phi - kOffset), a, false});
    if (!arm.in().empty()) splits.push_back({norm(phi + kOffset), a, true});
  }
  std::sort(splits.begin(), splits.end(), [](const Split& x, const Split& y) { return x.angle < y.angle; });
  const double inner = spec.radius - spec.laneWidth / 2;
  const double outer = spec.radius + spec.laneWidth / 2;
  std::vector<Id> innerNodes, outerNodes;
  for (const auto& s : splits) {
    innerNodes.push_back(doc.node(spec.centre + unit(s.angle) * inner));
    outerNodes.push_back(doc.node(spec.centre + unit(s.angle) * outer));
  }
  const std::size_t n = splits.size();
  std::vector<Id> endingAt(n, 0);  // ring lanelet ending at split i
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t j = (i + 1) % n;
    double a0 = splits[i].angle, a1 = splits[j].angle;
    if (a1 <= a0) a1 += 2 * kPi;
    auto arcWay = [&](double radius, Id first, Id last, Tags tags) {
      const Path p = arcPath(spec.centre, radius, a0, a1, 2.0);
      std::vector<Id> nodes{first};
      for (std::size_t k = 1; k + 1 < p.points.size(); ++k) nodes.push_back(doc.node(p.points[k]));
      nodes.push_back(last);
      return doc.way(std::move(nodes), std::move(tags));
    };
    const Id left = arcWay(inner, innerNodes[i], innerNodes[j], {{"type", "curbstone"}, {"subtype", "high"}});
    const Id right = arcWay(outer, outerNodes[i], outerNodes[j], {{"type", "curbstone"}, {"subtype", "low"}});
    Tags tags = laneletTags("road", "urban", spec.speedKmh);
    tags.emplace_back("junction", "roundabout");
    const Id l = doc.relation({way(left, "left"), way(right, "right")}, std::move(tags));
    r.ring.push_back(l);
    endingAt[j] = l;
  }
  r.entries.assign(spec.arms.size(), 0);
  r.exits.assign(spec.arms.size(), {});
  for (std::size_t i = 0; i < n; ++i) {
    const Split& s = splits[i];
    const Arm& arm = spec.arms[static_cast<std::size_t>(s.arm)];
    const LaneEnd ring{innerNodes[i], outerNodes[i], 0, spec.laneWidth};
    const double ringHeading = s.angle + kPi / 2;
    Tags tags = laneletTags("road", "urban", spec.speedKmh);
    if (s.entry) {
      const auto in = arm.in();
      std::vector<Id> approaches;
      for (std::size_t k = 0; k < in.size(); ++k) {
        const auto& lane = in[k];
        Tags t = tags;
        t.emplace_back("turn_direction", "right");
        // Only the rightmost lane's entry runs along the kerb.
        const Id entry = buildConnector(doc, lane, ring, arm.inHeading(), ringHeading, std::move(t), "virtual",
                                        k == 0 ? "curbstone" : "virtual");
        if (r.entries[static_cast<std::size_t>(s.arm)] == 0) r.entries[static_cast<std::size_t>(s.arm)] = entry;
        approaches.push_back(lane.lanelet);
      }
      std::vector<Id> nodes{in.front().right};
      for (const auto& lane : in) nodes.push_back(lane.left);
      const Id line = doc.way(std::move(nodes), {{"type", "stop_line"}});
      r.stopLines.push_back(line);
      std::vector<OsmMember> members{rel(endingAt[i], "right_of_way")};
      for (const Id l : approaches) members.push_back(rel(l, "yield"));
      members.push_back(way(line, "ref_line"));
      const Id element = doc.relation(std::move(members), {{"type", "regulatory_element"}, {"subtype", "right_of_way"}});
      referTo(doc, approaches, element);
      referTo(doc, {endingAt[i]}, element);
      r.rightOfWay.push_back(element);
    } else {
      const auto out = arm.out();
      for (std::size_t k = 0; k < out.size(); ++k) {
        Tags t = tags;
        t.emplace_back("turn_direction", "right");
        r.exits[static_cast<std::size_t>(s.arm)].push_back(buildConnector(doc, ring, out[k], ringHeading,
                                                                          wrap(arm.inHeading() + kPi), std::move(t),
                                                                          "virtual", k == 0 ? "curbstone" : "virtual"));
      }
    }
  }
  return r;
}

}  // namespace arbiter::simulation::detail
