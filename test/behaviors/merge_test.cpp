// MergeIntoLane = sequence(ApproachGap, IndicateIntention, MergeIntoGap) in dense traffic on the
// US-101 map (the route needs the left lane; the gap beside the ego is closed, one ahead is open).

#include <gtest/gtest.h>

#include "arbiter/behaviors/situation.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

using test::add;
using test::situation;
using test::vehicleOn;

constexpr const char* kUs101 = "commonroad/USA_US101-3_3_T-1.xml";
constexpr LaneletRef kMiddle{35, false};
constexpr LaneletRef kLeft{33, false};
constexpr LaneletRef kLeftEnd{27, false};

/// The ego at s on the middle lane at 12 m/s; on the left lane cars at 30, 44 and 56 m (no gap
/// beside the ego) and at 86 m (25.5 m bumper to bumper between 56 and 86), all at 12 m/s, at
/// time t (the cars have moved 12 t).
Environment denseLeftLane(std::shared_ptr<const DrivingMap> map, double egoS, double t = 0.0) {
  auto env = situation(map, kMiddle, egoS, 12.0, kLeftEnd, t);
  const double shift = 12.0 * t;
  for (const auto& [id, s] : {std::pair{1, 30.0}, {2, 44.0}, {3, 56.0}, {4, 86.0}}) {
    env.objects.push_back(vehicleOn(*map, id, kLeft, s + shift, 12.0, t));
  }
  env.prepare();
  return env;
}

TEST(MergeIntoLane, ApproachesAGapWhenTheDirectChangeIsNotSafe) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto stack = automatedDrivingStack();
  auto graph = stack.graph();
  const auto env = denseLeftLane(map, 45.0);
  const auto d = graph->tick(env, Time{0.0});
  ASSERT_TRUE(d.decided()) << test::traceText(*graph);
  const auto trace = test::traceText(*graph);
  EXPECT_EQ(graph->node(d.leaf).name(), "ApproachGapLeft") << trace;
  const auto left = graph->indexOf("ChangeLaneLeft");
  EXPECT_EQ(graph->trace().nodes[left].invocation, arbitration::Truth::False) << trace;
  // Its command follows the ego lane at the speed that closes on the gap ahead.
  ASSERT_TRUE(d.command->corridor);
  ASSERT_TRUE(d.command->corridor->speedCap);
  EXPECT_GT(*d.command->corridor->speedCap, 12.0);
  EXPECT_EQ(d.command->turnSignal, TurnSignal::Off);
}

TEST(MergeIntoLane, TheStepsFollowEachOther) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto params = std::make_shared<const Parameters>();
  auto gap = std::make_shared<MergeGap>();
  ApproachGap approach("ApproachGapLeft", geometry::Side::Left, gap, params, nullptr);
  IndicateIntention indicate("IndicateIntentionLeft", geometry::Side::Left, gap, params, nullptr);
  ChangeLane merge("MergeIntoGapLeft", geometry::Side::Left, RoadMode::Urban, ChangeLane::Kind::MergeIntoGap, params, nullptr);

  // Behind the gap (its middle at 71 m + 12 m/s * t): approach it, not yet aligned.
  auto env = denseLeftLane(map, 45.0);
  ASSERT_TRUE(approach.invocation(env, Time{0.0}));
  approach.gainControl(env, Time{0.0});
  EXPECT_TRUE(approach.commitment(env, Time{0.0}));
  EXPECT_FALSE(indicate.invocation(env, Time{0.0}));
  (void)approach.command(env, Time{0.0});
  EXPECT_EQ(gap->front, 4);
  EXPECT_EQ(gap->rear, 3);
  const double target = 45.0 + gap->middle;  // the merge point at t = 0, moving at 12 m/s
  EXPECT_GT(target, 56.0 + 2.25 + 2.4);
  EXPECT_LT(target, 86.0 - 2.25 - 2.4);

  // Level with the merge point: ApproachGap's commitment ends, IndicateIntention may start.
  env = denseLeftLane(map, target + 12.0, 1.0);
  EXPECT_FALSE(approach.commitment(env, Time{1.0}));
  ASSERT_TRUE(indicate.invocation(env, Time{1.0}));
  approach.loseControl(env, Time{1.0});
  indicate.gainControl(env, Time{1.0});
  const Command signal = indicate.command(env, Time{1.0});
  EXPECT_EQ(signal.turnSignal, TurnSignal::Left);
  EXPECT_TRUE(indicate.commitment(env, Time{1.0}));
  // After indicateTime it is done; the gap beside the ego is safe now, so MergeIntoGap may start.
  const double later = 1.0 + params->merge.indicateTime + 0.1;
  env = denseLeftLane(map, target + 12.0 * later, later);
  EXPECT_FALSE(indicate.commitment(env, Time{later}));
  EXPECT_TRUE(merge.invocation(env, Time{later})) << judgeGap(gapsOn(env, laneAround(env, kLeft)), GapAcceptance{}, 12.0).why;
}

TEST(MergeIntoLane, NoUsableGapNoApproach) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 45.0, 12.0, kLeftEnd);
  for (int i = 0; i < 12; ++i) env.objects.push_back(vehicleOn(*map, 10 + i, kLeft, 5.0 + 11.0 * i, 12.0));
  env.prepare();
  ApproachGap approach("ApproachGapLeft", geometry::Side::Left, std::make_shared<MergeGap>(),
                       std::make_shared<const Parameters>(), nullptr);
  EXPECT_FALSE(approach.invocation(env, Time{0.0}));
}

}  // namespace
}  // namespace arbiter::behaviors
