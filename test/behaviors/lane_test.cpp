// FollowEgoLane and the lane changes on a real map: the six-lane US-101 of the CommonRoad
// scenario USA_US101-3_3_T-1 (lanelets 31 .. 23 from left to right, 175 m, then 21 m each).

#include <gtest/gtest.h>

#include <algorithm>

#include "arbiter/behaviors/emergency.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/behaviors/verifier.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

using test::add;
using test::situation;
using test::vehicleOn;

constexpr const char* kUs101 = "commonroad/USA_US101-3_3_T-1.xml";
constexpr LaneletRef kMiddle{35, false};
constexpr LaneletRef kLeft{33, false};
constexpr LaneletRef kRight{37, false};
constexpr LaneletRef kMiddleEnd{26, false};
constexpr LaneletRef kLeftEnd{27, false};

std::shared_ptr<const Parameters> defaults() { return std::make_shared<const Parameters>(); }

TEST(FollowEgoLane, InvocableOnTheRouteAndItsTrajectoryVerifies) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
  EXPECT_TRUE(follow.invocation(env, Time{0.0}));
  const Command c = follow.command(env, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  EXPECT_EQ(c.kind, CommandKind::Corridor);
  EXPECT_FALSE(c.travel.laneChange);
  EXPECT_EQ(c.travel.laneChangesNeeded, 0);
  const auto verdict = drivingVerifier()(env, c, Time{0.0});
  EXPECT_TRUE(verdict.accepted) << verdict.reason.view();
}

// A lane change that ended half-way (its behavior failed for a tick, then was no longer
// invocable) leaves the ego straddling two lanes; the ego lane's own corridor does not hold it.
// FollowEgoLane drives back into its lane instead of leaving SafeStop to stand there for good.
class StraddlingTwoLanes : public ::testing::TestWithParam<double> {};

TEST_P(StraddlingTwoLanes, FollowEgoLaneDrivesBackIntoItsLane) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  const double speed = GetParam();
  auto env = situation(map, kMiddle, 20.0, speed, kMiddleEnd);
  for (const double lateral : {1.3, -1.3}) {  // over the left bound, then over the right one
    env.ego.pose = test::poseOn(*map, kMiddle, 20.0, lateral);
    env.prepare();
    ASSERT_EQ(env.egoLanelet, kMiddle);
    FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
    ASSERT_TRUE(follow.invocation(env, Time{0.0}));
    const Command c = follow.command(env, Time{0.0});
    ASSERT_TRUE(c.hasTrajectory()) << "lateral " << lateral << ": " << c.plan.message;
    EXPECT_EQ(c.note, "back into the lane");
    const auto verdict = drivingVerifier()(env, c, Time{0.0});
    EXPECT_TRUE(verdict.accepted) << verdict.reason.view();
    // Where the plan ends, the ego is back near its lane's centre line.
    const auto& end = c.trajectory.points.back();
    const auto onLane = map->map().directedAt(kMiddle).centre.project(Point2{end.position.x(), end.position.y()});
    EXPECT_LT(std::abs(onLane.lateral), 0.5) << "lateral " << lateral << " ends " << onLane.lateral << " m off";
  }
}

INSTANTIATE_TEST_SUITE_P(Speeds, StraddlingTwoLanes, ::testing::Values(0.0, 13.0));

TEST(FollowEgoLane, NotInvocableOffTheRoute) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  // At the end of the rightmost lane: no way to the goal from there.
  env.ego.pose = test::poseOn(*map, LaneletRef{22, false}, 5.0);
  env.prepare();
  FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
  EXPECT_FALSE(follow.invocation(env, Time{0.0}));
}

TEST(FollowEgoLane, FollowsASlowerLeader) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  add(env, vehicleOn(*map, 7, kMiddle, 60.0, 6.0));
  FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
  const Command c = follow.command(env, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  ASSERT_EQ(c.corridor->objects.size(), 1u);
  EXPECT_EQ(c.corridor->objects[0].id, 7);
  EXPECT_EQ(c.corridor->objects[0].role, ObjectRole::Leader);
  // ACC: it slows down behind the leader and never hits it.
  EXPECT_LT(c.trajectory.points.back().speed, 13.0 - 2.0);
  const auto verdict = drivingVerifier()(env, c, Time{0.0});
  EXPECT_TRUE(verdict.accepted) << verdict.reason.view();
}

