// The highway behaviors of the full graph on the town's highway (issue #11): MergeOntoHighway
// from the on-ramp, FollowHighwayLane, the lane change onto the exit lane, ExitFromHighway.
// Each situation is one tick of a fresh full graph with the ego on the full route's path.

#include <gtest/gtest.h>

#include <string>

#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "arbiter/simulation/town.hpp"

namespace arbiter::simulation {
namespace {

namespace beh = arbiter::behaviors;
using arbitration::Outcome;
using arbitration::Truth;

bool hasRamp(const geometry::Lanelet& l, const char* value) {
  const auto it = l.attributes.find("ramp");
  return it != l.attributes.end() && it->second == value;
}

class Highway : public ::testing::Test {
 protected:
  void SetUp() override {
    town_ = generateTown();
    map_ = beh::DrivingMap::create(loadTown(town_));
    const auto route = townRoute(map_->routing(), town_.info.full);
    ASSERT_TRUE(route);
    route_ = std::make_shared<const geometry::Route>(*route);
  }

  /// The path's lanelets, in order, that satisfy `pick`.
  template <class Pick>
  std::vector<geometry::LaneletRef> pathLanelets(Pick pick) const {
    std::vector<geometry::LaneletRef> out;
    for (const auto& step : route_->path()) {
      if (pick(map_->map().directedAt(step.lanelet))) out.push_back(step.lanelet);
    }
    return out;
  }

  struct Tick {
    std::unique_ptr<beh::DrivingGraph> graph;
    std::string leaf;
    const arbitration::NodeRecord& node(const char* name) const { return graph->trace().nodes[graph->indexOf(name)]; }
  };

  Tick tickAt(geometry::LaneletRef lanelet, double s, double speed) {
    const auto& d = map_->map().directedAt(lanelet);
    beh::Environment env;
    env.map = map_;
    env.route = route_;
    env.ego.pose = {d.centre.pointAt(s), d.centre.headingAt(s)};
    env.ego.speed = speed;
    env.prepare();
    EXPECT_TRUE(env.egoLanelet && env.egoLanelet->id == lanelet.id) << "ego not located on " << lanelet.id;
    stacks_.push_back(beh::automatedDrivingStack());
    Tick t{stacks_.back().graph(), {}};
    const auto decision = t.graph->tick(env, arbitration::Time{0.0});
    EXPECT_TRUE(decision.decided());
    t.leaf = decision.decided() ? t.graph->node(decision.leaf).name() : "";
    return t;
  }

  Town town_;
  std::shared_ptr<const beh::DrivingMap> map_;
  std::shared_ptr<const geometry::Route> route_;
  std::vector<beh::DrivingStack> stacks_;
};

TEST_F(Highway, MergesFromTheOnRampWhereTheHighwayRunsBeside) {
  // The on-ramp lanelets with a highway lane on their left.
  const auto beside = pathLanelets([&](const geometry::DirectedLanelet& d) {
    return hasRamp(*d.lanelet, "on") && beh::changeTarget(map_->map(), d.ref, geometry::Side::Left).has_value();
  });
  ASSERT_FALSE(beside.empty());
  const auto t = tickAt(beside.front(), 10.0, 12.0);
  EXPECT_EQ(t.node("MergeOntoHighway").invocation, Truth::True);
  EXPECT_EQ(t.node("MergeOntoHighway").outcome, Outcome::Accepted) << t.node("MergeOntoHighway").reason;
  EXPECT_EQ(t.leaf, "MergeOntoHighway");
  // Town behaviors are not asked on the highway.
  EXPECT_NE(t.node("CrossIntersection").invocation, Truth::True);
}

TEST_F(Highway, FollowsItsLaneFromTheVeryStartOfALanelet) {
  // Regression: at the first metre of a lanelet the corridor starts at the lanelet's start and
  // the ego's rear circles lie behind it; they were judged "outside the corridor" and every
  // corridor behavior failed for the first ~2.4 m of each lanelet.
  const auto plain = pathLanelets([&](const geometry::DirectedLanelet& d) {
    return beh::isHighway(*d.lanelet) && d.lanelet->attributes.count("ramp") == 0;
  });
  ASSERT_GE(plain.size(), 3u);
  const auto t = tickAt(plain[1], 0.0, 20.0);
  EXPECT_EQ(t.node("FollowHighwayLane").outcome, Outcome::Accepted) << t.node("FollowHighwayLane").reason;
  EXPECT_TRUE(t.node("FollowHighwayLane").hasCost);
  EXPECT_EQ(t.leaf, "FollowHighwayLane");
  // Far from the exit ExitFromHighway is not invocable.
  EXPECT_EQ(t.node("ExitFromHighway").invocation, Truth::False);
}

TEST_F(Highway, ChangesOntoTheExitLaneThenExits) {
  // The lanelet where the path changes right onto the exit lane, and the one before it.
  std::optional<geometry::LaneletRef> beforeExit;
  std::optional<geometry::LaneletRef> exitLane;
  const auto& path = route_->path();
  for (std::size_t i = 1; i < path.size(); ++i) {
    if (path[i].via != geometry::Maneuver::Follow && hasRamp(*map_->map().directedAt(path[i].lanelet).lanelet, "off")) {
      beforeExit = path[i - 1].lanelet;
      exitLane = path[i].lanelet;
      break;
    }
  }
  ASSERT_TRUE(beforeExit && exitLane);
  {
    // Beside the exit lane: the lane change is needed first, so ExitFromHighway is not asked.
    const auto t = tickAt(*beforeExit, 0.0, 20.0);
    EXPECT_EQ(t.node("ExitFromHighway").invocation, Truth::False);
    EXPECT_EQ(t.leaf, "ChangeHighwayLaneRight");
  }
  {
    // On the exit lane: the route leaves the highway ahead without another lane change (the
    // lane changes it needs later, in town, do not matter), so ExitFromHighway takes over.
    const auto t = tickAt(*exitLane, 10.0, 15.0);
    EXPECT_EQ(t.node("ExitFromHighway").invocation, Truth::True);
    EXPECT_EQ(t.node("ExitFromHighway").outcome, Outcome::Accepted) << t.node("ExitFromHighway").reason;
    EXPECT_EQ(t.leaf, "ExitFromHighway");
  }
}

}  // namespace
}  // namespace arbiter::simulation
