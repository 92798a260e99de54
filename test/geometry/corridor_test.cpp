// Corridors on the real maps of ../shared/data: along every route between 50 random pairs of
// lanelets (seeded), every follow-lane and lane-change corridor from every lanelet of the path
// must be a simple polygon (CGAL's Polygon_2::is_simple) with its reference line inside.

#include <gtest/gtest.h>

#include <random>

#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/routing.hpp"
#include "test_support.hpp"

namespace arbiter::geometry {
namespace {

/// Inside the ring or within a micrometre of its outline (the reference starts and ends on the
/// corridor's closing edges, where rounding puts it either side).
bool inRing(const std::vector<Point2>& ring, Point2 p) {
  if (polygonContains(ring, p)) return true;
  std::vector<Point2> closed = ring;
  closed.push_back(ring.front());
  return Polyline(closed).project(p).distance < 1e-6;
}

/// Every reference vertex and segment midpoint lies in the corridor.
bool referenceInside(const Corridor& c, const std::vector<Point2>& ring) {
  const auto& pts = c.reference.points();
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!inRing(ring, pts[i])) return false;
    if (i + 1 < pts.size() && !inRing(ring, lerp(pts[i], pts[i + 1], 0.5))) return false;
  }
  return true;
}

class geometry_CorridorsOnRealMaps : public ::testing::TestWithParam<const char*> {};

TEST_P(geometry_CorridorsOnRealMaps, AreSimplePolygonsWithTheReferenceInside) {
  const auto path = test::sharedData(GetParam());
  ARBITER_REQUIRE_DATA(path);
  const LoadedMap loaded = loadMap(path, LoadOptions{});
  const LaneletMap& map = loaded.map();
  const RoutingGraph graph(map);
  std::vector<LaneletRef> routable;
  for (const DirectedLanelet& d : map.directedLanelets()) {
    if (graph.routable(d.ref)) routable.push_back(d.ref);
  }
  ASSERT_GE(routable.size(), 2u);
  std::mt19937 rng(14);
  std::uniform_int_distribution<std::size_t> pick(0, routable.size() - 1);
  std::size_t routes = 0;
  std::size_t corridors = 0;
  std::size_t laneChanges = 0;
  for (int attempt = 0; attempt < 20000 && routes < 50; ++attempt) {
    const LaneletRef from = routable[pick(rng)];
    const LaneletRef to = routable[pick(rng)];
    if (from == to) continue;
    const auto route = graph.route(from, to);
    if (!route) continue;
    ++routes;
    for (const Route::Step& step : route->path()) {
      const DirectedLanelet& d = map.directedAt(step.lanelet);
      const Point2 middle = d.centre.pointAt(0.5 * d.centre.length());
      for (const bool fromEgo : {false, true}) {
        CorridorOptions options;
        if (fromEgo) options.from = middle;
        std::vector<std::pair<std::string, std::optional<Corridor>>> made;
        made.emplace_back("follow lane", followLaneCorridor(map, *route, step.lanelet, options));
        for (const Side side : {Side::Left, Side::Right}) {
          for (const double cut : {30.0, 60.0}) {
            made.emplace_back(std::string(side == Side::Left ? "change left" : "change right") + " cut " +
                                  std::to_string(static_cast<int>(cut)),
                              laneChangeCorridor(map, *route, step.lanelet, side, cut, options));
          }
        }
        for (const auto& [what, c] : made) {
          if (!c) continue;
          ++corridors;
          laneChanges += c->kind != Corridor::Kind::FollowLane ? 1 : 0;
          const std::vector<Point2> ring = c->outline();
          EXPECT_TRUE(isSimplePolygon(ring))
              << GetParam() << ": " << what << " corridor from lanelet " << step.lanelet.id
              << (step.lanelet.inverted ? " (inverted)" : "") << (fromEgo ? " at its middle" : "")
              << " on the route " << from.id << " -> " << to.id;
          EXPECT_TRUE(referenceInside(*c, ring))
              << GetParam() << ": reference outside the " << what << " corridor from lanelet " << step.lanelet.id
              << (fromEgo ? " at its middle" : "") << " on the route " << from.id << " -> " << to.id;
        }
      }
    }
  }
  EXPECT_EQ(routes, 50u) << GetParam();
  EXPECT_GT(corridors, 100u);
  RecordProperty("corridors", static_cast<int>(corridors));
  RecordProperty("lane_change_corridors", static_cast<int>(laneChanges));
}

INSTANTIATE_TEST_SUITE_P(SharedMaps, geometry_CorridorsOnRealMaps,
                         ::testing::Values("lanelet2/mapping_example.osm", "commonroad/USA_US101-3_3_T-1.xml",
                                           "commonroad/USA_Peach-4_8_T-1.xml", "commonroad/FRA_Anglet-1_1_T-1.xml",
                                           "commonroad/ZAM_Tjunction-1_23_T-1.xml",
                                           "commonroad/ZAM_Tjunction-1_24_T-1.xml",
                                           // Not in ../shared/data; from commonroad-io's test scenarios
                                           // where a user has them (ARBITER_SHARED_DATA).
                                           "commonroad/USA_Lanker-1_1_T-1.xml", "commonroad/DEU_A9-3_1_T-1.xml",
                                           "commonroad/ARG_Carcarana-4_5_T-1.xml"),
                         [](const ::testing::TestParamInfo<const char*>& param) {
                           std::string name = std::filesystem::path(param.param).stem().string();
                           for (char& c : name) {
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           }
                           return name;
                         });

TEST(geometry_PolygonPredicates, SimplicityAndContainmentAreExact) {
  const std::vector<Point2> square{{0, 0}, {4, 0}, {4, 4}, {0, 4}};
  EXPECT_TRUE(isSimplePolygon(square));
  EXPECT_TRUE(polygonContains(square, {2, 2}));
  EXPECT_TRUE(polygonContains(square, {4, 2}));   // on the outline
  EXPECT_TRUE(polygonContains(square, {0, 0}));   // a vertex
  EXPECT_FALSE(polygonContains(square, {4.000001, 2}));
  const std::vector<Point2> bowtie{{0, 0}, {4, 4}, {4, 0}, {0, 4}};
  EXPECT_FALSE(isSimplePolygon(bowtie));
  EXPECT_TRUE(polygonContains(bowtie, {1, 2}));   // the left wing
  EXPECT_FALSE(polygonContains(bowtie, {2, 3}));  // between the wings
  const std::vector<Point2> repeated{{0, 0}, {4, 0}, {4, 0}, {4, 4}, {0, 4}};
  EXPECT_FALSE(isSimplePolygon(repeated));  // as in CGAL
  EXPECT_TRUE(polygonContains(repeated, {2, 2}));
}

}  // namespace
}  // namespace arbiter::geometry