TEST(FollowEgoLane, CorridorEndsWhereTheNeededLaneChangeIsLastPossible) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kLeftEnd);  // the route needs the left lane
  FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
  const Command c = follow.command(env, Time{0.0});
  ASSERT_TRUE(c.corridor);
  EXPECT_EQ(c.travel.laneChangesNeeded, 1);
  // The last chance is 26, the middle lane's last lanelet (its left neighbour is the goal 27);
  // beyond it the middle lane ends, and so does the corridor.
  EXPECT_EQ(c.corridor->corridor.lanelets.back(), kMiddleEnd);
  EXPECT_NEAR(c.travel.corridorLength, 175.3 - 20.0 + 21.55, 1.0);
}

TEST(ChangeLane, GapSafeIsInvocableAndWinsTheCostWhenTheRouteNeedsIt) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto stack = experimentStack();
  auto graph = stack.graph();
  auto env = situation(map, kMiddle, 20.0, 12.0, kLeftEnd);
  const auto d = graph->tick(env, Time{0.0});
  ASSERT_TRUE(d.decided()) << test::traceText(*graph);
  EXPECT_EQ(graph->node(d.leaf).name(), "ChangeLaneLeft") << test::traceText(*graph);
  EXPECT_EQ(d.command->turnSignal, TurnSignal::Left);
  EXPECT_TRUE(d.command->travel.laneChange);
}

TEST(ChangeLane, GapTooSmallIsNotInvocable) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 50.0, 12.0, kLeftEnd);
  add(env, vehicleOn(*map, 3, kLeft, 45.0, 12.0));  // beside the ego on the target lane
  ChangeLane left("ChangeLaneLeft", geometry::Side::Left, RoadMode::Urban, ChangeLane::Kind::Plain, defaults(), nullptr);
  EXPECT_FALSE(left.invocation(env, Time{0.0}));
  const auto gaps = gapsOn(env, laneAround(env, kLeft));
  EXPECT_FALSE(judgeGap(gaps, GapAcceptance{}, 12.0).safe);
}

TEST(ChangeLane, FastFollowerMakesTheGapUnsafe) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 80.0, 12.0, kLeftEnd);
  add(env, vehicleOn(*map, 4, kLeft, 55.0, 22.0));  // 25 m behind, 10 m/s faster: TTC ~ 2 s
  ChangeLane left("ChangeLaneLeft", geometry::Side::Left, RoadMode::Urban, ChangeLane::Kind::Plain, defaults(), nullptr);
  EXPECT_FALSE(left.invocation(env, Time{0.0}));
  const auto verdict = judgeGap(gapsOn(env, laneAround(env, kLeft)), GapAcceptance{}, 12.0);
  EXPECT_NE(verdict.why.find("TTC behind"), std::string::npos) << verdict.why;
}

TEST(ChangeLane, CommitsUntilTheWholeEgoIsInTheTargetLane) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  ChangeLane left("ChangeLaneLeft", geometry::Side::Left, RoadMode::Urban, ChangeLane::Kind::Plain, defaults(), nullptr);
  auto env = situation(map, kMiddle, 20.0, 12.0, kLeftEnd);
  ASSERT_TRUE(left.invocation(env, Time{0.0}));
  left.gainControl(env, Time{0.0});
  EXPECT_TRUE(left.commitment(env, Time{0.0}));
  // Half way across: still committed.
  const double width = 3.7;
  env.ego.pose = test::poseOn(*map, kMiddle, 40.0, 0.5 * width);
  env.time = 2.0;
  env.prepare();
  EXPECT_TRUE(left.commitment(env, Time{2.0}));
  EXPECT_EQ(left.phase(), ChangeLane::Phase::Changing);
  // Wholly in the target lane: done.
  env.ego.pose = test::poseOn(*map, kLeft, 60.0);
  env.time = 4.0;
  env.prepare();
  EXPECT_FALSE(left.commitment(env, Time{4.0}));
}

