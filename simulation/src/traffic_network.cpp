#include "traffic_network.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <set>

namespace arbiter::simulation::detail {

namespace {

geometry::BoundingBox boxOf(const geometry::Polyline& p) { return p.bounds().inflated(2.0); }

bool contains(const std::vector<Id>& ids, Id id) { return std::find(ids.begin(), ids.end(), id) != ids.end(); }

}  // namespace

std::optional<std::pair<double, double>> firstCrossing(const geometry::Polyline& a, const geometry::Polyline& b) {
  const auto& pa = a.points();
  const auto& pb = b.points();
  const auto& sa = a.arcLengths();
  const auto& sb = b.arcLengths();
  for (std::size_t i = 0; i + 1 < pa.size(); ++i) {
    geometry::BoundingBox ba;
    ba.extend(pa[i]);
    ba.extend(pa[i + 1]);
    for (std::size_t j = 0; j + 1 < pb.size(); ++j) {
      geometry::BoundingBox bb;
      bb.extend(pb[j]);
      bb.extend(pb[j + 1]);
      if (!ba.intersects(bb)) continue;
      const Point2 r = pa[i + 1] - pa[i];
      const Point2 s = pb[j + 1] - pb[j];
      const double den = geometry::cross(r, s);
      if (std::abs(den) < 1e-12) continue;
      const Point2 q = pb[j] - pa[i];
      const double t = geometry::cross(q, s) / den;
      const double u = geometry::cross(q, r) / den;
      if (t < 0.0 || t > 1.0 || u < 0.0 || u > 1.0) continue;
      return std::pair{sa[i] + t * (sa[i + 1] - sa[i]), sb[j] + u * (sb[j + 1] - sb[j])};
    }
  }
  return std::nullopt;
}

Network::Network(const geometry::LaneletMap& map) : map_(map) {
  buildNodes();
  buildSignals();
  buildConflicts();
  buildCrosswalks();
}

int Network::index(LaneletRef ref) const {
  const auto it = index_.find(ref);
  return it == index_.end() ? -1 : it->second;
}

int Network::groupOf(Id element) const {
  const auto it = groupOf_.find(element);
  return it == groupOf_.end() ? -1 : it->second;
}

void Network::buildNodes() {
  for (const auto& d : map_.directedLanelets()) {
    if (!d.lanelet->vehicleAccess || d.centre.size() < 2) continue;
    index_.emplace(d.ref, static_cast<int>(nodes_.size()));
    LaneNode n;
    n.ref = d.ref;
    n.lanelet = &d;
    n.length = d.centre.length();
    n.speedLimit = d.lanelet->speedLimit > 0.0 ? d.lanelet->speedLimit : 50.0 / 3.6;
    const double mid = 0.5 * n.length;
    n.width = geometry::distance(d.left.pointAt(d.left.project(d.centre.pointAt(mid)).s),
                                 d.right.pointAt(d.right.project(d.centre.pointAt(mid)).s));
    n.turn = geometry::normalizeAngle(d.centre.headingAt(n.length) - d.centre.headingAt(0.0));
    const auto& pts = d.centre.points();
    for (std::size_t i = 1; i + 1 < pts.size(); ++i) {
      const double h0 = std::atan2(pts[i].y - pts[i - 1].y, pts[i].x - pts[i - 1].x);
      const double h1 = std::atan2(pts[i + 1].y - pts[i].y, pts[i + 1].x - pts[i].x);
      const double ds = 0.5 * (geometry::distance(pts[i], pts[i - 1]) + geometry::distance(pts[i + 1], pts[i]));
      if (ds > 0.2) n.maxCurvature = std::max(n.maxCurvature, std::abs(geometry::normalizeAngle(h1 - h0)) / ds);
    }
    n.highway = d.lanelet->subtype == "highway";
    const auto ramp = d.lanelet->attributes.find("ramp");
    n.rampOn = ramp != d.lanelet->attributes.end() && ramp->second == "on";
    for (const Id e : d.lanelet->regulatoryElements) {
      const auto* r = map_.regulatoryElement(e);
      if (r != nullptr && r->kind == geometry::RegulatoryElement::Kind::TrafficLight) n.light = e;
    }
    nodes_.push_back(std::move(n));
  }
  for (auto& n : nodes_) {
    for (const auto& s : n.lanelet->successors) {
      const int j = index(s);
      if (j >= 0) n.successors.push_back(j);
    }
    for (const auto& p : n.lanelet->predecessors) {
      const int j = index(p);
      if (j >= 0) n.predecessors.push_back(j);
    }
    for (const bool left : {true, false}) {
      const auto& nb = left ? n.lanelet->leftNeighbour : n.lanelet->rightNeighbour;
      if (nb && nb->sameDirection && nb->laneChangeAllowed) (left ? n.left : n.right) = index(nb->lanelet);
    }
  }
}

void Network::buildSignals() {
  struct Light {
    Id element;
    Point2 at;
    std::vector<Id> ways;
  };
  std::vector<Light> lights;
  for (const auto& e : map_.regulatoryElements()) {
    if (e.kind != geometry::RegulatoryElement::Kind::TrafficLight) continue;
    Point2 at{0, 0};
    const auto line = e.members.find("ref_line");
    const auto* way = line != e.members.end() && !line->second.empty() ? map_.lineString(line->second.front()) : nullptr;
    if (way != nullptr && !way->polyline.empty()) {
      at = way->polyline.pointAt(0.5 * way->polyline.length());
    } else if (const auto refers = e.members.find("refers"); refers != e.members.end() && !refers->second.empty()) {
      const auto* l = map_.lineString(refers->second.front());
      if (l == nullptr || l->polyline.empty()) continue;
      at = l->polyline.front();
    } else {
      continue;
    }
    std::vector<Id> ways;
    if (const auto refers = e.members.find("refers"); refers != e.members.end()) ways = refers->second;
    lights.push_back({e.id, at, ways});
  }
  // Elements whose stop lines lie within 60 m of each other form one junction's group.
  std::vector<int> group(lights.size(), -1);
  int groups = 0;
  for (std::size_t i = 0; i < lights.size(); ++i) {
    if (group[i] >= 0) continue;
    group[i] = groups;
    std::vector<std::size_t> todo{i};
    while (!todo.empty()) {
      const std::size_t k = todo.back();
      todo.pop_back();
      for (std::size_t j = 0; j < lights.size(); ++j) {
        if (group[j] < 0 && geometry::distance(lights[k].at, lights[j].at) < 60.0) {
          group[j] = groups;
          todo.push_back(j);
        }
      }
    }
    ++groups;
  }
  groups_.assign(static_cast<std::size_t>(groups), {});
  for (int g = 0; g < groups; ++g) {
    auto& sg = groups_[static_cast<std::size_t>(g)];
    std::vector<std::size_t> members;
    for (std::size_t i = 0; i < lights.size(); ++i) {
      if (group[i] == g) members.push_back(i);
    }
    Point2 c{0, 0};
    for (const auto i : members) c = c + lights[i].at;
    c = c * (1.0 / static_cast<double>(members.size()));
    sg.centre = c;
    std::sort(members.begin(), members.end(), [&](std::size_t a, std::size_t b) {
      const double ha = std::atan2(lights[a].at.y - c.y, lights[a].at.x - c.x);
      const double hb = std::atan2(lights[b].at.y - c.y, lights[b].at.x - c.x);
      return ha < hb || (ha == hb && lights[a].element < lights[b].element);
    });
    for (const auto i : members) {
      sg.elements.push_back(lights[i].element);
      sg.lights.push_back(lights[i].ways);
      groupOf_[lights[i].element] = g;
    }
    sg.offset = 13.0 * g;
  }
}

void Network::buildConflicts() {
  // Right-of-way elements: (yield set, right-of-way set).
  std::vector<std::pair<std::vector<Id>, std::vector<Id>>> rules;
  for (const auto& e : map_.regulatoryElements()) {
    if (e.kind != geometry::RegulatoryElement::Kind::RightOfWay) continue;
    const auto y = e.members.find("yield");
    const auto r = e.members.find("right_of_way");
    if (y == e.members.end() || r == e.members.end()) continue;
    rules.emplace_back(y->second, r->second);
  }
  auto under = [&](int i, const std::vector<Id>& set) {
    const auto& n = nodes_[static_cast<std::size_t>(i)];
    if (contains(set, n.ref.id)) return true;
    for (const int p : n.predecessors) {
      if (contains(set, nodes_[static_cast<std::size_t>(p)].ref.id)) return true;
    }
    return false;
  };
  auto signalled = [&](int i) {
    const auto& n = nodes_[static_cast<std::size_t>(i)];
    if (n.light != 0) return true;
    for (const int p : n.predecessors) {
      if (nodes_[static_cast<std::size_t>(p)].light != 0) return true;
    }
    return false;
  };
  auto priority = [&](int i, int j, double hi, double hj) {
    for (const auto& [yield, row] : rules) {
      if (under(i, yield) && under(j, row)) return 1;
      if (under(j, yield) && under(i, row)) return -1;
    }
    if (signalled(i) && signalled(j)) return 0;
    const double diff = geometry::normalizeAngle(hj - hi);
    const auto& ni = nodes_[static_cast<std::size_t>(i)];
    const auto& nj = nodes_[static_cast<std::size_t>(j)];
    if (std::abs(diff) > 2.4) {
      if (std::abs(ni.turn) > std::abs(nj.turn) + 0.2) return 1;
      if (std::abs(nj.turn) > std::abs(ni.turn) + 0.2) return -1;
      return 0;
    }
    const double s = std::sin(diff);
    if (s > 0.2) return 1;  // the other comes from our right
    if (s < -0.2) return -1;
    return 0;
  };
  const std::size_t n = nodes_.size();
  std::vector<geometry::BoundingBox> boxes(n);
  for (std::size_t i = 0; i < n; ++i) boxes[i] = boxOf(nodes_[i].lanelet->centre);
  auto related = [&](std::size_t i, std::size_t j) {
    const auto& a = nodes_[i];
    const auto& b = nodes_[j];
    if (a.ref.id == b.ref.id) return true;
    auto has = [](const std::vector<int>& v, std::size_t k) { return std::find(v.begin(), v.end(), static_cast<int>(k)) != v.end(); };
    return has(a.successors, j) || has(a.predecessors, j) || a.left == static_cast<int>(j) ||
           a.right == static_cast<int>(j) || b.left == static_cast<int>(i) || b.right == static_cast<int>(i);
  };
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t j = i + 1; j < n; ++j) {
      if (!boxes[i].intersects(boxes[j]) || related(i, j)) continue;
      auto& a = nodes_[i];
      auto& b = nodes_[j];
      const auto& ca = a.lanelet->centre;
      const auto& cb = b.lanelet->centre;
      bool sharedSuccessor = false;
      for (const int s : a.successors) {
        if (std::find(b.successors.begin(), b.successors.end(), s) != b.successors.end()) sharedSuccessor = true;
      }
      bool sharedPredecessor = false;
      for (const int p : a.predecessors) {
        if (std::find(b.predecessors.begin(), b.predecessors.end(), p) != b.predecessors.end()) sharedPredecessor = true;
      }
      Conflict c;
      if (sharedSuccessor) {
        c.merge = true;
        c.s0 = std::max(0.0, a.length - 8.0);
        c.s1 = a.length;
        c.o0 = std::max(0.0, b.length - 8.0);
        c.o1 = b.length;
        c.yield = priority(static_cast<int>(i), static_cast<int>(j), ca.headingAt(a.length), cb.headingAt(b.length));
      } else {
        const auto x = firstCrossing(ca, cb);
        if (!x) continue;
        if (sharedPredecessor && x->first < 3.0 && x->second < 3.0) continue;  // they only diverge
        const double hi = ca.headingAt(x->first), hj = cb.headingAt(x->second);
        const double sine = std::max(0.3, std::abs(std::sin(hj - hi)));
        const double ha = std::min(8.0, 1.5 + 0.5 * b.width / sine);
        const double hb = std::min(8.0, 1.5 + 0.5 * a.width / sine);
        c.s0 = std::max(0.0, x->first - ha);
        c.s1 = std::min(a.length, x->first + ha);
        c.o0 = std::max(0.0, x->second - hb);
        c.o1 = std::min(b.length, x->second + hb);
        c.yield = priority(static_cast<int>(i), static_cast<int>(j), hi, hj);
      }
      c.other = static_cast<int>(j);
      a.conflicts.push_back(c);
      Conflict mirror{static_cast<int>(i), c.o0, c.o1, c.s0, c.s1, -c.yield, c.merge};
      b.conflicts.push_back(mirror);
    }
  }
}

void Network::buildCrosswalks() {
  for (const auto& l : map_.lanelets()) {
    if (l.subtype != "crosswalk" || l.centre.size() < 2) continue;
    Crosswalk cw;
    cw.lanelet = l.id;
    cw.centre = l.centre;
    const Point2 mid = l.centre.pointAt(0.5 * l.centre.length());
    double best = 45.0;
    for (std::size_t g = 0; g < groups_.size(); ++g) {
      const double d = geometry::distance(groups_[g].centre, mid);
      if (d < best) {
        best = d;
        cw.group = static_cast<int>(g);
      }
    }
    const int index = static_cast<int>(crosswalks_.size());
    const auto box = boxOf(cw.centre);
    for (std::size_t i = 0; i < nodes_.size(); ++i) {
      auto& node = nodes_[i];
      if (!box.intersects(boxOf(node.lanelet->centre))) continue;
      const auto x = firstCrossing(node.lanelet->centre, cw.centre);
      if (!x) continue;
      cw.lanes.emplace_back(static_cast<int>(i), x->first);
      node.crosswalks.push_back({index, x->first, x->second});
    }
    crosswalks_.push_back(std::move(cw));
  }
}

}  // namespace arbiter::simulation::detail
