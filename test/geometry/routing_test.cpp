// Routing, lane changes needed, corridors and ego localization on the handmade two-lane map
// (test/geometry/data/two_lanes.osm, described in its header comment) and on the real
// Lanelet2 example map.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/routing.hpp"
#include "test_support.hpp"

namespace arbiter::geometry {
namespace {

using test::corpus;

// Right lane 1000, 1001, 1002 (then the two-way 1020), left lane 1010, 1011, 1012; the centre
// line is dashed along the first two segments and solid along the third.
class geometry_TwoLanes : public ::testing::Test {
 protected:
  geometry_TwoLanes()
      : map_(loadLanelet2(test::corpus("two_lanes.osm"), UtmProjector({49.0005, 8.4005})).map),
        graph_(map_),
        locator_(map_) {}
  LaneletMap map_;
  RoutingGraph graph_;
  LaneletLocator locator_;
};

TEST_F(geometry_TwoLanes, GraphHasSuccessorAndAllowedLaneChangeEdgesOnly) {
  const auto edges = graph_.edges({1010, false});
  ASSERT_EQ(edges.size(), 2u);
  EXPECT_EQ(edges[0].to.id, 1011);
  EXPECT_EQ(edges[0].maneuver, Maneuver::Follow);
  EXPECT_EQ(edges[1].to.id, 1000);
  EXPECT_EQ(edges[1].maneuver, Maneuver::LaneChangeRight);
  EXPECT_EQ(graph_.edges({1012, false}).size(), 0u);  // solid line, lane ends
  EXPECT_FALSE(graph_.routable({1030, false}));       // crosswalk: not for cars
}

TEST_F(geometry_TwoLanes, RouteThroughWaypointsJoinsShortestLegs) {
  // Alone, the shortest route from 1010 to 1002 changes lanes at once; through 1011 it keeps
  // to the left lane first. The waypoints are the route's start, a lanelet of its path, its goal.
  const LaneletRef via[] = {{1010, false}, {1011, false}, {1002, false}};
  const auto route = graph_.routeThrough(via);
  ASSERT_TRUE(route);
  EXPECT_EQ(route->start().id, 1010);
  EXPECT_EQ(route->goal().id, 1002);
  EXPECT_EQ(route->laneChanges(), 1);
  const auto& path = route->path();
  EXPECT_TRUE(std::any_of(path.begin(), path.end(), [](const Route::Step& s) { return s.lanelet.id == 1011; }));
  // The waypoint between two legs appears once.
  EXPECT_EQ(std::count_if(path.begin(), path.end(), [](const Route::Step& s) { return s.lanelet.id == 1011; }), 1);
  EXPECT_EQ(route->laneChangesNeeded({1011, false}), 1);

  const LaneletRef one[] = {{1010, false}};
  EXPECT_FALSE(graph_.routeThrough(one));
  const LaneletRef blocked[] = {{1010, false}, {1012, false}, {1020, false}};  // 1012 ends at a solid line
  EXPECT_FALSE(graph_.routeThrough(blocked));
}

TEST_F(geometry_TwoLanes, RouteCountsLaneChangesNeeded) {
  const auto route = graph_.route({1010, false}, {1020, false});
  ASSERT_TRUE(route);
  EXPECT_EQ(route->laneChanges(), 1);
  EXPECT_EQ(route->start().id, 1010);
  EXPECT_EQ(route->goal().id, 1020);
  // 50 m left, half of the lanelet left sideways and half of the one entered, then 100 m.
  EXPECT_NEAR(route->length(), 200.0, 1.5);
  EXPECT_EQ(route->laneChangesNeeded({1010, false}), 1);
  EXPECT_EQ(route->laneChangesNeeded({1011, false}), 1);
  EXPECT_EQ(route->laneChangesNeeded({1000, false}), 0);
  EXPECT_EQ(route->laneChangesNeeded({1002, false}), 0);
  EXPECT_FALSE(route->contains({1012, false}));  // behind a solid line: goal unreachable
  EXPECT_EQ(route->next(map_, {1010, false}), (LaneletRef{1011, false}));
}

TEST_F(geometry_TwoLanes, RouteAgainstTheOneWayDirectionDoesNotExist) {
  EXPECT_FALSE(graph_.route({1002, false}, {1000, false}));
  // The two-way lanelet can be driven back, but leads nowhere then.
  EXPECT_TRUE(graph_.routable({1020, true}));
  EXPECT_FALSE(graph_.route({1020, true}, {1000, false}));
}

TEST_F(geometry_TwoLanes, FollowLaneCorridorEndsAtTheLastChanceToChangeLanes) {
  const auto route = graph_.route({1010, false}, {1020, false});
  ASSERT_TRUE(route);
  const auto c = followLaneCorridor(map_, *route, {1010, false});
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, Corridor::Kind::FollowLane);
  ASSERT_EQ(c->lanelets.size(), 2u);  // 1010, 1011: 1012 is behind the solid line
  EXPECT_EQ(c->lanelets.back().id, 1011);
  EXPECT_EQ(c->laneChangesNeeded, 1);
  EXPECT_NEAR(c->length(), 100.0, 1.0);
  EXPECT_EQ(c->speedLimits.size(), c->reference.size());
  EXPECT_NEAR(c->speedLimitAt(10.0), 30.0 / 3.6, 1e-9);  // lanelet 1010's speed limit
  EXPECT_NEAR(c->speedLimitAt(80.0), 50.0 / 3.6, 1e-9);
  const auto [left, right] = c->lateralLimitsAt(25.0);
  EXPECT_NEAR(left, 1.75, 0.05);
  EXPECT_NEAR(right, -1.75, 0.05);
  // On the right lane no change is needed: the corridor runs to the goal.
  const auto c2 = followLaneCorridor(map_, *route, {1000, false});
  ASSERT_TRUE(c2);
  EXPECT_EQ(c2->lanelets.size(), 4u);
  EXPECT_EQ(c2->laneChangesNeeded, 0);
  EXPECT_FALSE(followLaneCorridor(map_, *route, {1012, false}));  // not on the route
}

TEST_F(geometry_TwoLanes, LaneChangeCorridorCutsTheEgoLane) {
  const auto route = graph_.route({1010, false}, {1020, false});
  ASSERT_TRUE(route);
  const auto c = laneChangeCorridor(map_, *route, {1010, false}, Side::Right, 30.0);
  ASSERT_TRUE(c);
  EXPECT_EQ(c->kind, Corridor::Kind::LaneChangeRight);
  EXPECT_EQ(c->targetLanelets.front().id, 1000);
  EXPECT_EQ(c->targetLanelets.size(), 4u);
  EXPECT_EQ(c->laneChangesNeeded, 0);
  EXPECT_NEAR(c->egoLaneEnd, 30.0, 0.5);
  EXPECT_NEAR(c->length(), 200.0, 1.5);
  // Before the cut the corridor spans both lanes, after it only the target lane.
  auto [left, right] = c->lateralLimitsAt(10.0);
  EXPECT_NEAR(left, 5.25, 0.05);
  EXPECT_NEAR(right, -1.75, 0.05);
  std::tie(left, right) = c->lateralLimitsAt(60.0);
  EXPECT_NEAR(left, 1.75, 0.05);
  // No change to the left from the left lane, and none across the solid line.
  EXPECT_FALSE(laneChangeCorridor(map_, *route, {1010, false}, Side::Left, 30.0));
  EXPECT_FALSE(laneChangeCorridor(map_, *route, {1002, false}, Side::Left, 30.0));
}

TEST_F(geometry_TwoLanes, CorridorsCanStartAtTheEgo) {
  const auto route = graph_.route({1010, false}, {1020, false});
  ASSERT_TRUE(route);
  const Point2 ego = map_.directedAt({1010, false}).centre.pointAt(30.0);
  CorridorOptions options;
  options.from = ego;
  options.behind = 10.0;
  const auto c = followLaneCorridor(map_, *route, {1010, false}, options);
  ASSERT_TRUE(c);
  EXPECT_NEAR(c->length(), 80.0, 1.0);  // 100 m of lane, starting 10 m behind s = 30
  EXPECT_NEAR(c->reference.project(ego).s, 10.0, 0.05);
  EXPECT_EQ(c->speedLimits.size(), c->reference.size());
  EXPECT_NEAR(c->speedLimitAt(5.0), 30.0 / 3.6, 1e-9);
  EXPECT_NEAR(distance(c->left.front(), c->reference.front()), 1.75, 0.05);
  EXPECT_NEAR(distance(c->right.front(), c->reference.front()), 1.75, 0.05);
  // The lane change must now happen within 30 m of the ego.
  const auto lc = laneChangeCorridor(map_, *route, {1010, false}, Side::Right, 30.0, options);
  ASSERT_TRUE(lc);
  EXPECT_NEAR(lc->reference.project(ego).s, 10.0, 0.1);
  EXPECT_NEAR(lc->egoLaneEnd, 40.0, 0.5);
  EXPECT_NEAR(lc->length(), 200.0 - 20.0, 1.5);
}

TEST_F(geometry_TwoLanes, LocatesPointsAndTheEgoLanelet) {
  EXPECT_EQ(locator_.containing({25.0, 1.75}), std::vector<Id>{1000});
  EXPECT_EQ(locator_.containing({25.0, 5.0}), std::vector<Id>{1010});
  EXPECT_TRUE(locator_.containing({25.0, 20.0}).empty());
  // The crosswalk overlaps the road: both contain its points.
  EXPECT_EQ(locator_.containing({62.0, 1.0}).size(), 2u);
  EXPECT_EQ(locator_.locate({{25.0, 5.0}, 0.0}), (LaneletRef{1010, false}));
  EXPECT_FALSE(locator_.locate({{25.0, 5.0}, std::numbers::pi}));  // wrong way on a one-way lane
  EXPECT_EQ(locator_.locate({{175.0, 1.75}, std::numbers::pi}), (LaneletRef{1020, true}));
  const auto near = locator_.nearest({25.0, -1.0});
  ASSERT_TRUE(near);
  EXPECT_EQ(near->first.id, 1000);
  // About 1 m (UTM grid convergence tilts the handmade map by half a degree).
  EXPECT_NEAR(near->second, map_.laneletAt(1000).right.project({25.0, -1.0}).distance, 1e-9);
  EXPECT_NEAR(near->second, 1.0, 0.25);
  EXPECT_TRUE(locator_.isSimple(1000));
}

TEST_F(geometry_TwoLanes, FootprintContainment) {
  const OrientedBox inLane{{25.0, 1.75}, 0.0, 4.5, 1.8};
  EXPECT_TRUE(locator_.containsFootprint(1000, inLane));
  EXPECT_FALSE(locator_.containsFootprint(1010, inLane));
  const OrientedBox onLine{{25.0, 3.5}, 0.0, 4.5, 1.8};
  EXPECT_FALSE(locator_.containsFootprint(1000, onLine));
  const Id bothLanes[] = {1000, 1010};
  EXPECT_TRUE(locator_.containsFootprint(bothLanes, onLine));
  const OrientedBox acrossBorder{{50.0, 1.75}, 0.0, 4.5, 1.8};
  EXPECT_FALSE(locator_.containsFootprint(1000, acrossBorder));
  const Id lane[] = {1000, 1001};
  EXPECT_TRUE(locator_.containsFootprint(lane, acrossBorder));
  const OrientedBox rotated{{25.0, 1.75}, 0.8, 4.5, 1.8};  // sticks out of the 3.5 m lane
  EXPECT_FALSE(locator_.containsFootprint(1000, rotated));
}

TEST(geometry_ExampleMap, LocatesEveryVehicleLaneletAtItsCentre) {
  const auto path = test::sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const LaneletMap map = loadLanelet2(path, UtmProjector()).map;
  const LaneletLocator locator(map);
  std::size_t located = 0;
  std::size_t vehicle = 0;
  for (const Lanelet& l : map.lanelets()) {
    if (!l.vehicleAccess) continue;
    ++vehicle;
    const Point2 p = l.centre.pointAt(0.5 * l.centre.length());
    const double yaw = l.centre.headingAt(0.5 * l.centre.length());
    const auto ref = locator.locate({p, yaw});
    // Overlapping lanelets (intersections) may report another one with the same heading.
    if (ref && (ref->id == l.id || locator.contains(ref->id, p))) ++located;
  }
  EXPECT_EQ(located, vehicle);
}


// test/geometry/data/degenerate.osm (see its header comment).
TEST(geometry_DegenerateLanelets, AreCleanedOrWarnedAndNeverRoutedSilently) {
  // A Lanelet2 bound of zero length is an error (strict loading refuses the file), so the
  // file is loaded leniently: 1003 is left out and named.
  EXPECT_THROW(loadLanelet2(corpus("degenerate.osm"), UtmProjector({49.0005, 8.4005})), MapLoadError);
  LoadOptions lenient;
  lenient.strict = false;
  const MapLoadResult r = loadLanelet2(corpus("degenerate.osm"), UtmProjector({49.0005, 8.4005}), lenient);
  auto issue = [&](LoadIssue::Severity severity, Id id, const std::string& text) {
    return std::any_of(r.issues.begin(), r.issues.end(), [&](const LoadIssue& i) {
      return i.severity == severity && i.id == id && i.message.find(text) != std::string::npos;
    });
  };
  auto warned = [&](Id id, const std::string& text) { return issue(LoadIssue::Severity::Warning, id, text); };
  const LaneletMap& map = r.map;
  // The hook at the start of 1000's left bound is dropped; the lanelet stays usable.
  EXPECT_TRUE(warned(1000, "dropped the first point of its left bound"));
  EXPECT_EQ(map.laneletAt(1000).left.size(), 2u);
  EXPECT_FALSE(map.laneletAt(1000).degenerate);
  // The bowtie and the zero-length bound are named and kept out of routing.
  EXPECT_TRUE(warned(1002, "bounds cross each other"));
  EXPECT_TRUE(map.laneletAt(1002).degenerate);
  EXPECT_TRUE(issue(LoadIssue::Severity::Error, 1003, "right bound way 107 has zero length"));
  EXPECT_EQ(map.lanelet(1003), nullptr);
  const RoutingGraph graph(map);
  EXPECT_TRUE(graph.routable({1000, false}));
  EXPECT_FALSE(graph.routable({1002, false}));
  EXPECT_TRUE(graph.route({1000, false}, {1001, false}));
  // Containment stays defined on what could not be cleaned (even-odd: the bowtie's two wings),
  // and in a Debug build CGAL's simplicity precondition is not hit.
  const LaneletLocator locator(map);
  EXPECT_TRUE(locator.isSimple(1000));
  EXPECT_FALSE(locator.isSimple(1002));
  const Point2 leftWing = lerp(map.laneletAt(1002).left.front(), map.laneletAt(1002).right.front(), 0.5) + Point2{5.0, 0.0};
  EXPECT_EQ(locator.containing(leftWing), std::vector<Id>{1002});
  const Point2 aboveCrossing = lerp(map.laneletAt(1002).left.pointAt(20.0), map.laneletAt(1002).right.pointAt(20.0), 0.5) + Point2{0.0, 1.25};
  EXPECT_TRUE(locator.containing(aboveCrossing).empty());
}

TEST(geometry_DegenerateLanelets, CommonRoadBoundsAreCleanedToo) {
  // test/geometry/data/cr_degenerate.xml (see its header comment).
  const Scenario s = loadCommonRoad(corpus("cr_degenerate.xml"));
  auto warned = [&](Id id, const std::string& text) {
    return std::any_of(s.issues.begin(), s.issues.end(), [&](const LoadIssue& i) {
      return i.severity == LoadIssue::Severity::Warning && i.id == id && i.message.find(text) != std::string::npos;
    });
  };
  EXPECT_TRUE(warned(2, "left bound crosses itself (its segments 1 and 3); the lanelet is left out of routing"));
  EXPECT_TRUE(s.map.laneletAt(2).degenerate);
  EXPECT_EQ(s.map.laneletAt(2).left.size(), 5u);  // a loop is not cut: the lanelet is not moved
  EXPECT_TRUE(warned(3, "dropped the last point of its right bound"));
  EXPECT_FALSE(s.map.laneletAt(3).degenerate);
  EXPECT_EQ(s.map.laneletAt(3).right.size(), 2u);
  const RoutingGraph graph(s.map);
  EXPECT_FALSE(graph.routable({2, false}));
  EXPECT_TRUE(graph.routable({3, false}));
  EXPECT_FALSE(graph.route({1, false}, {3, false}));  // only through the degenerate 2
  EXPECT_TRUE(LaneletLocator(s.map).isSimple(3));
}

TEST(geometry_ExampleMap, ItsOneNonSimpleLaneletIsCleanedAtLoad) {
  const auto path = test::sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const MapLoadResult r = loadLanelet2(path, UtmProjector());
  // 45566's left bound starts with a point behind its start edge, so its outline crossed itself.
  const auto it = std::find_if(r.issues.begin(), r.issues.end(), [](const LoadIssue& i) { return i.id == 45566; });
  ASSERT_NE(it, r.issues.end());
  EXPECT_EQ(it->severity, LoadIssue::Severity::Warning);
  EXPECT_NE(it->message.find("dropped the first point of its left bound"), std::string::npos) << it->message;
  const LaneletLocator locator(r.map);
  for (const Lanelet& l : r.map.lanelets()) {
    EXPECT_TRUE(locator.isSimple(l.id)) << l.id;
    EXPECT_FALSE(l.degenerate) << l.id;
  }
}

TEST(geometry_ExampleMap, RouteAndCorridorsOfLanelet2sTutorial) {
  // Lanelet2's routing tutorial routes on this map from lanelet 4984315 to 2925017.
  const auto path = test::sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const LaneletMap map = loadLanelet2(path, UtmProjector()).map;
  const RoutingGraph graph(map);
  const auto route = graph.route({4984315, false}, {2925017, false});
  ASSERT_TRUE(route);
  EXPECT_EQ(route->laneChanges(), 1);
  EXPECT_GT(route->length(), 100.0);
  EXPECT_EQ(route->laneChangesNeeded(route->start()), 1);
  // Consecutive path lanelets are successors or lane-change neighbours of each other.
  for (std::size_t i = 1; i < route->path().size(); ++i) {
    const auto edges = graph.edges(route->path()[i - 1].lanelet);
    const bool linked = std::any_of(edges.begin(), edges.end(), [&](const RoutingEdge& e) {
      return e.to == route->path()[i].lanelet && e.maneuver == route->path()[i].via;
    });
    EXPECT_TRUE(linked) << "step " << i;
  }
  const auto c = followLaneCorridor(map, *route, route->start());
  ASSERT_TRUE(c);
  EXPECT_EQ(c->laneChangesNeeded, 1);
  EXPECT_GT(c->length(), 1.0);
  EXPECT_NEAR(c->speedLimitAt(0.5 * c->length()), 50.0 / 3.6, 1e-9);  // urban default
  // The needed change is possible from the start: its lane-change corridor needs none after it.
  std::optional<Corridor> change;
  for (const Side side : {Side::Left, Side::Right}) {
    if (auto lc = laneChangeCorridor(map, *route, route->start(), side, 40.0)) change = lc;
  }
  ASSERT_TRUE(change);
  EXPECT_EQ(change->laneChangesNeeded, 0);
  EXPECT_GT(change->length(), c->length());
  // The reference line lies inside the corridor's lanelets.
  const LaneletLocator locator(map);
  for (double s = 0.5; s < c->length(); s += 2.0) {
    const Point2 p = c->reference.pointAt(s);
    const bool inside = std::any_of(c->lanelets.begin(), c->lanelets.end(),
                                    [&](const LaneletRef& r) { return locator.contains(r.id, p); });
    EXPECT_TRUE(inside) << "s = " << s;
  }
}

TEST_F(geometry_TwoLanes, FindsTheParkingArea) {
  // The parking area spans x 10..40, y -15..-5 (before the UTM tilt of the handmade map).
  const Id parking = map_.areas().front().id;
  EXPECT_EQ(locator_.areasContaining({25.0, -10.0}), std::vector<Id>{parking});
  const auto inside = locator_.nearestArea({25.0, -10.0}, "parking", 20.0);
  ASSERT_TRUE(inside);
  EXPECT_EQ(inside->first, parking);
  EXPECT_DOUBLE_EQ(inside->second, 0.0);
  const auto outside = locator_.nearestArea({25.0, -20.0}, "parking", 20.0);
  ASSERT_TRUE(outside);
  EXPECT_NEAR(outside->second, 5.0, 0.3);
  EXPECT_FALSE(locator_.nearestArea({25.0, -20.0}, "parking", 3.0));
  EXPECT_FALSE(locator_.nearestArea({25.0, -10.0}, "keepout", 20.0));
  EXPECT_TRUE(locator_.areasContaining({25.0, 1.75}).empty());
}

TEST(geometry_ExampleMap, FindsParkingAreas) {
  const auto path = test::sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const LaneletMap map = loadLanelet2(path, UtmProjector()).map;
  const LaneletLocator locator(map);
  std::size_t parking = 0;
  for (const Area& a : map.areas()) {
    if (a.subtype != "parking") continue;
    ++parking;
    // From a vertex of its outline, a parking area is at distance 0 and contains the point.
    const Point2 corner = a.outer.front().front();
    const auto near = locator.nearestArea(corner, "parking", 20.0);
    ASSERT_TRUE(near) << "area " << a.id;
    EXPECT_NEAR(near->second, 0.0, 1e-9) << "area " << a.id;
    const auto ids = locator.areasContaining(corner);
    EXPECT_NE(std::find(ids.begin(), ids.end(), a.id), ids.end()) << "area " << a.id;
  }
  EXPECT_EQ(parking, 19u);
  EXPECT_FALSE(locator.nearestArea({0.0, 0.0}, "parking", 20.0));
}

TEST(geometry_CommonRoadRouting, PlanningProblemsRouteToTheirGoals) {
  for (const char* file : {"USA_US101-3_3_T-1.xml", "USA_Peach-4_8_T-1.xml"}) {
    const auto path = test::sharedData(std::string("commonroad/") + file);
    ARBITER_REQUIRE_DATA(path);
    const Scenario s = loadCommonRoad(path);
    const RoutingGraph graph(s.map);
    const LaneletLocator locator(s.map);
    const PlanningProblem& p = s.planningProblems.front();
    std::vector<LaneletRef> goals;
    for (const GoalState& g : p.goals) {
      for (Id id : g.lanelets) goals.push_back({id, false});
    }
    const RouteQuery q = planRoute(graph, locator, p.initial.position, p.initial.orientation, goals);
    ASSERT_TRUE(q.route) << file;
    EXPECT_NE(std::find(goals.begin(), goals.end(), q.route->goal()), goals.end()) << file;
  }
}

}  // namespace
}  // namespace arbiter::geometry