// Seen in closed loop on the embedded town (arbiter drive --graph experiment, tick 113): the
// moment the ego's centre crossed the line, the change planned in the target lane's own corridor,
// which the ego's footprint still overhung by 1.27 m, so it failed; ChangeLaneRight (back) won
// the cost and the ego swayed between the lanes until SafeStop. Finishing keeps the change's
// corridor over both lanes until the footprint is inside the target lane.
TEST(ChangeLane, JustAcrossTheLineItFinishesInACorridorThatHoldsTheEgo) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  ChangeLane left("ChangeLaneLeft", geometry::Side::Left, RoadMode::Urban, ChangeLane::Kind::Plain, defaults(), nullptr);
  auto env = situation(map, kMiddle, 20.0, 12.0, kLeftEnd);
  ASSERT_TRUE(left.invocation(env, Time{0.0}));
  left.gainControl(env, Time{0.0});
  const double width = 3.7;
  env.ego.pose = test::poseOn(*map, kMiddle, 40.0, 0.5 * width + 0.1);  // centre just across
  env.time = 2.0;
  env.prepare();
  ASSERT_TRUE(left.commitment(env, Time{2.0}));
  const Command c = left.command(env, Time{2.0});
  EXPECT_TRUE(c.hasTrajectory()) << c.note;
  EXPECT_NE(c.note.find("finishing"), std::string::npos) << c.note;
  // Body inside the target lane, 0.7 m off its centre: the planner's covering circles (radius
  // about 1.3 m) still overhang its bound, so FollowEgoLane could not plan from here (tick 124
  // of the same drive: ChangeLaneRight took the ego back); the change holds.
  env.ego.pose = test::poseOn(*map, kLeft, 45.0, -0.7);
  env.time = 2.5;
  env.prepare();
  ASSERT_TRUE(footprintInLane(env, {kLeft}));
  EXPECT_TRUE(left.commitment(env, Time{2.5}));
  EXPECT_TRUE(left.command(env, Time{2.5}).hasTrajectory());
}

TEST(ChangeLane, AbortsWhenTheGapClosesAndCommitsUntilBackInTheStartLane) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  ChangeLane left("ChangeLaneLeft", geometry::Side::Left, RoadMode::Urban, ChangeLane::Kind::Plain, defaults(), nullptr);
  auto env = situation(map, kMiddle, 40.0, 12.0, kLeftEnd);
  ASSERT_TRUE(left.invocation(env, Time{0.0}));
  left.gainControl(env, Time{0.0});
  // A car cuts into the target gap right beside the ego while the ego straddles the line with
  // its centre still in its start lane: the gap closed.
  env.ego.pose = test::poseOn(*map, kMiddle, 45.0, 1.2);
  env.time = 0.5;
  add(env, vehicleOn(*map, 9, kLeft, 47.0, 12.0, 0.5));
  EXPECT_TRUE(left.commitment(env, Time{0.5}));
  EXPECT_EQ(left.phase(), ChangeLane::Phase::Aborting);
  const Command c = left.command(env, Time{0.5});
  EXPECT_NE(c.note.find("aborting"), std::string::npos) << c.note;
  ASSERT_TRUE(c.corridor);
  EXPECT_EQ(c.corridor->corridor.lanelets.front(), kMiddle);  // back along the start lane
  // Back in the start lane: the abort is complete.
  env.ego.pose = test::poseOn(*map, kMiddle, 50.0);
  env.time = 1.0;
  env.prepare();
  EXPECT_FALSE(left.commitment(env, Time{1.0}));
}

TEST(SafeStopBehavior, StopsInTheLaneWithinTheDecelerationBound) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 20.0, 13.0, kMiddleEnd);
  SafeStop stop("SafeStop", defaults(), nullptr);
  EXPECT_TRUE(stop.invocation(env, Time{0.0}));
  EXPECT_FALSE(stop.commitment(env, Time{0.0}));
  const Command c = stop.command(env, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory());
  for (const auto& p : c.trajectory.points) EXPECT_GE(p.acceleration, -4.0 - 1e-9);
  EXPECT_NEAR(c.trajectory.points.back().speed, 0.0, 1e-6);
  // It stays in its lane: the lateral offset from the centre line stays small.
  const auto& centre = map->map().directedAt(kMiddle).centre;
  for (const auto& p : c.trajectory.points) {
    const auto proj = centre.project({p.position.x(), p.position.y()});
    if (proj.s < centre.length() - 1.0) {
      EXPECT_LT(std::abs(proj.lateral), 0.3);
    }
  }
}

}  // namespace
}  // namespace arbiter::behaviors
