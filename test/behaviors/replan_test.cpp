// Event-triggered replanning (Parameters::replanPeriod, docs/behaviors.md): a corridor behavior
// keeps its previous trajectory while it is still valid and plans anew when it is not. On the
// six-lane US-101 of the CommonRoad scenario USA_US101-3_3_T-1 (lanelet 35, 175 m, middle lane).

#include <gtest/gtest.h>

#include <memory>

#include "arbiter/behaviors/driving_behaviors.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

using test::add;
using test::situation;
using test::vehicleOn;

constexpr const char* kUs101 = "commonroad/USA_US101-3_3_T-1.xml";
constexpr LaneletRef kMiddle{35, false};
constexpr LaneletRef kMiddleEnd{26, false};

std::shared_ptr<const Parameters> replanningEvery(double period) {
  auto p = std::make_shared<Parameters>();
  p->replanPeriod = period;
  return p;
}

/// The snapshot `dt` seconds later with the ego exactly where the trajectory put it, the
/// trajectory as the one being executed.
Environment alongThePlan(const Environment& before, const planners::Trajectory& plan, double dt) {
  Environment env = before;
  const auto k = static_cast<std::size_t>(dt / 0.1 + 0.5);
  const auto& q = plan.points.at(k);
  env.time = q.time;
  env.ego.pose = Pose2{{q.position.x(), q.position.y()}, q.heading};
  env.ego.speed = q.speed;
  env.ego.acceleration = q.acceleration;
  env.ego.curvature = q.curvature;
  env.driving = plan;
  env.prepare();
  return env;
}

/// Three cars ahead at the ego's speed: the planner's leaders (Parameters::maxLeaders = 3).
void addThreeLeaders(Environment& env, const DrivingMap& map) {
  add(env, vehicleOn(map, 1, kMiddle, 45.0, 13.0));
  add(env, vehicleOn(map, 2, kMiddle, 60.0, 13.0));
  add(env, vehicleOn(map, 3, kMiddle, 75.0, 13.0));
}

TEST(Replanning, KeepsAValidPlanWithinThePeriod) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, replanningEvery(1.0), nullptr);
  const Command first = follow.command(env, Time{0.0});
  ASSERT_TRUE(first.hasTrajectory()) << first.plan.message;
  EXPECT_FALSE(first.plan.reused);

  const auto later = alongThePlan(env, first.trajectory, 0.3);
  const Command second = follow.command(later, Time{later.time});
  ASSERT_TRUE(second.hasTrajectory()) << second.plan.message;
  EXPECT_TRUE(second.plan.reused);
  // The rest of the same plan, from now on.
  EXPECT_NEAR(second.trajectory.points.front().time, later.time, 1e-9);
  EXPECT_DOUBLE_EQ(second.trajectory.points.back().time, first.trajectory.points.back().time);
}

TEST(Replanning, PlansAnewOnceThePeriodIsOver) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, replanningEvery(1.0), nullptr);
  const Command first = follow.command(env, Time{0.0});
  ASSERT_TRUE(first.hasTrajectory()) << first.plan.message;
  const auto later = alongThePlan(env, first.trajectory, 1.0);
  const Command second = follow.command(later, Time{later.time});
  ASSERT_TRUE(second.hasTrajectory()) << second.plan.message;
  EXPECT_FALSE(second.plan.reused);
  EXPECT_GT(second.trajectory.points.back().time, first.trajectory.points.back().time + 0.5);
}

TEST(Replanning, NeverWithAZeroPeriod) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, replanningEvery(0.0), nullptr);
  const Command first = follow.command(env, Time{0.0});
  ASSERT_TRUE(first.hasTrajectory()) << first.plan.message;
  const Command second = follow.command(alongThePlan(env, first.trajectory, 0.1), Time{0.1});
  EXPECT_FALSE(second.plan.reused);
}

TEST(Replanning, PlansAnewWhenTheEgoLeftThePlan) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, replanningEvery(1.0), nullptr);
  const Command first = follow.command(env, Time{0.0});
  ASSERT_TRUE(first.hasTrajectory()) << first.plan.message;
  auto later = alongThePlan(env, first.trajectory, 0.3);
  later.ego.speed -= 1.0;  // braked harder than planned
  later.prepare();
  EXPECT_FALSE(follow.command(later, Time{later.time}).plan.reused);
}

TEST(Replanning, PlansAnewWhenAPredictionNowRunsIntoThePlan) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  addThreeLeaders(env, *map);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, replanningEvery(1.0), nullptr);
  const Command first = follow.command(env, Time{0.0});
  ASSERT_TRUE(first.hasTrajectory()) << first.plan.message;

  // Control: the same three leaders later, nothing else: the plan is kept.
  const auto later = alongThePlan(env, first.trajectory, 0.3);
  FollowLane control("FollowEgoLane", RoadMode::Urban, replanningEvery(1.0), nullptr);
  ASSERT_TRUE(control.command(env, Time{0.0}).hasTrajectory());
  EXPECT_TRUE(control.command(later, Time{later.time}).plan.reused);

  // A car standing in the lane where the plan ends, beyond the three leaders: the fourth object
  // ahead, not one of the planner's leaders, so the command's inputs are the same, but the plan
  // now runs into it and must not be handed out again.
  auto blocked = later;
  const auto& pts = first.trajectory.points;
  const double planEnd = 20.0 + (pts.back().position - pts.front().position).norm();
  ASSERT_GT(planEnd - 1.0, 75.0 + 5.0) << "the standing car must lie beyond the third leader";
  add(blocked, vehicleOn(*map, 4, kMiddle, planEnd - 1.0, 0.0));
  const Command second = follow.command(blocked, Time{blocked.time});
  EXPECT_FALSE(second.plan.reused);
}

}  // namespace
}  // namespace arbiter::behaviors
