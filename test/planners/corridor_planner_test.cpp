// Corridor optimizer: the scenarios of issue 7, each result checked by the independent
// checker (trajectory_check.hpp), plus Ipopt's derivative checker on the exact derivatives.

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

#include <unistd.h>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/scenarios.hpp"
#include "arbiter/planners/trajectory_check.hpp"

namespace arbiter::planners {
namespace {

std::string describe(const CheckReport& report) {
  std::string out;
  for (std::size_t i = 0; i < report.violations.size() && i < 10; ++i) {
    out += report.violations[i] + "\n";
  }
  return out;
}

// Plans and checks: every returned trajectory must pass the independent checker.
PlanResult planAndCheck(CorridorPlanner& planner, const CorridorProblem& problem) {
  PlanResult result = planner.plan(problem);
  if (result.ok()) {
    EXPECT_TRUE(result.trajectory.has_value());
    const CheckReport report =
        checkTrajectory(problem, planner.vehicle(), planner.options(), *result.trajectory);
    EXPECT_TRUE(report.ok()) << describe(report);
    EXPECT_EQ(result.trajectory->points.size(),
              static_cast<std::size_t>(planner.options().steps + 1));
  } else {
    EXPECT_FALSE(result.trajectory.has_value());
  }
  return result;
}

TEST(planners_CorridorPlanner, StraightRoadDrivesAtTheSpeedLimit) {
  RoadScenarioOptions o;
  o.leadIn = 400.0;  // the corridor's end is a stop: keep it far beyond the horizon
  o.egoSpeed = 10.0;
  o.speedLimit = 50.0 / 3.6;
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  const auto& pts = result.trajectory->points;
  EXPECT_NEAR(pts.back().speed, o.speedLimit, 0.3);
  for (const auto& p : pts) {
    EXPECT_LE(p.speed, o.speedLimit + 0.3);  // small finite-horizon overshoot (about 2 %)
    EXPECT_NEAR(p.position.y(), 0.0, 0.05);  // stays on the reference line
  }
}

TEST(planners_CorridorPlanner, StraightRoadAtTheSpeedLimitKeepsIt) {
  RoadScenarioOptions o;
  o.leadIn = 400.0;
  o.egoSpeed = o.speedLimit;
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  for (const auto& p : result.trajectory->points) {
    EXPECT_NEAR(p.speed, o.speedLimit, 0.05);
    EXPECT_NEAR(p.acceleration, 0.0, 0.05);
  }
}

TEST(planners_CorridorPlanner, CurveLimitsTheSpeedByLateralAcceleration) {
  RoadScenarioOptions o;
  o.radius = 40.0;
  o.leadIn = 30.0;
  o.speedLimit = 80.0 / 3.6;
  o.egoSpeed = 13.0;
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  const VehicleParameters& veh = planner.vehicle();
  const auto& pts = result.trajectory->points;
  double inCurveMax = 0.0;
  for (std::size_t k = 1; k + 1 < pts.size(); ++k) {
    // Lateral acceleration from the curvature of the circle through three consecutive
    // positions (independent of the trajectory's own curvature field).
    const Eigen::Vector2d a = pts[k].position - pts[k - 1].position;
    const Eigen::Vector2d b = pts[k + 1].position - pts[k].position;
    const Eigen::Vector2d c = pts[k + 1].position - pts[k - 1].position;
    const double kappa = 2.0 * (a.x() * b.y() - a.y() * b.x()) / (a.norm() * b.norm() * c.norm());
    EXPECT_LE(pts[k].speed * pts[k].speed * std::abs(kappa), veh.maxLateralAcceleration + 0.15);
    if (pts[k].position.x() > o.leadIn + 5.0) {
      inCurveMax = std::max(inCurveMax, pts[k].speed);
    }
  }
  EXPECT_GT(inCurveMax, 0.0) << "the horizon should reach the curve";
  EXPECT_LT(inCurveMax, 0.6 * o.speedLimit);  // well below the limit of 22 m/s
}

// Receding horizon: the ego follows each plan for `stride` steps, then replans (warm-started).
void runClosedLoop(CorridorPlanner& planner, CorridorProblem& problem, int ticks, int stride) {
  for (int tick = 0; tick < ticks; ++tick) {
    const PlanResult result = planAndCheck(planner, problem);
    ASSERT_TRUE(result.ok()) << "tick " << tick << ": " << result.message;
    const auto& next = result.trajectory->points[static_cast<std::size_t>(stride)];
    advanceScenario(problem, EgoState{next.position, next.heading, next.speed, next.acceleration,
                                      next.curvature, next.time});
  }
}

TEST(planners_CorridorPlanner, FollowsASlowerLeaderAtTheTimeGap) {
  RoadScenarioOptions o;
  o.leadIn = 600.0;
  o.egoSpeed = 50.0 / 3.6;
  o.leader = true;
  o.leaderGap = 50.0;
  o.leaderSpeed = 30.0 / 3.6;
  auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  runClosedLoop(planner, scenario.problem, 100, 2);  // 20 s
  const PlannerOptions& opt = planner.options();
  const auto& leader = scenario.problem.leaders.front();
  // Leader's centre now, from its constant-speed prediction.
  const double leaderX = leader.poses.front().position.x() -
                         leader.poses.front().time * o.leaderSpeed;
  const double gap = leaderX - 0.5 * leader.length - (scenario.problem.ego.position.x() +
                                                        0.5 * planner.vehicle().length);
  EXPECT_NEAR(scenario.problem.ego.speed, o.leaderSpeed, 0.3);
  EXPECT_NEAR(gap, opt.standstillDistance + opt.timeGap * o.leaderSpeed, 1.5);
}

TEST(planners_CorridorPlanner, StopsAtAStopObject) {
  RoadScenarioOptions o;
  o.egoSpeed = 10.0;
  o.stopAt = 30.0;
  auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  runClosedLoop(planner, scenario.problem, 50, 2);  // 10 s
  const EgoState& ego = scenario.problem.ego;
  EXPECT_LT(ego.speed, 0.05);
  const double stopX = scenario.problem.stops.front().position.x();
  const double front = ego.position.x() + 0.5 * planner.vehicle().length;
  EXPECT_LE(front, stopX - planner.options().stopMargin + 0.02);
  EXPECT_GT(front, stopX - planner.options().stopMargin - 1.0);  // and does stop near it
}

// A vehicle creeping at 1 cm/s under a held brake (-4 m/s^2) comes to rest within a step; with
// that start the model (no stop in it) could only reverse, and every plan from the standstill
// failed ("dynamics of v, step 0"): the ego stood at a red light after it turned green.
TEST(planners_CorridorPlanner, AStartBrakingToRestIsPlannedFromRest) {
  RoadScenarioOptions o;
  o.leadIn = 400.0;
  o.egoSpeed = 0.01;
  o.speedLimit = 50.0 / 3.6;
  auto scenario = makeRoadScenario(o);
  scenario.problem.ego.acceleration = -4.0;
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_GT(result.trajectory->points.back().speed, 1.0);  // it drives off
  for (const auto& p : result.trajectory->points) EXPECT_GE(p.speed, 0.0);
}

TEST(planners_CorridorPlanner, StopBeyondTheHorizonStaysReachable) {
  RoadScenarioOptions o;
  o.egoSpeed = 50.0 / 3.6;
  o.stopAt = 90.0;  // not reachable within 5 s at a comfortable deceleration
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  const auto& last = result.trajectory->points.back();
  const double stopX = scenario.problem.stops.front().position.x();
  const double room = stopX - planner.options().stopMargin -
                      (last.position.x() + 0.5 * planner.vehicle().length);
  // Terminal condition: the ego can still stop with the stop deceleration.
  EXPECT_LE(last.speed * last.speed, 2.0 * planner.options().stopDeceleration * room + 1e-3);
}

TEST(planners_CorridorPlanner, TooNarrowCorridorIsReportedInfeasible) {
  RoadScenarioOptions o;
  o.corridorWidth = 1.7;  // the vehicle is 1.9 m wide
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  EXPECT_FALSE(result.ok());
  EXPECT_FALSE(result.trajectory.has_value());
  EXPECT_EQ(result.status, PlanStatus::kSolverFailed);
  EXPECT_NE(result.ipoptStatusName, "Solve_Succeeded");
  EXPECT_FALSE(result.ipoptStatusName.empty());
  EXPECT_FALSE(result.message.empty());
}

TEST(planners_CorridorPlanner, OffsetStartReturnsToTheReferenceLine) {
  RoadScenarioOptions o;
  o.egoOffset = 0.6;
  o.corridorAllLanes = true;
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  EXPECT_LT(std::abs(result.trajectory->points.back().position.y()), 0.2);
}

// In closed loop a tracking error of a few centimetres puts the start's covering circles on or
// beyond a bound the previous plan kept tight to (the inner edge of a turn); the lateral state of
// step 1 is fixed by the start up to millimetres of jerk, so every such replan was infeasible
// (seen on the embedded town's first right turn). The start is moved inside by up to
// maxStartProjection instead.
TEST(planners_CorridorPlanner, StartWithItsFootprintCirclesJustBeyondABoundIsMovedInside) {
  RoadScenarioOptions o;
  o.egoOffset = -0.51;  // the circles (radius 1.29 m) reach 5 cm beyond the right bound at -1.75 m
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner planner;
  const PlanResult result = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
  const auto& first = result.trajectory->points.front();
  const double moved = (first.position - scenario.problem.ego.position).norm();
  EXPECT_GT(moved, 0.04);
  EXPECT_LT(moved, 0.1);
  EXPECT_GT(first.position.y() - scenario.problem.ego.position.y(), 0.0);  // towards the inside
  // Without the projection the start is infeasible, as it was.
  PlannerOptions strict;
  strict.maxStartProjection = 0.0;
  CorridorPlanner old(VehicleParameters{}, strict);
  EXPECT_FALSE(old.plan(scenario.problem).ok());
}

TEST(planners_CorridorPlanner, MoreCoveringCirclesAdmitAStartFurtherOffCentre) {
  RoadScenarioOptions o;
  // 3 circles allow 0.46 m in a 3.5 m lane (0.56 m with the start moved inside by at most
  // 0.1 m), 5 circles 0.64 m.
  o.egoOffset = 0.62;
  const auto scenario = makeRoadScenario(o);
  CorridorPlanner three;
  EXPECT_FALSE(planAndCheck(three, scenario.problem).ok());
  VehicleParameters vehicle;
  vehicle.coveringCircles = 5;
  CorridorPlanner five(vehicle);
  const PlanResult result = planAndCheck(five, scenario.problem);
  ASSERT_TRUE(result.ok()) << result.message;
}

TEST(planners_CorridorPlanner, MalformedInputIsAFailureValue) {
  CorridorProblem problem;
  problem.reference = {{0, 0}, {1, 0}};
  CorridorPlanner planner;
  const PlanResult result = planner.plan(problem);
  EXPECT_EQ(result.status, PlanStatus::kInvalidInput);
  EXPECT_FALSE(result.trajectory.has_value());
  EXPECT_FALSE(result.message.empty());
}

TEST(planners_CorridorPlanner, WarmStartNeedsFewerIterationsAndAgrees) {
  auto scenario = makeRoadScenario(curvedTwoLaneWithLeader());
  CorridorPlanner planner;
  const PlanResult first = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(first.ok()) << first.message;
  EXPECT_FALSE(first.warmStarted);
  const auto& next = first.trajectory->points[1];
  EgoState ego{next.position, next.heading, next.speed, next.acceleration, next.curvature, next.time};
  advanceScenario(scenario.problem, ego);
  const PlanResult warm = planAndCheck(planner, scenario.problem);
  ASSERT_TRUE(warm.ok()) << warm.message;
  EXPECT_TRUE(warm.warmStarted);
  CorridorPlanner cold;
  const PlanResult coldResult = planAndCheck(cold, scenario.problem);
  ASSERT_TRUE(coldResult.ok()) << coldResult.message;
  EXPECT_LT(warm.iterations, coldResult.iterations);
  EXPECT_NEAR(warm.cost, coldResult.cost, 1e-3 * std::max(1.0, std::abs(coldResult.cost)));
  for (std::size_t k = 0; k < warm.trajectory->points.size(); ++k) {
    EXPECT_NEAR((warm.trajectory->points[k].position - coldResult.trajectory->points[k].position).norm(),
                0.0, 0.05);
  }
}

// Ipopt's derivative checker (first and second order) at the heuristic start of a problem
// where every term is active: curve, leader, lateral offset, lateral motion.
TEST(planners_CorridorPlanner, ExactDerivativesPassIpoptsDerivativeChecker) {
  RoadScenarioOptions o = curvedTwoLaneWithLeader();
  o.egoOffset = 0.4;
  o.corridorAllLanes = true;
  o.leadIn = 12.0;  // the arc starts right ahead, so curvature derivatives are non-zero
  const auto scenario = makeRoadScenario(o);
  const auto file = std::filesystem::temp_directory_path() /
                    ("planners_derivative_check_" + std::to_string(::getpid()) + ".txt");
  PlannerOptions options;
  options.steps = 10;  // the checker is slow (minutes at 50 steps); 10 steps cover every term
  options.maxIterations = 0;  // only check at the start point
  options.ipoptStringOptions = {{"derivative_test", "second-order"}};
  options.ipoptOutputFile = file.string();
  options.ipoptNumericOptions = {{"derivative_test_tol", 1e-4},
                                 {"derivative_test_perturbation", 1e-7}};
  CorridorPlanner planner({}, options);
  (void)planner.plan(scenario.problem);
  std::ifstream in(file);
  ASSERT_TRUE(in.good()) << "no Ipopt output in " << file;
  std::stringstream text;
  text << in.rdbuf();
  const std::string log = text.str();
  std::filesystem::remove(file);
  EXPECT_NE(log.find("Starting derivative checker for second derivatives"), std::string::npos);
  EXPECT_NE(log.find("No errors detected by derivative checker."), std::string::npos) << log.substr(0, 4000);
  EXPECT_EQ(log.find("Derivative checker detected"), std::string::npos);
}

}  // namespace
}  // namespace arbiter::planners

