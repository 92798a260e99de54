// The planners' fault-injection hook (planners/failure_hook.hpp), used by the closed-loop fault
// campaign: off by default, unchanged planning when it answers None, and the failure a real
// solver failure gives when it answers one.

#include <gtest/gtest.h>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/parking.hpp"
#include "arbiter/planners/scenarios.hpp"

namespace arbiter::planners {
namespace {

CorridorProblem straightRoad() {
  RoadScenarioOptions o;
  o.leadIn = 400.0;
  o.egoSpeed = 10.0;
  o.speedLimit = 50.0 / 3.6;
  return makeRoadScenario(o).problem;
}

ParkingProblem openSquare() {
  ParkingProblem p;
  p.start.position = {0.0, 0.0};
  p.goalX = 12.0;
  p.goalY = 0.0;
  p.valid = [](double, double, double) { return true; };
  p.minX = -20.0;
  p.maxX = 30.0;
  p.minY = -20.0;
  p.maxY = 20.0;
  return p;
}

TEST(planners_FailureHook, IsOffByDefault) {
  EXPECT_FALSE(PlannerOptions{}.failureHook);
  EXPECT_FALSE(ParkingProblem{}.failureHook);
}

TEST(planners_FailureHook, AHookThatInjectsNothingLeavesTheCorridorPlanUnchanged) {
  const CorridorProblem problem = straightRoad();
  CorridorPlanner plain;
  PlannerOptions options;
  int asked = 0;
  options.failureHook = [&asked] {
    ++asked;
    return InjectedFailure::None;
  };
  CorridorPlanner hooked(VehicleParameters{}, options);
  const PlanResult a = plain.plan(problem);
  const PlanResult b = hooked.plan(problem);
  EXPECT_EQ(asked, 1);
  ASSERT_TRUE(a.ok()) << a.message;
  ASSERT_TRUE(b.ok()) << b.message;
  ASSERT_EQ(a.trajectory->points.size(), b.trajectory->points.size());
  for (std::size_t i = 0; i < a.trajectory->points.size(); ++i) {
    EXPECT_EQ(a.trajectory->points[i].position.x(), b.trajectory->points[i].position.x());
    EXPECT_EQ(a.trajectory->points[i].speed, b.trajectory->points[i].speed);
  }
}

TEST(planners_FailureHook, InjectedSolverFailuresAndTimeOutsFailLikeIpopt) {
  const CorridorProblem problem = straightRoad();
  for (const InjectedFailure failure : {InjectedFailure::SolverFailed, InjectedFailure::TimedOut}) {
    PlannerOptions options;
    options.failureHook = [failure] { return failure; };
    CorridorPlanner planner(VehicleParameters{}, options);
    const PlanResult r = planner.plan(problem);
    EXPECT_EQ(r.status, PlanStatus::kSolverFailed);
    EXPECT_FALSE(r.trajectory.has_value());  // a failed solve never hands out a trajectory
    EXPECT_EQ(r.ipoptStatusName,
              failure == InjectedFailure::TimedOut ? "Maximum_CpuTime_Exceeded" : "Maximum_Iterations_Exceeded");
  }
}

TEST(planners_FailureHook, InjectedNoPathFailsTheParkingPlan) {
  ParkingProblem p = openSquare();
  ASSERT_TRUE(planParking(p).ok);
  p.failureHook = [] { return InjectedFailure::NoPath; };
  const ParkingResult r = planParking(p);
  EXPECT_FALSE(r.ok);
  EXPECT_TRUE(r.trajectory.points.empty());
  EXPECT_NE(r.message.find("no path"), std::string::npos);
  p.failureHook = [] { return InjectedFailure::None; };
  EXPECT_TRUE(planParking(p).ok);
}

}  // namespace
}  // namespace arbiter::planners
