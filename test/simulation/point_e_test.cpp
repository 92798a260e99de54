// PAPER.md's point E on the embedded town, through the real behaviors and their travel cost:
// FollowEgoLane's corridor ends 74 m ahead (one lane change still needed), ChangeLaneRight's is
// 243 m long and runs through the right turn (none needed): v_hat 25.0 and 33.4 km/h, J -15.0
// and -28.4, so the cost arbitrator changes right.

#include <gtest/gtest.h>

#include <cmath>

#include "arbiter/behaviors/costs.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/simulation/town.hpp"

namespace arbiter::simulation {
namespace {

namespace beh = arbiter::behaviors;

double round1(double v) { return std::round(v * 10.0) / 10.0; }

TEST(PointE, ReproducesThePapersCosts) {
  const Town town = generateTown();
  const auto map = beh::DrivingMap::create(loadTown(town));
  const auto route = townRoute(map->routing(), town.info.experiment);
  ASSERT_TRUE(route);
  beh::Environment env;
  env.map = map;
  env.route = std::make_shared<const geometry::Route>(*route);
  env.ego.pose = town.info.pointE.pose;
  env.ego.speed = 4.67;  // m/s (16.8 km/h), rolling along the left lane at E
  env.prepare();
  ASSERT_EQ(env.egoLanelet->id, town.info.pointE.lanelet);

  auto stack = beh::experimentStack();
  auto graph = stack.graph();
  const auto decision = graph->tick(env, arbitration::Time{0.0});
  ASSERT_TRUE(decision.decided());
  const auto& trace = graph->trace();
  const auto follow = graph->indexOf("FollowEgoLane");
  const auto right = graph->indexOf("ChangeLaneRight");
  ASSERT_TRUE(trace.nodes[follow].hasCost);
  ASSERT_TRUE(trace.nodes[right].hasCost);

  // The commands' travel estimates: corridor lengths, v_hat and the lane changes still needed.
  auto* followBehavior = static_cast<beh::DrivingBehaviorBase*>(const_cast<arbitration::Node<beh::Environment, beh::Command>*>(&graph->node(follow)));
  auto* rightBehavior = static_cast<beh::DrivingBehaviorBase*>(const_cast<arbitration::Node<beh::Environment, beh::Command>*>(&graph->node(right)));
  const auto f = followBehavior->command(env, arbitration::Time{0.0}).travel;
  const auto r = rightBehavior->command(env, arbitration::Time{0.0}).travel;
  EXPECT_NEAR(f.corridorLength, 74.0, 0.05);
  EXPECT_NEAR(r.corridorLength, 243.0, 0.05);
  EXPECT_EQ(f.laneChangesNeeded, 1);
  EXPECT_EQ(r.laneChangesNeeded, 0);
  EXPECT_FALSE(f.laneChange);
  EXPECT_TRUE(r.laneChange);
  EXPECT_EQ(round1(beh::kmh(f.vHat)), 25.0) << beh::kmh(f.vHat);
  EXPECT_EQ(round1(beh::kmh(r.vHat)), 33.4) << beh::kmh(r.vHat);

  // The costs in the trace: J = -v_hat + n * 10 (+ 5 for the lane change).
  EXPECT_EQ(round1(trace.nodes[follow].cost), -15.0) << trace.nodes[follow].cost;
  EXPECT_EQ(round1(trace.nodes[right].cost), -28.4) << trace.nodes[right].cost;
  EXPECT_NEAR(trace.nodes[follow].cost, -beh::kmh(f.vHat) + 10.0, 1e-9);
  EXPECT_NEAR(trace.nodes[right].cost, -beh::kmh(r.vHat) + 5.0, 1e-9);
  // And the cost arbitrator changes right.
  EXPECT_EQ(graph->node(decision.leaf).name(), "ChangeLaneRight");
}

}  // namespace
}  // namespace arbiter::simulation
