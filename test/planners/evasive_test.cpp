// EvadeObject candidates: collision status and minimum distance from geometry's checks.

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "arbiter/planners/evasive.hpp"
#include "arbiter/planners/scenarios.hpp"

namespace arbiter::planners {
namespace {

ObjectPrediction standing(const std::string& id, Eigen::Vector2d at) {
  ObjectPrediction o;
  o.id = id;
  o.poses = {{0.0, at, 0.0, 0.0}, {6.0, at, 0.0, 0.0}};
  return o;
}

const EvasiveCandidate& find(const std::vector<EvasiveCandidate>& all, double offset, double duration,
                             double decel) {
  for (const auto& c : all) {
    if (c.lateralOffset == offset && c.duration == duration && c.deceleration == decel) return c;
  }
  throw std::runtime_error("no such candidate");
}

TEST(planners_EvadeObject, SwervesAroundAStandingObstacleIntoTheFreeLane) {
  RoadScenarioOptions o;
  o.egoSpeed = 15.0;
  const auto road = makeRoadScenario(o);
  const Eigen::Vector2d ego = road.problem.ego.position;
  const std::vector<ObjectPrediction> objects{standing("obstacle", ego + Eigen::Vector2d(30.0, 0.0))};
  const auto all = evasiveCandidates(road.problem.ego, road.problem.reference, objects, {});
  ASSERT_EQ(all.size(), 6u * 3u * 2u);

  // A full lane to the left, quickly: passes; 1.5 m is not enough for two 1.9 m wide boxes.
  const auto& left = find(all, 3.5, 1.5, 0.0);
  EXPECT_TRUE(left.collisionFree);
  EXPECT_GT(left.minDistance, 1.0);
  EXPECT_EQ(left.closestObject, "obstacle");
  EXPECT_FALSE(left.collisionTime.has_value());
  const auto& shallow = find(all, 1.5, 1.5, 0.0);
  EXPECT_FALSE(shallow.collisionFree);
  EXPECT_EQ(shallow.minDistance, 0.0);
  ASSERT_TRUE(shallow.collisionTime.has_value());
  EXPECT_EQ(shallow.collisionObject, "obstacle");
  // Reaches the obstacle (about 25 m, 1.7 s) before a slow 3.5 s move of 2.5 m is far enough.
  EXPECT_FALSE(find(all, 2.5, 3.5, 0.0).collisionFree);

  for (const auto& c : all) {
    ASSERT_EQ(c.trajectory.points.size(), 51u);
    // Ends at the requested offset with the lane's heading (after the move is complete).
    const auto& last = c.trajectory.points.back();
    if (c.deceleration == 0.0) {
      EXPECT_NEAR(last.position.y() - ego.y(), c.lateralOffset, 1e-6);
      EXPECT_NEAR(last.heading, 0.0, 1e-6);
    }
    if (c.collisionFree) {
      EXPECT_GT(c.minDistance, 0.0);
    }
  }
  const auto best = bestEvasiveCandidate(all);
  ASSERT_TRUE(best.has_value());
  EXPECT_TRUE(all[*best].collisionFree);
  EXPECT_TRUE(all[*best].withinLimits);
  EXPECT_GE(std::abs(all[*best].lateralOffset), 2.5);
}

TEST(planners_EvadeObject, TrafficInTheLeftLaneBlocksTheLeftCandidates) {
  RoadScenarioOptions o;
  o.egoSpeed = 15.0;
  const auto road = makeRoadScenario(o);
  const Eigen::Vector2d ego = road.problem.ego.position;
  ObjectPrediction overtaking;
  overtaking.id = "overtaking";
  for (int k = 0; k <= 60; ++k) {
    const double t = 0.1 * k;
    overtaking.poses.push_back({t, ego + Eigen::Vector2d(-3.0 + 16.0 * t, 3.5), 0.0, 16.0});
  }
  const std::vector<ObjectPrediction> objects{standing("obstacle", ego + Eigen::Vector2d(30.0, 0.0)),
                                              overtaking};
  const auto all = evasiveCandidates(road.problem.ego, road.problem.reference, objects, {});
  for (const auto& c : all) {
    // Without braking the ego stays beside the overtaking car (braking lets it pass first).
    if (c.lateralOffset >= 2.5 && c.deceleration == 0.0) {
      EXPECT_FALSE(c.collisionFree) << c.lateralOffset << " " << c.duration;
    }
  }
  const auto best = bestEvasiveCandidate(all);
  ASSERT_TRUE(best.has_value());
  EXPECT_LT(all[*best].lateralOffset, 0.0);  // to the right
}

TEST(planners_EvadeObject, NoEscapeMeansNoBestCandidate) {
  RoadScenarioOptions o;
  o.egoSpeed = 20.0;
  const auto road = makeRoadScenario(o);
  const Eigen::Vector2d ego = road.problem.ego.position;
  std::vector<ObjectPrediction> wall;
  for (int i = -3; i <= 3; ++i) {
    wall.push_back(standing("wall" + std::to_string(i), ego + Eigen::Vector2d(12.0, 1.8 * i)));
  }
  const auto all = evasiveCandidates(road.problem.ego, road.problem.reference, wall, {});
  for (const auto& c : all) EXPECT_FALSE(c.collisionFree);
  EXPECT_FALSE(bestEvasiveCandidate(all).has_value());
}

}  // namespace
}  // namespace arbiter::planners
