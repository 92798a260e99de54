// The one translation unit of arbiter that includes CGAL (LGPL packages only: the kernel,
// Polygon_2 and its 2-D predicates), so its heavy headers and -frounding-math stay here.

#include "arbiter/geometry/locator.hpp"

#include <CGAL/Exact_predicates_inexact_constructions_kernel.h>
#include <CGAL/Polygon_2.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <tuple>
#include <unordered_map>

namespace arbiter::geometry {

namespace {

using Kernel = CGAL::Exact_predicates_inexact_constructions_kernel;
using CgalPoint = Kernel::Point_2;
using Polygon = CGAL::Polygon_2<Kernel>;

CgalPoint toCgal(Point2 p) { return {p.x, p.y}; }

/// Segments ab and cd cross at a point inside both (exact orientation predicates; touching at an
/// end point or overlapping collinearly does not count as crossing).
bool properlyCross(const CgalPoint& a, const CgalPoint& b, const CgalPoint& c, const CgalPoint& d) {
  const auto o1 = CGAL::orientation(a, b, c);
  const auto o2 = CGAL::orientation(a, b, d);
  const auto o3 = CGAL::orientation(c, d, a);
  const auto o4 = CGAL::orientation(c, d, b);
  return o1 != CGAL::COLLINEAR && o2 != CGAL::COLLINEAR && o3 != CGAL::COLLINEAR &&
         o4 != CGAL::COLLINEAR && o1 != o2 && o3 != o4;
}

struct Entry {
  Id id = 0;
  const Lanelet* lanelet = nullptr;
  Polygon polygon;
  BoundingBox box;
};

struct Candidate {
  LaneletRef ref;
  bool onRoute;
  double headingError;
  double lateral;
  /// Route lanelets first, then the better aligned, then the nearer centre line.
  auto key() const { return std::tuple(!onRoute, headingError, lateral); }
};

}  // namespace

struct AreaEntry {
  const Area* area = nullptr;
  std::vector<Polygon> outer;
  std::vector<Polygon> inner;
  BoundingBox box;
};

Polygon ringPolygon(const Polyline& ring) {
  std::vector<Point2> pts = removeConsecutiveDuplicates(ring.points());
  while (pts.size() > 1 && distance(pts.front(), pts.back()) <= 1e-6) pts.pop_back();
  Polygon polygon;
  for (const Point2& p : pts) polygon.push_back(toCgal(p));
  return polygon;
}

/// Distance from p to the ring's outline.
double ringDistance(const Polyline& ring, Point2 p) { return ring.project(p).distance; }

struct LaneletLocator::Impl {
  const LaneletMap* map = nullptr;
  LocatorOptions options;
  std::vector<Entry> entries;
  std::vector<AreaEntry> areas;  // few (tens): scanned by bounding box, no grid needed
  std::unordered_map<Id, std::size_t> byId;
  std::unordered_map<std::int64_t, std::vector<std::size_t>> grid;

  std::int64_t cellKey(long cx, long cy) const {
    return (static_cast<std::int64_t>(cx) << 32) ^ static_cast<std::int64_t>(static_cast<std::uint32_t>(cy));
  }
  long cell(double v) const { return static_cast<long>(std::floor(v / options.cellSize)); }

  template <typename F>
  void forCandidates(const BoundingBox& query, F&& f) const {
    std::vector<std::size_t> seen;
    for (long cx = cell(query.min.x); cx <= cell(query.max.x); ++cx) {
      for (long cy = cell(query.min.y); cy <= cell(query.max.y); ++cy) {
        const auto it = grid.find(cellKey(cx, cy));
        if (it == grid.end()) continue;
        for (std::size_t i : it->second) {
          if (!entries[i].box.intersects(query)) continue;
          if (std::find(seen.begin(), seen.end(), i) != seen.end()) continue;
          seen.push_back(i);
          f(entries[i]);
        }
      }
    }
  }

  static bool inside(const Entry& e, Point2 p) {
    if (!e.box.contains(p)) return false;
    return e.polygon.bounded_side(toCgal(p)) != CGAL::ON_UNBOUNDED_SIDE;
  }

