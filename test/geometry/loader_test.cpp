// Loaders on real data (counts of ../shared/data/README.md), on the handmade map and on the
// corpus of broken files, each of which must give one clear error naming file, element and id.

#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <fstream>
#include <cstdio>
#include <iterator>
#include <numbers>
#include <sstream>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/traffic_rules.hpp"
#include "test_support.hpp"

namespace arbiter::geometry {
namespace {

/// Test name from a file name: "cr_bad_version.xml" -> "cr_bad_version_xml".
template <typename Case>
std::string fileTestName(const ::testing::TestParamInfo<Case>& info) {
  std::string name = info.param.file;
  for (char& c : name) {
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  }
  return name;
}

using test::corpus;
using test::sharedData;

std::size_t count(const std::map<std::string, std::size_t>& m, const std::string& key) {
  const auto it = m.find(key);
  return it == m.end() ? 0 : it->second;
}

TEST(geometry_Lanelet2, ExampleMapHasTheCountsOfTheDataReadme) {
  const auto path = sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  std::vector<LoadIssue> issues;
  const osm::File raw = osm::parse(path, issues);
  EXPECT_FALSE(hasErrors(issues));
  EXPECT_EQ(raw.nodes.size(), 2258u);
  // One way is marked action='delete' (a JOSM edit) and is skipped, as Lanelet2 does.
  EXPECT_EQ(raw.ways.size() + raw.deleted, 1141u);
  EXPECT_EQ(raw.deleted, 1u);
  EXPECT_EQ(raw.relations.size(), 456u);

  const UtmProjector projector(kLanelet2ExampleOrigin);
  const MapLoadResult result = buildLanelet2Map(raw, projector);
  const LaneletMap& map = result.map;
  EXPECT_FALSE(hasErrors(result.issues));
  LoadedMap loaded;
  loaded.lanelet2 = loadLanelet2(path, projector).map;
  const MapSummary s = summarize(loaded);
  EXPECT_EQ(s.lanelets, 371u);
  EXPECT_EQ(count(s.laneletsBySubtype, "road"), 337u);
  EXPECT_EQ(count(s.laneletsBySubtype, "bicycle_lane"), 14u);
  EXPECT_EQ(count(s.laneletsBySubtype, "crosswalk"), 8u);
  EXPECT_EQ(count(s.laneletsBySubtype, "highway"), 8u);
  EXPECT_EQ(count(s.laneletsBySubtype, "rail"), 2u);
  EXPECT_EQ(count(s.laneletsBySubtype, "walkway"), 2u);
  EXPECT_EQ(s.regulatoryElements, 9u);
  EXPECT_EQ(count(s.regulatoryElementsByKind, "traffic_light"), 6u);
  EXPECT_EQ(count(s.regulatoryElementsByKind, "right_of_way"), 2u);
  EXPECT_EQ(count(s.regulatoryElementsByKind, "speed_limit"), 1u);
  EXPECT_EQ(s.areas, 76u);
  EXPECT_EQ(count(s.areasBySubtype, "parking"), 19u);
  EXPECT_EQ(count(s.areasBySubtype, "vegetation"), 25u);
  EXPECT_EQ(count(s.areasBySubtype, "walkway"), 19u);
  EXPECT_EQ(count(s.areasBySubtype, "traffic_island"), 5u);
  EXPECT_EQ(count(s.areasBySubtype, "building"), 3u);
  EXPECT_EQ(count(s.areasBySubtype, "exit"), 3u);
  EXPECT_EQ(count(s.areasBySubtype, "keepout"), 2u);

  // Projected extent of the lanelets as with Lanelet2's UTM projector at origin 49, 8.4
  // (README: x 944-4305, y 185-1226); areas reach a little further west.
  BoundingBox box;
  for (const Lanelet& l : map.lanelets()) {
    box.extend(l.left.bounds());
    box.extend(l.right.bounds());
  }
  EXPECT_NEAR(box.min.x, 944.3, 0.5);
  EXPECT_NEAR(box.max.x, 4304.6, 0.5);
  EXPECT_NEAR(box.min.y, 185.2, 0.5);
  EXPECT_NEAR(box.max.y, 1226.3, 0.5);
  EXPECT_LE(map.bounds().min.x, box.min.x);
}

TEST(geometry_Lanelet2, ReorientsAboutHalfOfTheLeftBounds) {
  const auto path = sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const LaneletMap map = loadLanelet2(path, UtmProjector()).map;
  std::size_t againstRight = 0;
  for (const Lanelet& l : map.lanelets()) {
    againstRight += l.leftInverted != l.rightInverted ? 1 : 0;
    // After re-orientation the bounds' ends pair up straight, not crosswise...
    const double straight = distance(l.left.front(), l.right.front()) + distance(l.left.back(), l.right.back());
    const double crossed = distance(l.left.front(), l.right.back()) + distance(l.left.back(), l.right.front());
    EXPECT_LE(straight, crossed) << "lanelet " << l.id;
    // ...and the left bound lies left of the centre line.
    EXPECT_GT(l.centre.project(l.left.pointAt(0.5 * l.left.length())).lateral, 0.0) << "lanelet " << l.id;
    EXPECT_LT(l.centre.project(l.right.pointAt(0.5 * l.right.length())).lateral, 0.0) << "lanelet " << l.id;
    EXPECT_GE(l.speedLimit, 49.0 / 3.6) << "lanelet " << l.id;
  }
  EXPECT_GT(againstRight, 371u / 4);
  EXPECT_LT(againstRight, 371u * 3 / 4);
}

TEST(geometry_Lanelet2, KeepsSixtyFourBitIds) {
  const auto path = sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const LaneletMap map = loadLanelet2(path, UtmProjector()).map;
  const auto maxId = std::max_element(map.points().begin(), map.points().end(),
                                      [](const MapPoint& a, const MapPoint& b) { return a.id < b.id; });
  EXPECT_EQ(maxId->id, 9205694161876915621);
  EXPECT_NE(map.lanelet(9178926741377113721), nullptr);
}

TEST(geometry_Lanelet2, ExampleMapHasRoutableRelations) {
  const auto path = sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const LaneletMap map = loadLanelet2(path, UtmProjector()).map;
  std::size_t withSuccessor = 0;
  std::size_t laneChanges = 0;
  for (const DirectedLanelet& d : map.directedLanelets()) {
    if (!d.lanelet->vehicleAccess) continue;
    withSuccessor += d.successors.empty() ? 0 : 1;
    laneChanges += d.leftNeighbour && d.leftNeighbour->laneChangeAllowed ? 1 : 0;
    laneChanges += d.rightNeighbour && d.rightNeighbour->laneChangeAllowed ? 1 : 0;
  }
  EXPECT_GT(withSuccessor, 300u);
  EXPECT_GT(laneChanges, 20u);
}

TEST(geometry_Lanelet2, HandmadeMapRelations) {
  const LaneletMap map =
      loadLanelet2(corpus("two_lanes.osm"), UtmProjector({49.0005, 8.4005})).map;
  ASSERT_EQ(map.lanelets().size(), 8u);
  ASSERT_EQ(map.areas().size(), 1u);
  EXPECT_EQ(map.areas().front().subtype, "parking");
  // Coordinates are local metres from the projector's origin.
  const Lanelet& r0 = map.laneletAt(1000);
  EXPECT_NEAR(r0.right.front().x, 0.0, 0.05);
  EXPECT_NEAR(r0.right.front().y, 0.0, 0.05);
  EXPECT_NEAR(r0.right.back().x, 50.0, 0.5);  // UTM scale differs slightly from the generator
  EXPECT_NEAR(r0.centre.length(), 50.0, 0.5);
  // The middle left curb is stored reversed and comes out re-oriented.
  const Lanelet& l1 = map.laneletAt(1011);
  EXPECT_TRUE(l1.leftInverted);
  EXPECT_LT(l1.left.front().x, l1.left.back().x);
  EXPECT_NEAR(map.laneletAt(1010).speedLimit, 30.0 / 3.6, 1e-9);  // speed limit element
  EXPECT_NEAR(r0.speedLimit, 50.0 / 3.6, 1e-9);                   // German urban default

  const DirectedLanelet& d0 = map.directedAt({1000, false});
  ASSERT_EQ(d0.successors.size(), 1u);
  EXPECT_EQ(d0.successors.front().id, 1001);
  ASSERT_TRUE(d0.leftNeighbour);
  EXPECT_EQ(d0.leftNeighbour->lanelet.id, 1010);
  EXPECT_TRUE(d0.leftNeighbour->laneChangeAllowed);  // dashed
  EXPECT_FALSE(d0.rightNeighbour);
  const DirectedLanelet& d2 = map.directedAt({1002, false});
  ASSERT_TRUE(d2.leftNeighbour);
  EXPECT_FALSE(d2.leftNeighbour->laneChangeAllowed);  // solid
  // Successor across the reversed way, by shared node ids.
  ASSERT_EQ(map.directedAt({1010, false}).successors.size(), 1u);
  EXPECT_EQ(map.directedAt({1010, false}).successors.front().id, 1011);
  // The two-way lanelet is drivable both ways; one-way lanelets only forward.
  EXPECT_NE(map.directed({1020, true}), nullptr);
  EXPECT_EQ(map.directed({1000, true}), nullptr);
  ASSERT_EQ(map.directedAt({1002, false}).successors.size(), 1u);
  EXPECT_EQ(map.directedAt({1002, false}).successors.front(), (LaneletRef{1020, false}));
  EXPECT_FALSE(map.laneletAt(1030).vehicleAccess);
}

// --- CommonRoad -------------------------------------------------------------------------------

struct CommonRoadCase {
  const char* file;
  const char* version;
  std::size_t lanelets;
  std::size_t dynamicObstacles;
  std::size_t planningProblems;
  std::size_t trafficLights;
  std::size_t trafficSigns;
};

class geometry_CommonRoad : public ::testing::TestWithParam<CommonRoadCase> {};

TEST_P(geometry_CommonRoad, RealScenarioHasTheCountsOfTheDataReadme) {
  const CommonRoadCase& c = GetParam();
  const auto path = sharedData(std::string("commonroad/") + c.file);
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  EXPECT_EQ(s.version, c.version);
  EXPECT_DOUBLE_EQ(s.timeStep, 0.1);
  EXPECT_EQ(s.map.lanelets().size(), c.lanelets);
  const auto dynamic = std::count_if(s.obstacles.begin(), s.obstacles.end(),
                                     [](const Obstacle& o) { return o.dynamic; });
  EXPECT_EQ(static_cast<std::size_t>(dynamic), c.dynamicObstacles);
  EXPECT_EQ(s.planningProblems.size(), c.planningProblems);
  std::size_t lights = 0;
  std::size_t signs = 0;
  for (const RegulatoryElement& r : s.map.regulatoryElements()) {
    lights += r.kind == RegulatoryElement::Kind::TrafficLight ? 1 : 0;
    signs += r.kind == RegulatoryElement::Kind::TrafficSign ? 1 : 0;
  }
  EXPECT_EQ(lights, c.trafficLights);
  EXPECT_EQ(signs, c.trafficSigns);
  for (const Obstacle& o : s.obstacles) {
    EXPECT_FALSE(o.trajectory.empty()) << "obstacle " << o.id;
    EXPECT_GT(o.shape.length, 0.0);
  }
  for (const Lanelet& l : s.map.lanelets()) {
    // Duplicate consecutive points are gone.
    for (std::size_t i = 1; i < l.left.size(); ++i) EXPECT_GT(distance(l.left[i - 1], l.left[i]), 0.0);
    for (std::size_t i = 1; i < l.right.size(); ++i) EXPECT_GT(distance(l.right[i - 1], l.right[i]), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(
    RealData, geometry_CommonRoad,
    ::testing::Values(CommonRoadCase{"USA_US101-3_3_T-1.xml", "2018b", 12, 12, 1, 0, 0},
                      CommonRoadCase{"USA_Peach-4_8_T-1.xml", "2020a", 79, 9, 1, 4, 79},
                      CommonRoadCase{"FRA_Anglet-1_1_T-1.xml", "2020a", 20, 8, 1, 0, 2}),
    fileTestName<CommonRoadCase>);

TEST(geometry_CommonRoadDetails, HighwayLaneChangesAndGoal) {
  const auto path = sharedData("commonroad/USA_US101-3_3_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  const DirectedLanelet& d = s.map.directedAt({31, false});
  ASSERT_TRUE(d.rightNeighbour);
  EXPECT_EQ(d.rightNeighbour->lanelet.id, 33);
  EXPECT_TRUE(d.rightNeighbour->laneChangeAllowed);
  EXPECT_EQ(d.successors.front().id, 29);
  ASSERT_EQ(s.planningProblems.size(), 1u);
  const PlanningProblem& p = s.planningProblems.front();
  EXPECT_EQ(p.id, 396);
  ASSERT_EQ(p.goals.size(), 1u);
  EXPECT_EQ(p.goals.front().lanelets, std::vector<Id>{31});
  ASSERT_TRUE(p.goals.front().timeStep);
  EXPECT_DOUBLE_EQ(p.goals.front().timeStep->min, 30.0);
  EXPECT_NEAR(p.initial.velocity, 9.65, 1e-9);
}

TEST(geometry_CommonRoadDetails, SpeedLimitsFromSigns) {
  const auto path = sharedData("commonroad/USA_Peach-4_8_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  EXPECT_NEAR(s.map.laneletAt(43349).speedLimit, 15.6464, 1e-6);
}

TEST(geometry_CommonRoadDetails, SetBasedStatesTakeTheCentreAndKeepTheSet) {
  // test/geometry/data/cr_set_based_2018b.xml, numbers from its header comment.
  const Scenario s = loadCommonRoad(corpus("cr_set_based_2018b.xml"));
  ASSERT_EQ(s.obstacles.size(), 2u);
  const Obstacle& o = s.obstacles.front();
  EXPECT_EQ(o.id, 10);
  EXPECT_FALSE(o.initial.exact());
  EXPECT_NEAR(o.initial.position.x, 30.0, 1e-12);
  EXPECT_NEAR(o.initial.position.y, 1.75, 1e-12);
  ASSERT_EQ(o.initial.positionSet.size(), 1u);
  EXPECT_EQ(o.initial.positionSet.front().kind, Shape::Kind::Rectangle);
  EXPECT_DOUBLE_EQ(o.initial.positionSet.front().length, 2.0);
  ASSERT_TRUE(o.initial.orientationSet);
  EXPECT_EQ(*o.initial.orientationSet, (Interval{-0.1, 0.1}));
  EXPECT_NEAR(o.initial.orientation, 0.0, 1e-12);
  ASSERT_TRUE(o.initial.velocitySet);
  EXPECT_EQ(*o.initial.velocitySet, (Interval{18.0, 22.0}));
  EXPECT_NEAR(o.initial.velocity, 20.0, 1e-12);
  EXPECT_FALSE(o.initial.accelerationSet);
  ASSERT_EQ(o.trajectory.size(), 3u);
  EXPECT_EQ(o.trajectory[0].positionSet.front().kind, Shape::Kind::Circle);
  EXPECT_NEAR(o.trajectory[0].position.x, 32.0, 1e-12);
  EXPECT_TRUE(o.trajectory[0].orientationSet == std::nullopt);
  EXPECT_EQ(o.trajectory[1].positionSet.front().kind, Shape::Kind::Polygon);
  EXPECT_NEAR(o.trajectory[1].position.x, 33.0, 1e-12);  // the triangle's centroid
  EXPECT_NEAR(o.trajectory[1].position.y, 2.0, 1e-12);
  ASSERT_EQ(o.trajectory[2].positionSet.size(), 2u);  // two rectangles of equal area
  EXPECT_NEAR(o.trajectory[2].position.x, 36.0, 1e-12);
  EXPECT_TRUE(s.obstacles[1].initial.exact());
  EXPECT_TRUE(s.planningProblems.front().initial.exact());

  // A prediction has one box for all its states, so it grows to cover every state's set
  // around the 4.5 x 1.8 m car. The initial rectangle (2 x 1 m) with +-0.1 rad needs
  // 4.5 cos 0.1 + 1.8 sin 0.1 + 2 = 6.66 m; the triangle reaches 2 m ahead, behind and to the
  // left of its centroid: 4.5 + 4 = 8.5 m long and 1.8 + 4 = 5.8 m wide.
  const PredictedObject p = toPredictedObject(o, s.timeStep);
  EXPECT_NEAR(p.prediction.front().pose.position.x, 30.0, 1e-12);
  EXPECT_NEAR(p.length, 8.5, 1e-9);
  EXPECT_NEAR(p.width, 5.8, 1e-9);
  Obstacle initialOnly = o;
  initialOnly.trajectory.clear();
  const PredictedObject q = toPredictedObject(initialOnly, s.timeStep);
  EXPECT_NEAR(q.length, 4.5 * std::cos(0.1) + 1.8 * std::sin(0.1) + 2.0, 1e-9);
  EXPECT_NEAR(q.width, 4.5 * std::sin(0.1) + 1.8 * std::cos(0.1) + 1.0, 1e-9);
  EXPECT_DOUBLE_EQ(toPredictedObject(s.obstacles[1], s.timeStep).length, 4.0);
}

// Files from commonroad-io's test scenarios that ../shared/data does not hold: they run where
// a user's own copy is given (ARBITER_SHARED_DATA) and skip elsewhere.

TEST(geometry_CommonRoadDetails, SetBasedScenarioOfTheA9Loads) {
  // A valid 2018b file whose obstacles have rectangles as positions and intervals as
  // orientation and velocity in every state; it used to be refused ("state has no exact
  // position point").
  const auto path = sharedData("commonroad/DEU_A9-3_1_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  EXPECT_EQ(s.version, "2018b");
  EXPECT_DOUBLE_EQ(s.timeStep, 0.2);
  EXPECT_EQ(s.map.lanelets().size(), 32u);
  EXPECT_EQ(s.obstacles.size(), 9u);
  for (const Obstacle& o : s.obstacles) {
    EXPECT_FALSE(o.initial.exact()) << "obstacle " << o.id;
    EXPECT_FALSE(o.trajectory.empty()) << "obstacle " << o.id;
  }
  const auto it = std::find_if(s.obstacles.begin(), s.obstacles.end(), [](const Obstacle& o) { return o.id == 3536; });
  ASSERT_NE(it, s.obstacles.end());
  const ObstacleState& initial = it->initial;
  ASSERT_EQ(initial.positionSet.size(), 1u);
  EXPECT_EQ(initial.positionSet.front().kind, Shape::Kind::Rectangle);
  EXPECT_NEAR(initial.position.x, 351.6643758281, 1e-9);
  EXPECT_NEAR(initial.position.y, -5866.331045464546, 1e-9);
  ASSERT_TRUE(initial.orientationSet);
  EXPECT_NEAR(initial.orientation, 0.5 * (0.0011 + 0.0347), 1e-12);
  ASSERT_TRUE(initial.velocitySet);
  EXPECT_NEAR(initial.velocity, 0.5 * (27.0104 + 27.4908), 1e-12);
  // The planning problem's initial state is exact; its goal is a time interval alone.
  ASSERT_EQ(s.planningProblems.size(), 1u);
  const PlanningProblem& p = s.planningProblems.front();
  EXPECT_TRUE(p.initial.exact());
  ASSERT_EQ(p.goals.size(), 1u);
  EXPECT_EQ(p.goals.front().timeStep, (Interval{0.0, 30.0}));
  EXPECT_TRUE(p.goals.front().lanelets.empty() && p.goals.front().areas.empty());
  // Predictions see the sets: the box covers the car at every position and orientation of them.
  const PredictedObject predicted = toPredictedObject(*it, s.timeStep);
  EXPECT_GT(predicted.length, it->shape.length + 0.5);
  EXPECT_GT(predicted.width, it->shape.width + 0.3);
}

TEST(geometry_CommonRoadDetails, CarcaranaHasItsTwentyFourIntersections) {
  // Issue 14 counted 25; every version of this file in commonroad-io declares 24
  // <intersection> elements with 92 incomings (grep agrees).
  const auto path = sharedData("commonroad/ARG_Carcarana-4_5_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  EXPECT_EQ(s.version, "2020a");
  EXPECT_EQ(s.map.lanelets().size(), 368u);
  const auto& intersections = s.map.intersections();
  EXPECT_EQ(intersections.size(), 24u);
  std::size_t incomings = 0;
  for (const Intersection& i : intersections) {
    EXPECT_GE(i.incomings.size(), 2u) << "intersection " << i.id;
    for (const IntersectionIncoming& in : i.incomings) {
      ++incomings;
      EXPECT_FALSE(in.lanelets.empty()) << "incoming " << in.id;
      for (Id l : in.lanelets) EXPECT_NE(s.map.lanelet(l), nullptr) << "incoming " << in.id << " lanelet " << l;
    }
  }
  EXPECT_EQ(incomings, 92u);
  // The behaviors see them through the traffic-rule index, each declared, with lanelets inside.
  const TrafficRuleIndex rules(s.map);
  EXPECT_EQ(rules.intersections().size(), 24u);
  for (const IntersectionInfo& i : rules.intersections()) {
    EXPECT_TRUE(i.declared) << "intersection " << i.id;
    EXPECT_FALSE(i.lanelets.empty()) << "intersection " << i.id;
    EXPECT_FALSE(i.incoming.empty()) << "intersection " << i.id;
  }
  EXPECT_TRUE(rules.issues().empty());
  std::size_t speedSigns = 0;
  for (const RegulatoryElement& r : s.map.regulatoryElements()) speedSigns += r.kind == RegulatoryElement::Kind::TrafficSign ? 1 : 0;
  EXPECT_EQ(speedSigns, 18u);
}

TEST(geometry_CommonRoadDetails, LankerLoadsStrictly) {
  const auto path = sharedData("commonroad/USA_Lanker-1_1_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  EXPECT_EQ(s.version, "2018b");
  EXPECT_EQ(s.map.lanelets().size(), 91u);
  EXPECT_EQ(s.obstacles.size(), 24u);
}

TEST(geometry_CommonRoadGoal, ExactStatesMeetEveryPropertyTheGoalGives) {
  GoalState goal;
  goal.timeStep = Interval{10.0, 20.0};
  goal.velocity = Interval{5.0, 10.0};
  goal.orientation = Interval{3.0, 3.5};  // across +-pi: 3.3 and -2.98 both lie in it
  goal.areas.push_back(Shape{Shape::Kind::Rectangle, 10.0, 4.0, 0.0, Point2{50.0, 0.0}, 0.0, {}});
  const LaneletMap none;
  ObstacleState s;
  s.timeStep = 15;
  s.velocity = 7.0;
  s.orientation = -2.98;
  s.position = {54.9, 1.9};
  EXPECT_EQ(matchGoal(goal, s, none), GoalMatch::Whole);
  s.orientation = 3.3;
  EXPECT_EQ(matchGoal(goal, s, none), GoalMatch::Whole);
  ObstacleState late = s;
  late.timeStep = 21;
  EXPECT_EQ(matchGoal(goal, late, none), GoalMatch::No);
  ObstacleState slow = s;
  slow.velocity = 4.9;
  EXPECT_EQ(matchGoal(goal, slow, none), GoalMatch::No);
  ObstacleState turned = s;
  turned.orientation = 0.0;
  EXPECT_EQ(matchGoal(goal, turned, none), GoalMatch::No);
  ObstacleState outside = s;
  outside.position = {55.1, 0.0};
  EXPECT_EQ(matchGoal(goal, outside, none), GoalMatch::No);
  // A goal of time alone (DEU_A9-3_1_T-1.xml has one) holds anywhere within it.
  const GoalState timeOnly{Interval{0.0, 30.0}, {}, {}, {}, {}};
  EXPECT_EQ(matchGoal(timeOnly, outside, none), GoalMatch::Whole);
}

TEST(geometry_CommonRoadGoal, SetBasedStatesAreJudgedByTheirSets) {
  GoalState goal;
  goal.velocity = Interval{5.0, 10.0};
  goal.orientation = Interval{-0.2, 0.2};
  goal.areas.push_back(Shape{Shape::Kind::Circle, 0.0, 0.0, 3.0, Point2{0.0, 0.0}, 0.0, {}});
  const LaneletMap none;
  ObstacleState s;
  s.position = {0.0, 0.0};
  s.velocity = 7.0;
  s.positionSet.push_back(Shape{Shape::Kind::Rectangle, 2.0, 1.0, 0.0, Point2{0.0, 0.0}, 0.3, {}});
  s.velocitySet = Interval{6.0, 8.0};
  s.orientationSet = Interval{-0.1, 0.1};
  EXPECT_EQ(matchGoal(goal, s, none), GoalMatch::Whole);
  // The value meets the goal, the set not wholly: each property on its own.
  ObstacleState fast = s;
  fast.velocitySet = Interval{4.0, 10.0};
  EXPECT_EQ(matchGoal(goal, fast, none), GoalMatch::CentreOnly);
  ObstacleState wide = s;
  wide.orientationSet = Interval{-0.3, 0.3};
  EXPECT_EQ(matchGoal(goal, wide, none), GoalMatch::CentreOnly);
  // A set circle of 2.95 m lies inside the 3 m goal circle, but the 16-gon around it does not
  // lie inside the 16-gon in the goal: conservatively not the whole set.
  ObstacleState spread = s;
  spread.positionSet.front() = Shape{Shape::Kind::Circle, 0.0, 0.0, 2.95, Point2{0.0, 0.0}, 0.0, {}};
  EXPECT_EQ(matchGoal(goal, spread, none), GoalMatch::CentreOnly);
  spread.positionSet.front().radius = 2.5;
  EXPECT_EQ(matchGoal(goal, spread, none), GoalMatch::Whole);
  spread.positionSet.front().radius = 3.5;
  EXPECT_EQ(matchGoal(goal, spread, none), GoalMatch::CentreOnly);
  // The value is tested on the exact circle: 2.99 m out lies in it, though outside its 16-gon.
  ObstacleState rim;
  rim.velocity = 7.0;
  rim.position = {2.99 * std::cos(std::numbers::pi / 16.0), 2.99 * std::sin(std::numbers::pi / 16.0)};
  EXPECT_EQ(matchGoal(goal, rim, none), GoalMatch::Whole);
  ObstacleState off = s;
  off.position = {3.5, 0.0};
  off.positionSet.front().centre = off.position;
  EXPECT_EQ(matchGoal(goal, off, none), GoalMatch::No);
}

TEST(geometry_CommonRoadGoal, GoalLaneletsOfTheHighwayScenario) {
  const auto path = sharedData("commonroad/USA_US101-3_3_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario sc = loadCommonRoad(path);
  // Its goal: lanelet 31, time steps 30-31, 0-8.6007 m/s.
  const PlanningProblem& p = sc.planningProblems.front();
  EXPECT_EQ(matchGoal(p, p.initial, sc.map), GoalMatch::No);  // time step 0, 9.65 m/s
  const Lanelet& goal = sc.map.laneletAt(31);
  ObstacleState there = p.initial;
  there.timeStep = 30;
  there.velocity = 8.0;
  EXPECT_EQ(matchGoal(p, there, sc.map), GoalMatch::Whole);  // the ego starts on lanelet 31
  there.velocity = 8.7;
  EXPECT_EQ(matchGoal(p, there, sc.map), GoalMatch::No);
  there.velocity = 8.0;
  there.position = goal.centre.pointAt(0.5 * goal.centre.length());
  there.orientation = goal.centre.headingAt(0.5 * goal.centre.length());
  EXPECT_EQ(matchGoal(p, there, sc.map), GoalMatch::Whole);
  // A 1 x 0.5 m position set around it still lies in the lanelet; one wider than the lane not.
  there.positionSet.push_back(Shape{Shape::Kind::Rectangle, 1.0, 0.5, 0.0, there.position, there.orientation, {}});
  EXPECT_EQ(matchGoal(p, there, sc.map), GoalMatch::Whole);
  there.positionSet.front().width = 10.0;
  EXPECT_EQ(matchGoal(p, there, sc.map), GoalMatch::CentreOnly);
}

TEST(geometry_CommonRoadDetails, RoadUsersMakeLaneletsOneWayOrBidirectional) {
  // test/geometry/data/cr_users.xml: 1 -> 2 -> 3, with 2 and 3 two-way for cars.
  const Scenario s = loadCommonRoad(corpus("cr_users.xml"));
  const LaneletMap& map = s.map;
  EXPECT_TRUE(map.laneletAt(1).oneWay);
  EXPECT_FALSE(map.laneletAt(2).oneWay);
  EXPECT_FALSE(map.laneletAt(3).oneWay);
  EXPECT_TRUE(map.laneletAt(5).oneWay);
  EXPECT_TRUE(map.laneletAt(5).vehicleAccess);
  EXPECT_FALSE(map.laneletAt(4).vehicleAccess);  // bicycles only
  EXPECT_EQ(map.directed({1, true}), nullptr);
  ASSERT_NE(map.directed({2, true}), nullptr);
  ASSERT_NE(map.directed({3, true}), nullptr);
  // Driving back: 3 inverted leads into 2 inverted; 2 inverted leads nowhere (1 is one-way).
  EXPECT_EQ(map.directedAt({3, true}).successors, (std::vector<LaneletRef>{LaneletRef{2, true}}));
  EXPECT_TRUE(map.directedAt({2, true}).successors.empty());
  EXPECT_EQ(map.directedAt({2, true}).predecessors, (std::vector<LaneletRef>{LaneletRef{3, true}}));
  EXPECT_EQ(map.directedAt({2, false}).successors, (std::vector<LaneletRef>{LaneletRef{3, false}}));
  // The inverted direction runs along the bounds backwards.
  EXPECT_NEAR(map.directedAt({3, true}).centre.front().x, 150.0, 1e-9);
  const RoutingGraph graph(map);
  EXPECT_TRUE(graph.route({3, true}, {2, true}));
  EXPECT_FALSE(graph.route({3, true}, {1, false}));
  EXPECT_TRUE(graph.route({1, false}, {3, false}));
}

// --- Projection -------------------------------------------------------------------------------

/// An OSM map of straight one-way lanelets 50 m long in a grid of `roads` east-west and as many
/// north-south roads of `segments` lanelets each, centred on (lat0, lon0): the roads around
/// lat 0, lon 0 cross the equator and the prime meridian. Node ids count up from 1.
std::string gridMap(double lat0, double lon0, int roads, int segments) {
  // Metres per degree at lat0 on WGS84: meridional and prime-vertical radii of curvature.
  const double phi = lat0 * std::numbers::pi / 180.0;
  const double a = 6378137.0;
  const double e2 = 0.00669437999014;
  const double w = 1.0 - e2 * std::sin(phi) * std::sin(phi);
  const double perLat = a * (1.0 - e2) / std::pow(w, 1.5) * std::numbers::pi / 180.0;
  const double perLon = a / std::sqrt(w) * std::cos(phi) * std::numbers::pi / 180.0;
  std::string nodes;
  std::string ways;
  std::string relations;
  Id next = 1;
  auto node = [&](double x, double y) {
    const Id id = next++;
    char buffer[160];
    std::snprintf(buffer, sizeof buffer, "  <node id='%lld' lat='%.9f' lon='%.9f'/>\n",
                  static_cast<long long>(id), lat0 + y / perLat, lon0 + x / perLon);
    nodes += buffer;
    return id;
  };
  auto way = [&](const std::vector<Id>& ids, const char* subtype) {
    const Id id = next++;
    ways += "  <way id='" + std::to_string(id) + "'>";
    for (Id n : ids) ways += "<nd ref='" + std::to_string(n) + "'/>";
    ways += std::string("<tag k='type' v='line_thin'/><tag k='subtype' v='") + subtype + "'/></way>\n";
    return id;
  };
  const double half = 0.5 * segments * 50.0;
  for (const bool eastWest : {true, false}) {
    for (int r = 0; r < roads; ++r) {
      const double offset = (r - 0.5 * (roads - 1)) * 30.0;
      std::vector<Id> left;
      std::vector<Id> right;
      for (int k = 0; k <= segments; ++k) {
        const double along = -half + 50.0 * k;
        left.push_back(eastWest ? node(along, offset + 3.5) : node(offset - 3.5, along));
        right.push_back(eastWest ? node(along, offset) : node(offset, along));
      }
      for (int k = 0; k < segments; ++k) {
        const Id l = way({left[k], left[k + 1]}, "solid");
        const Id rr = way({right[k], right[k + 1]}, "solid");
        relations += "  <relation id='" + std::to_string(next++) + "'><member type='way' ref='" + std::to_string(l) +
                     "' role='left'/><member type='way' ref='" + std::to_string(rr) +
                     "' role='right'/><tag k='type' v='lanelet'/><tag k='subtype' v='road'/>"
                     "<tag k='location' v='urban'/></relation>\n";
      }
    }
  }
  return "<?xml version='1.0' encoding='UTF-8'?>\n<osm version='0.6'>\n" + nodes + ways + relations + "</osm>\n";
}

std::filesystem::path writeTemp(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

TEST(geometry_Projection, MapAroundLatZeroLonZeroLoadsAroundItsOwnOrigin) {
  const auto path = writeTemp("arbiter_equator.osm", gridMap(0.0, 0.0, 20, 10));
  // Projected around Karlsruhe's origin, as before, every node fails (zone 32 does not reach).
  try {
    (void)loadLanelet2(path, UtmProjector(kLanelet2ExampleOrigin));
    FAIL() << "projected around Karlsruhe";
  } catch (const MapLoadError& e) {
    EXPECT_GT(e.issues().size(), 800u);
  }
  // By default the origin comes from the map: its south-west corner, rounded down to 0.1°.
  const MapLoadResult r = loadLanelet2(path, LoadOptions{});
  EXPECT_FALSE(hasErrors(r.issues));
  EXPECT_EQ(r.map.lanelets().size(), 400u);
  EXPECT_DOUBLE_EQ(r.projection->origin.lat, -0.1);
  EXPECT_DOUBLE_EQ(r.projection->origin.lon, -0.1);
  EXPECT_EQ(r.projection->kind, ProjectionKind::Utm);
  EXPECT_EQ(r.projection->utmZone, 30);
  // Every lanelet is 50 m long within UTM's scale error there (about 0.1 %), across the
  // equator and the prime meridian alike, and consecutive lanelets connect.
  for (const Lanelet& l : r.map.lanelets()) EXPECT_NEAR(l.centre.length(), 50.0, 0.075) << l.id;
  std::size_t connected = 0;
  for (const DirectedLanelet& d : r.map.directedLanelets()) connected += d.successors.size();
  EXPECT_EQ(connected, 40u * 9u);
  // --origin and a transverse Mercator around it: true lengths.
  LoadOptions tm;
  tm.origin = GeoPoint{0.0, 0.0};
  tm.projection = ProjectionKind::TransverseMercator;
  const MapLoadResult t = loadLanelet2(path, tm);
  EXPECT_FALSE(hasErrors(t.issues));
  EXPECT_EQ(t.projection->kind, ProjectionKind::TransverseMercator);
  for (const Lanelet& l : t.map.lanelets()) EXPECT_NEAR(l.centre.length(), 50.0, 0.005) << l.id;
  const BoundingBox box = t.map.bounds();
  // Centred on the origin but for the grid's own offset: its north-south roads reach 3.5 m
  // further west, its east-west roads 3.5 m further north.
  EXPECT_NEAR(0.5 * (box.min.x + box.max.x), -1.75, 0.01);
  EXPECT_NEAR(0.5 * (box.min.y + box.max.y), 1.75, 0.01);
  std::filesystem::remove(path);
}

TEST(geometry_Projection, PolarMapFallsBackToTransverseMercator) {
  const auto path = writeTemp("arbiter_polar.osm", gridMap(85.5, 20.0, 2, 4));
  const MapLoadResult r = loadLanelet2(path, LoadOptions{});
  EXPECT_FALSE(hasErrors(r.issues));
  EXPECT_EQ(r.projection->kind, ProjectionKind::TransverseMercator);  // outside UTM's band
  for (const Lanelet& l : r.map.lanelets()) EXPECT_NEAR(l.centre.length(), 50.0, 0.05) << l.id;
  LoadOptions utm;
  utm.projection = ProjectionKind::Utm;
  EXPECT_THROW((void)loadLanelet2(path, utm), MapLoadError);
  std::filesystem::remove(path);
}

TEST(geometry_Projection, ExampleMapKeepsLanelet2sCoordinates) {
  const auto path = sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  const MapLoadResult automatic = loadLanelet2(path, LoadOptions{});
  EXPECT_DOUBLE_EQ(automatic.projection->origin.lat, 49.0);
  EXPECT_DOUBLE_EQ(automatic.projection->origin.lon, 8.4);
  EXPECT_EQ(automatic.projection->kind, ProjectionKind::Utm);
  EXPECT_EQ(automatic.projection->utmZone, 32);
  EXPECT_TRUE(automatic.projection->north);
  const LaneletMap lanelet2 = loadLanelet2(path, UtmProjector(kLanelet2ExampleOrigin)).map;
  ASSERT_EQ(automatic.map.points().size(), lanelet2.points().size());
  for (std::size_t i = 0; i < lanelet2.points().size(); ++i) {
    EXPECT_EQ(automatic.map.points()[i].position, lanelet2.points()[i].position);
  }
}

TEST(geometry_Projection, LocalProjectorRoundTripsAndKeepsScale) {
  const LocalProjector p({48.7, 11.4});
  EXPECT_NEAR(p.forward({48.7, 11.4}).x, 0.0, 1e-9);
  EXPECT_NEAR(p.forward({48.7, 11.4}).y, 0.0, 1e-9);
  for (const GeoPoint g : {GeoPoint{48.9, 11.1}, GeoPoint{48.1, 12.3}, GeoPoint{49.5, 10.0}}) {
    const GeoPoint back = p.reverse(p.forward(g));
    EXPECT_NEAR(back.lat, g.lat, 1e-9);
    EXPECT_NEAR(back.lon, g.lon, 1e-9);
  }
  // One second of latitude along the origin's meridian is 30.9 m there (scale 1 on it).
  EXPECT_NEAR(p.forward({48.7 + 1.0 / 3600.0, 11.4}).y, 30.89, 0.01);
  EXPECT_THROW(LocalProjector({91.0, 0.0}), std::invalid_argument);
}

// --- Broken files -----------------------------------------------------------------------------

struct BrokenCase {
  const char* file;
  const char* element;  ///< expected element kind of the first error ("" for the file itself)
  std::optional<Id> id;
  const char* problem;  ///< substring of the message
};

class geometry_BrokenFile : public ::testing::TestWithParam<BrokenCase> {};

TEST_P(geometry_BrokenFile, GivesOneClearError) {
  const BrokenCase& c = GetParam();
  const auto path = corpus(std::string("broken/") + c.file);
  try {
    (void)loadMap(path, UtmProjector());
    FAIL() << c.file << " loaded without error";
  } catch (const MapLoadError& e) {
    const auto& issues = e.issues();
    const auto first = std::find_if(issues.begin(), issues.end(), [](const LoadIssue& i) {
      return i.severity == LoadIssue::Severity::Error;
    });
    ASSERT_NE(first, issues.end());
    EXPECT_EQ(first->file, path.string());
    EXPECT_EQ(first->element, c.element) << e.what();
    EXPECT_EQ(first->id, c.id) << e.what();
    EXPECT_NE(first->message.find(c.problem), std::string::npos) << e.what();
    // The exception's message names the file, the element and the problem.
    const std::string what = e.what();
    EXPECT_NE(what.find(c.file), std::string::npos) << what;
    EXPECT_NE(what.find(c.problem), std::string::npos) << what;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Corpus, geometry_BrokenFile,
    ::testing::Values(
        BrokenCase{"truncated.osm", "", std::nullopt, "not well-formed XML"},
        BrokenCase{"missing_node.osm", "way", 10, "refers to missing node 99"},
        BrokenCase{"short_bound.osm", "lanelet", 100, "too short"},
        BrokenCase{"missing_bound.osm", "lanelet", 100, "has no right bound"},
        BrokenCase{"unknown_regulatory_element.osm", "lanelet", 100,
                   "missing regulatory element 500"},
        BrokenCase{"bad_coordinates.osm", "node", 2, "invalid coordinates"},
        BrokenCase{"duplicate_id.osm", "node", 1, "duplicate id"},
        BrokenCase{"open_area.osm", "area", 200, "ring is not closed"},
        BrokenCase{"huge_id.osm", "node", std::nullopt, "not a 64-bit integer"},
        BrokenCase{"polar_node.osm", "node", 2, "cannot be projected"},
        BrokenCase{"wrong_root.xml", "", std::nullopt, "neither <osm>"},
        BrokenCase{"cr_unknown_successor.xml", "lanelet", 1, "unknown lanelet 9"},
        BrokenCase{"cr_short_bound.xml", "lanelet", 1, "too short"},
        BrokenCase{"cr_bad_version.xml", "commonRoad", std::nullopt, "2017a"},
        BrokenCase{"cr_bad_number.xml", "lanelet", 1, "invalid coordinates"},
        BrokenCase{"cr_obstacle_and_goal.xml", "dynamicObstacle", 7, "has no <shape>"},
        BrokenCase{"cr_bad_cycle.xml", "trafficLight", 5, "color 'blue'"},
        BrokenCase{"cr_stop_line_unknown_light.xml", "lanelet", 1, "stopLine refers to unknown traffic light 6"},
        BrokenCase{"cr_intersection_unknown_lanelet.xml", "intersection", 7, "successorsStraight refers to unknown lanelet 8"},
        BrokenCase{"no_such_file.osm", "", std::nullopt, "cannot open"}),
    fileTestName<BrokenCase>);

TEST(geometry_BrokenFileDetails, AllErrorsAreCollected) {
  try {
    (void)loadMap(corpus("broken/missing_bound.osm"), UtmProjector());
    FAIL();
  } catch (const MapLoadError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[1].id, 101);
    EXPECT_NE(e.issues()[1].message.find("missing way 77"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("and 1 more error)"), std::string::npos);
  }
  try {
    (void)loadCommonRoad(corpus("broken/cr_obstacle_and_goal.xml"));
    FAIL();
  } catch (const MapLoadError& e) {
    ASSERT_EQ(e.issues().size(), 2u);
    EXPECT_EQ(e.issues()[1].element, "planningProblem");
    EXPECT_NE(e.issues()[1].message.find("unknown lanelet 5"), std::string::npos);
  }
}

TEST(geometry_BrokenFileDetails, LenientModeReturnsTheIssuesAndLeavesBrokenElementsOut) {
  LoadOptions lenient;
  lenient.strict = false;
  const MapLoadResult r =
      loadLanelet2(corpus("broken/missing_node.osm"), UtmProjector(), lenient);
  EXPECT_TRUE(r.map.lanelets().empty());
  ASSERT_EQ(r.issues.size(), 2u);  // the way and the lanelet that uses it
  EXPECT_EQ(r.issues[1].element, "lanelet");
  EXPECT_NE(r.issues[1].message.find("could not be loaded"), std::string::npos);
}

// Damaged copies of the real map, built in memory: every cut and every removed node must give an
// error naming what is missing, never a crash and never a quietly smaller map.
TEST(geometry_BrokenFileDetails, DamagedExampleMapsAlwaysFailLoudly) {
  const auto path = sharedData("lanelet2/mapping_example.osm");
  ARBITER_REQUIRE_DATA(path);
  std::ifstream in(path);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const UtmProjector projector;
  for (const double fraction : {0.05, 0.3, 0.5, 0.77, 0.99}) {
    std::vector<LoadIssue> issues;
    const auto cut = static_cast<std::size_t>(fraction * static_cast<double>(text.size()));
    const osm::File raw = osm::parseString(text.substr(0, cut), "cut.osm", issues);
    ASSERT_TRUE(hasErrors(issues)) << "cut at " << cut;
    EXPECT_EQ(issues.front().message.rfind("not well-formed XML", 0), 0u);
  }
  // Remove the definition of nodes that ways use.
  for (const char* node : {"39000", "9205694161876915621", "43134"}) {
    const std::string key = std::string("<node id='") + node + "'";
    const auto begin = text.find(key);
    ASSERT_NE(begin, std::string::npos) << node;
    const auto end = text.find('\n', begin);
    const std::string damaged = text.substr(0, begin) + text.substr(end + 1);
    std::vector<LoadIssue> issues;
    const osm::File raw = osm::parseString(damaged, "damaged.osm", issues);
    EXPECT_FALSE(hasErrors(issues));
    try {
      (void)buildLanelet2Map(raw, projector, {}, issues);
      ADD_FAILURE() << "map without node " << node << " loaded";
    } catch (const MapLoadError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("refers to missing node ") + node), std::string::npos)
          << e.what();
    }
  }
}

TEST(geometry_BrokenFileDetails, FloodsCollapseToTheFirstTwentyOfEachKind) {
  const auto path = writeTemp("arbiter_flood.osm", gridMap(0.0, 0.0, 20, 10));
  try {
    (void)loadLanelet2(path, UtmProjector(kLanelet2ExampleOrigin));
    FAIL();
  } catch (const MapLoadError& e) {
    const IssueSummary summary = summarizeIssues(e.issues(), 20);
    // 880 nodes cannot be projected, 800 ways miss them, 400 lanelets miss their bounds (left
    // and right are two kinds).
    ASSERT_EQ(summary.kinds.size(), 4u);
    EXPECT_EQ(summary.kinds[0].count, 880u);
    EXPECT_EQ(summary.kinds[0].element, "node");
    EXPECT_EQ(summary.kinds[1].count, 800u);
    EXPECT_EQ(summary.kinds[2].count, 400u);
    EXPECT_EQ(summary.kinds[3].count, 400u);
    std::size_t shown = 0;
    for (const auto& kind : summary.kinds) {
      EXPECT_EQ(kind.shown.size(), 20u);
      shown += kind.shown.size();
      for (const LoadIssue& issue : kind.shown) EXPECT_EQ(issueKind(issue), kind.kind);
    }
    EXPECT_EQ(shown, 80u);
    EXPECT_EQ(summary.kinds[0].shown.front().id, e.issues().front().id);  // file order kept
    std::ostringstream text;
    writeIssues(text, e.issues(), 20);
    const std::string out = text.str();
    EXPECT_EQ(std::count(out.begin(), out.end(), '\n'), 84);  // 80 issues and 4 summary lines
    EXPECT_NE(out.find("... and 860 more errors like: node #: cannot be projected"), std::string::npos) << out;
  }
  std::filesystem::remove(path);
}

TEST(geometry_BrokenFileDetails, SyntaxErrorsNameTheLine) {
  try {
    (void)loadLanelet2(corpus("broken/truncated.osm"), UtmProjector());
    FAIL();
  } catch (const MapLoadError& e) {
    ASSERT_TRUE(e.issues().front().line);
    EXPECT_EQ(*e.issues().front().line, 5);
  }
}

}  // namespace
}  // namespace arbiter::geometry
