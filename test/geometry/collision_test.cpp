// Collision checks (FCL narrow phase, time-aligned) and lane gaps.

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/routing.hpp"
#include "test_support.hpp"

namespace arbiter::geometry {
namespace {

/// Straight motion along +x from x0 at speed v, sampled every dt for n steps.
std::vector<TimedPose> straight(double x0, double y, double v, double dt = 0.1, int n = 50) {
  std::vector<TimedPose> out;
  for (int k = 0; k < n; ++k) {
    const double t = k * dt;
    out.push_back({t, {{x0 + v * t, y}, 0.0}, v});
  }
  return out;
}

PredictedObject object(Id id, double x0, double y, double v, double length = 4.0,
                       double width = 2.0) {
  return {id, length, width, straight(x0, y, v)};
}

TEST(geometry_Collision, FirstCollisionTimeOfARearEnd) {
  // Ego 4.8 m at 10 m/s from 0; leader 4 m at 5 m/s from 20: gap 15.6 m closes at 5 m/s.
  const auto ego = straight(0.0, 0.0, 10.0);
  const std::vector<PredictedObject> objects{object(7, 20.0, 0.0, 5.0)};
  const CollisionReport r = CollisionChecker().check({4.8, 1.9}, ego, objects);
  ASSERT_TRUE(r.collision);
  EXPECT_EQ(r.firstCollisionObject, 7);
  // Contact at t = 15.6 / 5 = 3.12 s: first sample at or after it is 3.2 s.
  EXPECT_NEAR(*r.firstCollisionTime, 3.2, 1e-9);
  EXPECT_NEAR(r.penetrationDepth, 0.4, 1e-6);  // 0.08 s * 5 m/s closing
  EXPECT_DOUBLE_EQ(r.minDistance, 0.0);
}

TEST(geometry_Collision, MinimumDistanceWhenPassing) {
  // Oncoming object on the neighbouring lane, 3.5 m to the left: boxes 1.55 m apart laterally.
  const auto ego = straight(0.0, 0.0, 10.0);
  std::vector<TimedPose> oncoming;
  for (int k = 0; k < 50; ++k) {
    const double t = k * 0.1;
    oncoming.push_back({t, {{60.0 - 10.0 * t, 3.5}, std::numbers::pi}, 10.0});
  }
  const std::vector<PredictedObject> objects{{3, 4.0, 2.0, oncoming}, object(4, 200.0, 0.0, 10.0)};
  const CollisionReport r = CollisionChecker().check({4.8, 1.9}, ego, objects);
  EXPECT_FALSE(r.collision);
  EXPECT_NEAR(r.minDistance, 3.5 - 0.95 - 1.0, 1e-6);
  EXPECT_EQ(r.minDistanceObject, 3);
  // The boxes are alongside (and the distance minimal) while |20 t - 60| <= 4.4: t in 2.78..3.22.
  EXPECT_NEAR(*r.minDistanceTime, 3.0, 0.22 + 1e-9);
}

TEST(geometry_Collision, TimeAlignmentIgnoresWhereObjectsWereAtOtherTimes) {
  // A crossing object passes the ego's path long before the ego gets there.
  const auto ego = straight(0.0, 0.0, 10.0);
  std::vector<TimedPose> crossing;
  for (int k = 0; k < 50; ++k) {
    const double t = k * 0.1;
    crossing.push_back({t, {{40.0, -5.0 + 10.0 * t}, 0.5 * std::numbers::pi}, 10.0});
  }
  const std::vector<PredictedObject> objects{{5, 4.0, 2.0, crossing}};
  const CollisionReport r = CollisionChecker().check({4.8, 1.9}, ego, objects);
  EXPECT_FALSE(r.collision);
  EXPECT_GT(r.minDistance, 5.0);
}

TEST(geometry_Collision, StaticObjectsAndPredictionSpans) {
  const auto ego = straight(0.0, 0.0, 10.0);
  PredictedObject parked{9, 4.0, 2.0, {{0.0, {{30.0, 0.0}, 0.0}, 0.0}}};  // one state: stays
  const std::vector<PredictedObject> objects{parked};
  const CollisionReport r = CollisionChecker().check({4.8, 1.9}, ego, objects);
  ASSERT_TRUE(r.collision);
  EXPECT_NEAR(*r.firstCollisionTime, 2.6, 1e-9);  // front at 2.4 + 10t reaches 28 at t = 2.56
  // Outside a prediction's time span the object is unknown, not standing still.
  PredictedObject shortLived = object(10, 30.0, 0.0, 0.0);
  shortLived.prediction.resize(5);
  EXPECT_FALSE(stateAt(shortLived, 1.0));
  const std::vector<PredictedObject> objects2{shortLived};
  EXPECT_FALSE(CollisionChecker().check({4.8, 1.9}, ego, objects2).collision);
}

TEST(geometry_Collision, InterpolatesPredictions) {
  const PredictedObject o{1, 4.0, 2.0, {{0.0, {{0.0, 0.0}, 3.0}, 0.0}, {1.0, {{10.0, 0.0}, -3.0}, 10.0}}};
  const auto s = stateAt(o, 0.5);
  ASSERT_TRUE(s);
  EXPECT_NEAR(s->pose.position.x, 5.0, 1e-12);
  EXPECT_NEAR(s->speed, 5.0, 1e-12);
  // Yaw goes the short way round through pi.
  EXPECT_NEAR(std::abs(s->pose.yaw), std::numbers::pi, 1e-9);
}

TEST(geometry_LaneGaps, LeaderAndFollowerOnTheTargetLane) {
  const LaneletMap map =
      loadLanelet2(test::corpus("two_lanes.osm"), UtmProjector({49.0005, 8.4005})).map;
  const Corridor left = laneCorridor(map, {1010, false});
  const double yaw = left.reference.headingAt(50.0);
  // Ego on the right lane at s = 50, objects on the left lane at s = 70 (slower) and 30 (faster).
  const Point2 ego = map.directedAt({1001, false}).centre.pointAt(0.0);
  auto predicted = [&](Id id, double s, double v) {
    return PredictedObject{id, 4.0, 2.0, {{0.0, {left.reference.pointAt(s), yaw}, v}}};
  };
  const std::vector<PredictedObject> objects{predicted(1, 70.0, 5.0), predicted(2, 30.0, 15.0),
                                             predicted(3, 90.0, 5.0),
                                             {4, 4.0, 2.0, {{0.0, {ego, yaw}, 0.0}}}};
  const LaneGaps gaps = laneGaps(left, {ego, yaw}, 10.0, {4.8, 1.9}, objects, 0.0);
  ASSERT_TRUE(gaps.leader);
  ASSERT_TRUE(gaps.follower);
  EXPECT_EQ(gaps.leader->object, 1);
  EXPECT_NEAR(gaps.leader->gap, 20.0 - 4.4, 0.2);
  EXPECT_NEAR(gaps.leader->ttc, (20.0 - 4.4) / 5.0, 0.05);
  EXPECT_EQ(gaps.follower->object, 2);
  EXPECT_NEAR(gaps.follower->gap, 20.0 - 4.4, 0.2);
  EXPECT_NEAR(gaps.follower->ttc, (20.0 - 4.4) / 5.0, 0.05);
  // Object 4 stands beside the ego on its own lane: neither leader nor follower of the target lane.
}

TEST(geometry_Collision, RealScenarioPredictions) {
  const auto path = test::sharedData("commonroad/USA_US101-3_3_T-1.xml");
  ARBITER_REQUIRE_DATA(path);
  const Scenario s = loadCommonRoad(path);
  std::vector<PredictedObject> objects;
  for (const Obstacle& o : s.obstacles) objects.push_back(toPredictedObject(o, s.timeStep));
  ASSERT_EQ(objects.size(), 12u);
  // The recorded vehicles never overlap each other.
  for (std::size_t i = 0; i < objects.size(); ++i) {
    std::vector<PredictedObject> others;
    for (std::size_t j = 0; j < objects.size(); ++j) if (j != i) others.push_back(objects[j]);
    const auto r = CollisionChecker().check({objects[i].length, objects[i].width},
                                            objects[i].prediction, others);
    EXPECT_FALSE(r.collision) << "obstacle " << objects[i].id << " hits " << r.firstCollisionObject.value_or(0);
  }
  // Gap test on the ego's lane neighbours: the recorded traffic gives leaders and followers.
  const auto& map = s.map;
  std::size_t withLeader = 0;
  std::size_t withFollower = 0;
  for (const Lanelet& l : map.lanelets()) {
    const Corridor lane = laneCorridor(map, {l.id, false});
    // The recorded vehicles are 30-100 m down the 197 m road: put the ego among them.
    const Pose2 ego{lane.reference.pointAt(0.3 * lane.length()), lane.reference.headingAt(0.3 * lane.length())};
    const LaneGaps gaps = laneGaps(lane, ego, 10.0, {4.5, 1.8}, objects, 0.0);
    if (gaps.leader) {
      ++withLeader;
      EXPECT_GT(gaps.leader->objectS, lane.reference.project(ego.position).s);
    }
    withFollower += gaps.follower ? 1 : 0;
  }
  EXPECT_GT(withLeader, 0u);
  EXPECT_GT(withFollower, 0u);
  // The planning problem's initial state is clear of every recorded vehicle at t = 0.
  const PlanningProblem& p = s.planningProblems.front();
  const std::vector<TimedPose> standing{{0.0, {p.initial.position, p.initial.orientation}, 0.0}};
  const auto r = CollisionChecker().check({4.5, 1.8}, standing, objects);
  EXPECT_FALSE(r.collision);
  EXPECT_LT(r.minDistance, 50.0);
}

}  // namespace
}  // namespace arbiter::geometry