  /// Calls f for every drivable directed lanelet under the pose within maxHeadingError.
  template <typename F>
  void forMatching(const Pose2& pose, const Route* route, double maxHeadingError, F&& f) const {
    forCandidates(BoundingBox{pose.position, pose.position}, [&](const Entry& e) {
      if (!e.lanelet->vehicleAccess || !inside(e, pose.position)) return;
      for (const bool inverted : {false, true}) {
        const DirectedLanelet* d = map->directed({e.id, inverted});
        if (d == nullptr) continue;
        const Polyline::Projection proj = d->centre.project(pose.position);
        const double error = std::abs(normalizeAngle(pose.yaw - d->centre.headingAt(proj.s)));
        if (error > maxHeadingError) continue;
        f(Candidate{d->ref, route != nullptr && route->contains(d->ref), error, proj.distance});
      }
    });
  }

  static bool footprintInside(const Entry& e, const OrientedBox& box) {
    const auto corners = box.corners();
    for (const Point2& c : corners) {
      if (!inside(e, c)) return false;
    }
    // A concave bound may still reach into the box between corners: no box edge may cross one.
    for (std::size_t i = 0; i < 4; ++i) {
      const CgalPoint a = toCgal(corners[i]);
      const CgalPoint b = toCgal(corners[(i + 1) % 4]);
      for (auto edge = e.polygon.edges_begin(); edge != e.polygon.edges_end(); ++edge) {
        if (properlyCross(a, b, edge->source(), edge->target())) return false;
      }
    }
    return true;
  }
};

LaneletLocator::LaneletLocator(const LaneletMap& map, LocatorOptions options)
    : impl_(std::make_unique<Impl>()) {
  impl_->map = &map;
  impl_->options = options;
  for (const Lanelet& l : map.lanelets()) {
    if (options.vehicleLaneletsOnly && !l.vehicleAccess) continue;
    std::vector<Point2> ring = l.left.points();
    ring.insert(ring.end(), l.right.points().rbegin(), l.right.points().rend());
    // Duplicate vertices make a polygon non-simple; shared end points are common in maps.
    ring = removeConsecutiveDuplicates(ring);
    while (ring.size() > 1 && distance(ring.front(), ring.back()) <= 1e-6) ring.pop_back();
    if (ring.size() < 3) continue;
    Entry e;
    e.id = l.id;
    e.lanelet = &l;
    for (const Point2& p : ring) {
      e.polygon.push_back(toCgal(p));
      e.box.extend(p);
    }
    impl_->byId.emplace(l.id, impl_->entries.size());
    const std::size_t index = impl_->entries.size();
    for (long cx = impl_->cell(e.box.min.x); cx <= impl_->cell(e.box.max.x); ++cx) {
      for (long cy = impl_->cell(e.box.min.y); cy <= impl_->cell(e.box.max.y); ++cy) {
        impl_->grid[impl_->cellKey(cx, cy)].push_back(index);
      }
    }
    impl_->entries.push_back(std::move(e));
  }
  for (const Area& area : map.areas()) {
    AreaEntry a;
    a.area = &area;
    for (const Polyline& ring : area.outer) {
      a.outer.push_back(ringPolygon(ring));
      a.box.extend(ring.bounds());
    }
    for (const Polyline& ring : area.inner) a.inner.push_back(ringPolygon(ring));
    impl_->areas.push_back(std::move(a));
  }
}

std::vector<Id> LaneletLocator::areasContaining(Point2 p) const {
  std::vector<Id> ids;
  for (const AreaEntry& a : impl_->areas) {
    if (!a.box.contains(p)) continue;
    auto in = [&](const Polygon& poly) {
      return poly.size() >= 3 && poly.bounded_side(toCgal(p)) != CGAL::ON_UNBOUNDED_SIDE;
    };
    const bool inOuter = std::any_of(a.outer.begin(), a.outer.end(), in);
    const bool inHole = std::any_of(a.inner.begin(), a.inner.end(), [&](const Polygon& poly) {
      return poly.size() >= 3 && poly.bounded_side(toCgal(p)) == CGAL::ON_BOUNDED_SIDE;
    });
    if (inOuter && !inHole) ids.push_back(a.area->id);
  }
  return ids;
}

std::optional<std::pair<Id, double>> LaneletLocator::nearestArea(Point2 p, const std::string& subtype,
                                                                 double maxDistance) const {
  const std::vector<Id> inside = areasContaining(p);
  std::optional<std::pair<Id, double>> best;
  for (const AreaEntry& a : impl_->areas) {
    if (a.area->subtype != subtype || !a.box.inflated(maxDistance).contains(p)) continue;
    double d = 0.0;
    if (std::find(inside.begin(), inside.end(), a.area->id) == inside.end()) {
      d = std::numeric_limits<double>::infinity();
      for (const Polyline& ring : a.area->outer) d = std::min(d, ringDistance(ring, p));
      for (const Polyline& ring : a.area->inner) d = std::min(d, ringDistance(ring, p));
    }
    if (d <= maxDistance && (!best || d < best->second)) best = std::pair{a.area->id, d};
  }
  return best;
}

LaneletLocator::~LaneletLocator() = default;
LaneletLocator::LaneletLocator(LaneletLocator&&) noexcept = default;
LaneletLocator& LaneletLocator::operator=(LaneletLocator&&) noexcept = default;

std::vector<Id> LaneletLocator::containing(Point2 p) const {
  std::vector<std::size_t> hits;
  impl_->forCandidates(BoundingBox{p, p}, [&](const Entry& e) {
    if (Impl::inside(e, p)) hits.push_back(static_cast<std::size_t>(&e - impl_->entries.data()));
  });
  std::sort(hits.begin(), hits.end());
  std::vector<Id> ids;
  for (std::size_t i : hits) ids.push_back(impl_->entries[i].id);
  return ids;
}

bool LaneletLocator::contains(Id lanelet, Point2 p) const {
  const auto it = impl_->byId.find(lanelet);
  return it != impl_->byId.end() && Impl::inside(impl_->entries[it->second], p);
}

bool LaneletLocator::containsFootprint(Id lanelet, const OrientedBox& box) const {
  const auto it = impl_->byId.find(lanelet);
  return it != impl_->byId.end() && Impl::footprintInside(impl_->entries[it->second], box);
}

bool LaneletLocator::containsFootprint(std::span<const Id> lanelets, const OrientedBox& box,
                                       double spacing) const {
  std::vector<const Entry*> entries;
  for (Id id : lanelets) {
    const auto it = impl_->byId.find(id);
    if (it != impl_->byId.end()) entries.push_back(&impl_->entries[it->second]);
  }
  if (entries.empty()) return false;
  // One lanelet alone is checked exactly.
  for (const Entry* e : entries) {
    if (Impl::footprintInside(*e, box)) return true;
  }
  const auto corners = box.corners();
  for (std::size_t i = 0; i < 4; ++i) {
    const Point2 a = corners[i];
    const Point2 b = corners[(i + 1) % 4];
    const int steps = std::max(1, static_cast<int>(std::ceil(distance(a, b) / spacing)));
    for (int k = 0; k < steps; ++k) {
      const Point2 p = lerp(a, b, static_cast<double>(k) / steps);
      const bool covered = std::any_of(entries.begin(), entries.end(),
                                       [&](const Entry* e) { return Impl::inside(*e, p); });
      if (!covered) return false;
    }
  }
  return true;
}

std::optional<LaneletRef> LaneletLocator::locate(const Pose2& pose, const Route* route,
                                                 double maxHeadingError) const {
  std::optional<Candidate> best;
  impl_->forMatching(pose, route, maxHeadingError, [&](const Candidate& c) {
    if (!best || c.key() < best->key()) best = c;
  });
  if (!best) return std::nullopt;
  return best->ref;
}

std::vector<LaneletRef> LaneletLocator::candidates(const Pose2& pose, double maxHeadingError) const {
  std::vector<Candidate> found;
  impl_->forMatching(pose, nullptr, maxHeadingError, [&](const Candidate& c) { found.push_back(c); });
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) { return a.key() < b.key(); });
  std::vector<LaneletRef> refs;
  for (const Candidate& c : found) refs.push_back(c.ref);
  return refs;
}