namespace arbiter::planners {
namespace {

// Random scenarios (fixed seed): every result is either a failure value without a trajectory
// or a trajectory that passes the independent checker; and most of them are feasible (the
// failures are leaders or stops too close to brake for).
TEST(planners_CorridorPlanner, RandomScenariosGiveCheckedTrajectoriesOrFailureValues) {
  std::mt19937 rng(7);
  const auto uniform = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  int feasible = 0;
  constexpr int kScenarios = 40;
  CorridorPlanner planner;  // shared: also exercises warm starts across unrelated problems
  for (int i = 0; i < kScenarios; ++i) {
    RoadScenarioOptions o;
    o.radius = uniform(0.0, 1.0) < 0.25 ? 0.0 : uniform(40.0, 300.0);
    o.leadIn = uniform(12.0, 60.0);
    o.speedLimit = uniform(8.0, 25.0);
    o.egoSpeed = uniform(0.0, 20.0);
    // Within +-0.4 m the covering circles of a 1.9 m vehicle start inside a 3.5 m lane (at
    // 0.5 m they stick out, and the planner reports the start infeasible; see docs).
    o.egoOffset = uniform(-0.4, 0.4);
    o.corridorAllLanes = uniform(0.0, 1.0) < 0.3;
    o.leader = uniform(0.0, 1.0) < 0.5;
    o.leaderGap = uniform(15.0, 60.0);
    o.leaderSpeed = uniform(0.0, 15.0);
    o.stopAt = uniform(0.0, 1.0) < 0.3 ? uniform(10.0, 80.0) : -1.0;
    auto scenario = makeRoadScenario(o);
    scenario.problem.ego.time = 0.1 * i;
    const PlanResult result = planAndCheck(planner, scenario.problem);
    if (result.ok()) {
      ++feasible;
    } else {
      EXPECT_NE(result.status, PlanStatus::kSuccess);
      EXPECT_FALSE(result.message.empty()) << "scenario " << i;
      EXPECT_FALSE(result.ipoptStatusName.empty()) << "scenario " << i;
    }
  }
  EXPECT_GE(feasible, kScenarios * 3 / 4);
}

}  // namespace
}  // namespace arbiter::planners