namespace arbiter::geometry {
namespace {

// The 2-D box test the simulator's collision count and the parking free-space check share.
TEST(geometry_OrientedBox, OverlapsAsTheSeparatingAxesSay) {
  const OrientedBox car{{0.0, 0.0}, 0.0, 4.8, 1.9};
  EXPECT_TRUE(car.overlaps(car));
  EXPECT_TRUE(car.overlaps({{4.0, 0.0}, 0.0, 4.8, 1.9}));      // bumpers 0.8 m into each other
  EXPECT_FALSE(car.overlaps({{4.9, 0.0}, 0.0, 4.8, 1.9}));     // 0.1 m apart
  EXPECT_TRUE(car.overlaps({{4.8, 0.0}, 0.0, 4.8, 1.9}));      // touching
  EXPECT_FALSE(car.overlaps({{0.0, 2.0}, 0.0, 4.8, 1.9}));     // side by side, 0.1 m gap
  // Rotated 45 degrees above the car: its lowest corner dips 5 cm into the car's side, or stays
  // 5 cm above it.
  const double reach = 0.5 * std::hypot(4.8, 1.9) * std::cos(std::atan2(1.9, 4.8) - 0.25 * std::numbers::pi);
  EXPECT_TRUE(car.overlaps({{0.0, 0.95 + reach - 0.05}, 0.25 * std::numbers::pi, 4.8, 1.9}));
  EXPECT_FALSE(car.overlaps({{0.0, 0.95 + reach + 0.05}, 0.25 * std::numbers::pi, 4.8, 1.9}));
  // Symmetric.
  const OrientedBox turned{{2.0, 2.2}, 0.7, 4.8, 1.9};
  EXPECT_EQ(car.overlaps(turned), turned.overlaps(car));
}

// The simulator's minimum distance (CommonRoad scores): outline to outline, 0 when they overlap.
TEST(geometry_OrientedBox, DistanceIsTheGapBetweenOutlines) {
  const OrientedBox car{{0.0, 0.0}, 0.0, 4.8, 1.9};
  EXPECT_DOUBLE_EQ(car.distance({{4.0, 0.0}, 0.0, 4.8, 1.9}), 0.0);
  EXPECT_NEAR(car.distance({{5.8, 0.0}, 0.0, 4.8, 1.9}), 1.0, 1e-12);   // bumper to bumper
  EXPECT_NEAR(car.distance({{0.0, 3.4}, 0.0, 4.8, 1.9}), 1.5, 1e-12);   // side by side
  // Diagonal: corner (2.4, 0.95) to corner (5.4, 4.95): 3 by 4 m.
  EXPECT_NEAR(car.distance({{7.8, 5.9}, 0.0, 4.8, 1.9}), 5.0, 1e-12);
  // A corner of a turned box facing the car's side: only corner-to-edge distances see it.
  const double reach = 0.5 * std::hypot(4.8, 1.9) * std::cos(std::atan2(1.9, 4.8) - 0.25 * std::numbers::pi);
  EXPECT_NEAR(car.distance({{0.0, 0.95 + reach + 0.3}, 0.25 * std::numbers::pi, 4.8, 1.9}), 0.3, 1e-9);
  const OrientedBox turned{{6.0, 3.2}, 0.7, 4.8, 1.9};
  EXPECT_NEAR(car.distance(turned), turned.distance(car), 1e-12);
}

}  // namespace
}  // namespace arbiter::geometry