std::optional<std::pair<LaneletRef, double>> LaneletLocator::nearest(Point2 p,
                                                                     double maxDistance) const {
  std::optional<std::pair<LaneletRef, double>> best;
  impl_->forCandidates(BoundingBox{p, p}.inflated(maxDistance), [&](const Entry& e) {
    if (!e.lanelet->vehicleAccess) return;
    double d = 0.0;
    if (!Impl::inside(e, p)) {
      d = std::min(e.lanelet->left.project(p).distance, e.lanelet->right.project(p).distance);
    }
    if (d <= maxDistance && (!best || d < best->second)) {
      best = std::pair{LaneletRef{e.id, false}, d};
    }
  });
  return best;
}

bool isSimplePolygon(std::span<const Point2> ring) {
  if (ring.size() < 3) return false;
  Polygon polygon;
  for (const Point2& p : ring) polygon.push_back(toCgal(p));
  return polygon.is_simple();
}

bool polygonContains(std::span<const Point2> ring, Point2 p) {
  const std::size_t n = ring.size();
  if (n < 3) return false;
  const CgalPoint q = toCgal(p);
  bool in = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    const CgalPoint a = toCgal(ring[i]);
    const CgalPoint b = toCgal(ring[j]);
    // On an edge (exactly): inside.
    if (CGAL::orientation(a, b, q) == CGAL::COLLINEAR && CGAL::collinear_are_ordered_along_line(a, q, b)) return true;
    // Crossing number with a ray to +x; half-open in y so that vertices count once.
    if ((a.y() > q.y()) != (b.y() > q.y())) {
      // q is left of the upward edge (or right of the downward one): the ray crosses it.
      const auto side = a.y() < b.y() ? CGAL::orientation(a, b, q) : CGAL::orientation(b, a, q);
      if (side == CGAL::LEFT_TURN) in = !in;
    }
  }
  return in;
}

