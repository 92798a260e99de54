// A corridor built as the geometry module builds it plans like the planners' own input.

#include <gtest/gtest.h>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/geometry_adapter.hpp"
#include "arbiter/planners/scenarios.hpp"
#include "arbiter/planners/trajectory_check.hpp"

namespace arbiter::planners {
namespace {

geometry::Polyline toPolyline(const std::vector<Eigen::Vector2d>& points) {
  std::vector<geometry::Point2> out;
  for (const auto& p : points) out.push_back({p.x(), p.y()});
  return geometry::Polyline(std::move(out));
}

TEST(planners_GeometryAdapter, GeometryCorridorAndLeaderPlanAndPassTheChecker) {
  const auto scenario = makeRoadScenario(curvedTwoLaneWithLeader());
  const auto& own = scenario.problem;
  geometry::Corridor corridor;
  corridor.left = toPolyline(own.leftBound);
  corridor.right = toPolyline(own.rightBound);
  corridor.reference = toPolyline(own.reference);
  corridor.speedLimits = own.speedObjective;
  geometry::PredictedObject leader;
  leader.id = 42;
  leader.length = own.leaders.front().length;
  leader.width = own.leaders.front().width;
  for (const auto& p : own.leaders.front().poses) {
    leader.prediction.push_back({100.0 + p.time, {{p.position.x(), p.position.y()}, p.heading}, p.speed});
  }
  EgoState ego = own.ego;
  ego.time = 100.0;
  CorridorProblem problem = toCorridorProblem(corridor, ego);
  problem.leaders.push_back(toObjectPrediction(leader, ego.time));
  ASSERT_EQ(problem.leaders.front().poses.front().time, 0.0);
  EXPECT_EQ(problem.leaders.front().id, "42");

  CorridorPlanner planner;
  const PlanResult result = planner.plan(problem);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_DOUBLE_EQ(result.trajectory->points.front().time, 100.0);
  EXPECT_TRUE(checkTrajectory(problem, planner.vehicle(), planner.options(), *result.trajectory).ok());
  // Same problem as the planners' own scenario, so the same solution.
  CorridorPlanner reference;
  const PlanResult expected = reference.plan(own);
  ASSERT_TRUE(expected.ok());
  EXPECT_NEAR(result.cost, expected.cost, 1e-6 * std::max(1.0, expected.cost));
}

}  // namespace
}  // namespace arbiter::planners
