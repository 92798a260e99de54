// ParkNearGoal and LeaveGarage on the Lanelet2 example map's parking lots (OMPL Reeds-Shepp paths).

#include <gtest/gtest.h>

#include <cmath>

#include "arbiter/behaviors/situation.hpp"
#include "arbiter/behaviors/verifier.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

constexpr const char* kExample = "lanelet2/mapping_example.osm";
constexpr Id kLot = 45514;                 // 58 x 21 m, beside the road
constexpr LaneletRef kRoadByLot{45468, false};

std::shared_ptr<const Parameters> defaults() { return std::make_shared<const Parameters>(); }

/// The ego standing on the road beside the lot, the parking goal inside the lot.
Environment besideTheLot(std::shared_ptr<const DrivingMap> map, double speed = 0.0) {
  Environment env;
  env.map = map;
  const auto& centre = map->map().directedAt(kRoadByLot).centre;
  env.ego.pose = test::poseOn(*map, kRoadByLot, 0.5 * centre.length());
  env.ego.speed = speed;
  env.prepare();
  const auto goal = freeParkingPose(env, kLot);
  EXPECT_TRUE(goal.has_value());
  if (goal) env.parkingGoal = ParkingGoal{*goal, kLot};
  env.prepare();
  return env;
}

TEST(ParkNearGoal, InvocableWhenNearlyStoppedNearTheGoal) {
  ARBITER_REQUIRE_MAP(map, kExample);
  Parking park("ParkNearGoal", Parking::Kind::ParkNearGoal, defaults(), nullptr);
  auto env = besideTheLot(map);
  ASSERT_TRUE(env.parkingGoal);
  ASSERT_LT(geometry::distance(env.ego.pose.position, env.parkingGoal->pose.position), 40.0);
  EXPECT_TRUE(park.invocation(env, Time{0.0}));
  // Too fast (v >= v_max_parking): not yet.
  env.ego.speed = 2.0;
  EXPECT_FALSE(park.invocation(env, Time{0.0}));
  env.ego.speed = 0.0;
  // A moving object within r_min_freespace: the static-world planner may not start.
  Object walker = test::vehicleOn(*map, 5, kRoadByLot, 2.0, 1.2, 0.0, ObjectType::Pedestrian);
  walker.pose.position = env.ego.pose.position + Point2{3.0, 0.0};
  test::add(env, walker);
  EXPECT_FALSE(park.invocation(env, Time{0.0}));
  // No goal: nothing to park at.
  env.objects.clear();
  env.parkingGoal.reset();
  env.prepare();
  EXPECT_FALSE(park.invocation(env, Time{0.0}));
}

TEST(ParkNearGoal, PlansAFreeCurvatureContinuousPathThatTheVerifierAccepts) {
  ARBITER_REQUIRE_MAP(map, kExample);
  Parking park("ParkNearGoal", Parking::Kind::ParkNearGoal, defaults(), nullptr);
  auto env = besideTheLot(map);
  ASSERT_TRUE(env.parkingGoal);
  const Command c = park.command(env, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  EXPECT_EQ(c.kind, CommandKind::Trajectory);
  const auto& last = c.trajectory.points.back();
  EXPECT_LT(std::hypot(last.position.x() - env.parkingGoal->pose.position.x,
                       last.position.y() - env.parkingGoal->pose.position.y),
            0.5);
  EXPECT_NEAR(last.speed, 0.0, 1e-9);
  // Curvature within the turning radius and continuous at the trajectory's speed: its change per
  // sample stays within what the steering rate allows.
  const auto& v = env.vehicle;
  for (std::size_t i = 1; i < c.trajectory.points.size(); ++i) {
    const auto& a = c.trajectory.points[i - 1];
    const auto& b = c.trajectory.points[i];
    EXPECT_LE(std::abs(b.curvature), v.limits.maxCurvature + 0.01);
    const double steer = std::abs(std::atan(v.wheelbase * b.curvature) - std::atan(v.wheelbase * a.curvature));
    EXPECT_LE(steer / (b.time - a.time), v.maxSteeringRate * 1.05 + 1e-6) << "at sample " << i;
  }
  const auto verdict = drivingVerifier()(env, c, Time{0.0});
  EXPECT_TRUE(verdict.accepted) << verdict.reason.view();
}

TEST(ParkNearGoal, CommitsUntilTheParkingPoseIsReached) {
  ARBITER_REQUIRE_MAP(map, kExample);
  Parking park("ParkNearGoal", Parking::Kind::ParkNearGoal, defaults(), nullptr);
  auto env = besideTheLot(map);
  ASSERT_TRUE(env.parkingGoal);
  park.gainControl(env, Time{0.0});
  EXPECT_TRUE(park.commitment(env, Time{0.0}));
  env.ego.pose = env.parkingGoal->pose;
  env.prepare();
  EXPECT_FALSE(park.commitment(env, Time{1.0}));
  EXPECT_FALSE(park.invocation(env, Time{1.0}));  // parked: nothing left to do
}

TEST(LeaveGarage, FromTheLotOntoTheRoute) {
  ARBITER_REQUIRE_MAP(map, kExample);
  Parking leave("LeaveGarage", Parking::Kind::LeaveGarage, defaults(), nullptr);
  Environment env;
  env.map = map;
  env.prepare();
  const auto start = freeParkingPose(env, kLot);
  ASSERT_TRUE(start);
  env.ego.pose = *start;
  auto route = map->routing().route(kRoadByLot, map->map().directedAt(kRoadByLot).successors.front());
  ASSERT_TRUE(route);
  env.route = std::make_shared<const geometry::Route>(*route);
  env.prepare();
  ASSERT_TRUE(leave.invocation(env, Time{0.0}));
  const Command c = leave.command(env, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  const auto verdict = drivingVerifier()(env, c, Time{0.0});
  EXPECT_TRUE(verdict.accepted) << verdict.reason.view();
  // At the end it stands on the route's first lanelet, aligned with it.
  env.ego.pose = {{c.trajectory.points.back().position.x(), c.trajectory.points.back().position.y()},
                  c.trajectory.points.back().heading};
  env.prepare();
  leave.gainControl(env, Time{10.0});
  EXPECT_FALSE(leave.commitment(env, Time{10.0}));
}

}  // namespace
}  // namespace arbiter::behaviors