bool polygonContainsPolyline(std::span<const Point2> ring, std::span<const Point2> line) {
  if (line.empty()) return true;
  if (ring.size() < 3 || !polygonContains(ring, line.front())) return false;
  // A dense grid over the ring's edges (compressed rows: counts, offsets, indices), so that
  // each segment of the line meets only the edges near it.
  BoundingBox box;
  for (const Point2& p : ring) box.extend(p);
  for (const Point2& p : line) box.extend(p);
  const double w = std::max(box.max.x - box.min.x, 1e-3);
  const double h = std::max(box.max.y - box.min.y, 1e-3);
  const double cell = std::max(1.0, 2.0 * std::sqrt(w * h / static_cast<double>(ring.size())));
  const long nx = static_cast<long>(w / cell) + 1;
  const long ny = static_cast<long>(h / cell) + 1;
  auto cx = [&](double x) { return std::clamp(static_cast<long>((x - box.min.x) / cell), 0L, nx - 1); };
  auto cy = [&](double y) { return std::clamp(static_cast<long>((y - box.min.y) / cell), 0L, ny - 1); };
  auto forCells = [&](Point2 a, Point2 b, auto&& visit) {
    for (long x = cx(std::min(a.x, b.x)); x <= cx(std::max(a.x, b.x)); ++x) {
      for (long y = cy(std::min(a.y, b.y)); y <= cy(std::max(a.y, b.y)); ++y) visit(static_cast<std::size_t>(x * ny + y));
    }
  };
  const std::size_t n = ring.size();
  std::vector<CgalPoint> points;
  points.reserve(n);
  for (const Point2& p : ring) points.push_back(toCgal(p));
  std::vector<std::size_t> offsets(static_cast<std::size_t>(nx * ny) + 1, 0);
  for (std::size_t i = 0; i < n; ++i) forCells(ring[i], ring[(i + 1) % n], [&](std::size_t k) { ++offsets[k + 1]; });
  for (std::size_t k = 1; k < offsets.size(); ++k) offsets[k] += offsets[k - 1];
  std::vector<std::size_t> edges(offsets.back());
  std::vector<std::size_t> fill(offsets.begin(), offsets.end() - 1);
  for (std::size_t i = 0; i < n; ++i) forCells(ring[i], ring[(i + 1) % n], [&](std::size_t k) { edges[fill[k]++] = i; });
  std::vector<std::size_t> stamp(n, 0);
  for (std::size_t j = 0; j + 1 < line.size(); ++j) {
    const CgalPoint a = toCgal(line[j]);
    const CgalPoint b = toCgal(line[j + 1]);
    bool crosses = false;
    forCells(line[j], line[j + 1], [&](std::size_t k) {
      for (std::size_t e = offsets[k]; e < offsets[k + 1] && !crosses; ++e) {
        const std::size_t i = edges[e];
        if (stamp[i] == j + 1) continue;  // already tested for this segment
        stamp[i] = j + 1;
        crosses = properlyCross(a, b, points[i], points[(i + 1) % n]);
      }
    });
    if (crosses) return false;
  }
  return true;
}

bool LaneletLocator::isSimple(Id lanelet) const {
  const auto it = impl_->byId.find(lanelet);
  return it != impl_->byId.end() && impl_->entries[it->second].polygon.is_simple();
}

}  // namespace arbiter::geometry
