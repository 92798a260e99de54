// Traffic rules in the behaviors on real maps: red lights (USA_Peach-4_8_T-1, its fixed-time
// lights), yielding at a T-junction (ZAM_Tjunction-1_23_T-1, a left turn yields to oncoming
// traffic), pedestrians at a crosswalk (the Lanelet2 example map), occlusion.

#include <gtest/gtest.h>

#include <algorithm>

#include "arbiter/behaviors/situation.hpp"
#include "arbiter/behaviors/verifier.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

using test::add;
using test::situation;
using test::vehicleOn;

std::shared_ptr<const Parameters> defaults() { return std::make_shared<const Parameters>(); }

bool stopsWithReason(const Command& c, const std::string& what) {
  return c.corridor && std::any_of(c.corridor->stops.begin(), c.corridor->stops.end(),
                                   [&](const VirtualStop& s) { return s.reason.find(what) != std::string::npos; });
}

/// Largest distance travelled along a trajectory.
double travelled(const Command& c) {
  double d = 0.0;
  for (std::size_t i = 1; i < c.trajectory.points.size(); ++i) {
    d += (c.trajectory.points[i].position - c.trajectory.points[i - 1].position).norm();
  }
  return d;
}

// --- Red lights (Peach: lanelet 43402 ends at the stop line of light 43918) -------------------

constexpr const char* kPeach = "commonroad/USA_Peach-4_8_T-1.xml";
constexpr LaneletRef kBeforeLight{43402, false};
constexpr Id kLight = 43918;

Environment approachingTheLight(std::shared_ptr<const DrivingMap> map, SignalColor color) {
  const auto& d = map->map().directedAt(kBeforeLight);
  EXPECT_FALSE(d.successors.empty());
  auto env = situation(map, kBeforeLight, 2.0, 6.0, d.successors.front());
  env.trafficLights.push_back({kLight, color});
  env.prepare();
  return env;
}

TEST(TrafficLights, TheRuleAheadCarriesTheLightsColour) {
  ARBITER_REQUIRE_MAP(map, kPeach);
  const auto env = approachingTheLight(map, SignalColor::Red);
  const auto it = std::find_if(env.rules.ahead.begin(), env.rules.ahead.end(),
                               [](const RuleAhead& r) { return r.kind == RuleAhead::Kind::TrafficLight; });
  ASSERT_NE(it, env.rules.ahead.end());
  EXPECT_EQ(it->element, kLight);
  EXPECT_EQ(it->color, SignalColor::Red);
  // 24.7 m lanelet, the ego at 2 m: the line is about 22.7 m ahead.
  EXPECT_NEAR(it->s, map->map().directedAt(kBeforeLight).centre.length() - 2.0, 0.5);
}

TEST(TrafficLights, RedStopsFollowEgoLaneBeforeTheLineAndTheVerifierAgrees) {
  ARBITER_REQUIRE_MAP(map, kPeach);
  auto env = approachingTheLight(map, SignalColor::Red);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
  const Command c = follow.command(env, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  EXPECT_TRUE(stopsWithReason(c, "red light 43918"));
  const double line = map->map().directedAt(kBeforeLight).centre.length() - 2.0;
  EXPECT_LT(travelled(c), line - 0.5 * env.vehicle.length() + 0.3);
  const auto verdict = drivingVerifier()(env, c, Time{0.0});
  EXPECT_TRUE(verdict.accepted) << verdict.reason.view();
}

TEST(TrafficLights, GreenGoesAndTheVerifierRejectsThatTrajectoryAtRed) {
  ARBITER_REQUIRE_MAP(map, kPeach);
  auto green = approachingTheLight(map, SignalColor::Green);
  FollowLane follow("FollowEgoLane", RoadMode::Urban, defaults(), nullptr);
  const Command c = follow.command(green, Time{0.0});
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  EXPECT_FALSE(stopsWithReason(c, "light"));
  const double line = map->map().directedAt(kBeforeLight).centre.length() - 2.0;
  ASSERT_GT(travelled(c), line);  // it drives across the line within its horizon
  EXPECT_TRUE(drivingVerifier()(green, c, Time{0.0}).accepted);
  // The same trajectory while the light shows red: rejected, with the light named.
  const auto red = approachingTheLight(map, SignalColor::Red);
  const auto verdict = drivingVerifier()(red, c, Time{0.0});
  EXPECT_FALSE(verdict.accepted);
  EXPECT_NE(std::string(verdict.reason.view()).find("red light 43918"), std::string::npos) << verdict.reason.view();
}

TEST(TrafficLights, WithoutAStateTheMapsProgramDecides) {
  ARBITER_REQUIRE_MAP(map, kPeach);
  const auto* light = map->rules().trafficLight(kLight);
  ASSERT_NE(light, nullptr);
  ASSERT_TRUE(light->program);
  Environment env;
  env.map = map;
  for (double t = 0.0; t < light->program->cycleLength(); t += 1.0) {
    env.time = t;
    EXPECT_EQ(env.signal(kLight), fromMap(light->program->colorAt(t))) << "t = " << t;
  }
}

// --- Yielding at the T-junction: 50195 -> 50209 (left turn) yields to 50201 -> 50213 ----------

constexpr const char* kTjunction = "commonroad/ZAM_Tjunction-1_23_T-1.xml";
constexpr LaneletRef kEgoApproach{50195, false};
constexpr LaneletRef kEgoTurn{50209, false};
constexpr LaneletRef kEgoExit{50203, false};
constexpr LaneletRef kOncoming{50201, false};

TEST(CrossIntersection, YieldsToOncomingTrafficWhenTurningLeft) {
  ARBITER_REQUIRE_MAP(map, kTjunction);
  auto env = situation(map, kEgoApproach, 120.0, 6.0, kEgoExit);
  ASSERT_TRUE(env.route && env.route->contains(kEgoTurn));
  CrossIntersection cross("CrossIntersection", defaults(), nullptr);
  ASSERT_TRUE(cross.invocation(env, Time{0.0}));
  // No traffic: it turns.
  const Command free = cross.command(env, Time{0.0});
  ASSERT_TRUE(free.hasTrajectory()) << free.plan.message;
  EXPECT_FALSE(stopsWithReason(free, "yield"));
  // Oncoming traffic 25 m before its entry at 12 m/s: the ego waits before the conflict zone.
  add(env, vehicleOn(*map, 2, kOncoming, map->map().directedAt(kOncoming).centre.length() - 25.0, 12.0));
  const Command yield = cross.command(env, Time{0.0});
  ASSERT_TRUE(yield.hasTrajectory()) << yield.plan.message;
  EXPECT_TRUE(stopsWithReason(yield, "yield to 2")) << yield.note;
  EXPECT_TRUE(std::any_of(yield.corridor->objects.begin(), yield.corridor->objects.end(),
                          [](const RelevantObject& o) { return o.id == 2 && o.role == ObjectRole::Yield; }));
  EXPECT_TRUE(drivingVerifier()(env, yield, Time{0.0}).accepted);
}

TEST(CrossIntersection, FarOrStandingTrafficIsNoReasonToWait) {
  ARBITER_REQUIRE_MAP(map, kTjunction);
  auto env = situation(map, kEgoApproach, 120.0, 6.0, kEgoExit);
  CrossIntersection cross("CrossIntersection", defaults(), nullptr);
  add(env, vehicleOn(*map, 3, kOncoming, 5.0, 10.0));  // ~67 m away: over 6.5 s
  add(env, vehicleOn(*map, 4, kOncoming, map->map().directedAt(kOncoming).centre.length() - 15.0, 0.0));  // standing
  const Command c = cross.command(env, Time{0.0});
  EXPECT_FALSE(stopsWithReason(c, "yield")) << c.note;
}

TEST(CrossIntersection, NotInvocableWhileALaneChangeIsStillNeeded) {
  ARBITER_REQUIRE_MAP(map, kTjunction);
  auto env = situation(map, kEgoApproach, 120.0, 6.0, kEgoExit);
  CrossIntersection cross("CrossIntersection", defaults(), nullptr);
  EXPECT_TRUE(cross.invocation(env, Time{0.0}));
  env.ego.pose = test::poseOn(*map, kEgoApproach, 10.0);  // far from the junction (130 m)
  env.prepare();
  EXPECT_FALSE(cross.invocation(env, Time{0.0}));
}

// --- A pedestrian at a crosswalk (Lanelet2 example: lanelet 45144 is crossed by crosswalk 45170) --

constexpr const char* kExample = "lanelet2/mapping_example.osm";
constexpr LaneletRef kCrossed{45144, false};

TEST(CrossIntersection, StopsForAPedestrianOnTheCrosswalk) {
  ARBITER_REQUIRE_MAP(map, kExample);
  const auto& crossed = map->map().directedAt(kCrossed);
  ASSERT_FALSE(crossed.predecessors.empty());
  // The ego 25 m before the crosswalk's lanelet, back along its predecessors.
  LaneletRef start = crossed.predecessors.front();
  double behind = map->map().directedAt(start).centre.length();
  while (behind < 25.0 && !map->map().directedAt(start).predecessors.empty()) {
    start = map->map().directedAt(start).predecessors.front();
    behind += map->map().directedAt(start).centre.length();
  }
  ASSERT_GE(behind, 25.0);
  ASSERT_FALSE(crossed.successors.empty());
  auto env = situation(map, start, behind - 25.0, 5.0, crossed.successors.front());
  ASSERT_TRUE(env.route && env.route->contains(kCrossed));
  const auto crosswalk = std::find_if(env.rules.ahead.begin(), env.rules.ahead.end(),
                                      [](const RuleAhead& r) { return r.kind == RuleAhead::Kind::Crosswalk; });
  ASSERT_NE(crosswalk, env.rules.ahead.end());
  CrossIntersection cross("CrossIntersection", defaults(), nullptr);
  ASSERT_TRUE(cross.invocation(env, Time{0.0}));
  EXPECT_FALSE(stopsWithReason(cross.command(env, Time{0.0}), "pedestrian"));
  // A pedestrian standing in the middle of the crosswalk, on the ego's path.
  Object walker;
  walker.id = 77;
  walker.type = ObjectType::Pedestrian;
  walker.length = walker.width = 0.6;
  walker.pose = test::poseOn(*map, kCrossed, 0.5 * crossed.centre.length());
  add(env, walker);
  const Command c = cross.command(env, Time{0.0});
  EXPECT_TRUE(stopsWithReason(c, "pedestrian 77")) << c.note;
  ASSERT_TRUE(c.hasTrajectory()) << c.plan.message;
  EXPECT_TRUE(drivingVerifier()(env, c, Time{0.0}).accepted);
}

TEST(CrossIntersection, CreepsWhenTheViewOfThePriorityLaneIsBlocked) {
  ARBITER_REQUIRE_MAP(map, kTjunction);
  auto env = situation(map, kEgoApproach, 125.0, 3.0, kEgoExit);
  CrossIntersection cross("CrossIntersection", defaults(), nullptr);
  const Command clear = cross.command(env, Time{0.0});
  EXPECT_FALSE(clear.corridor && clear.corridor->speedCap) << clear.note;
  // A parked truck between the ego and the oncoming approach blocks the sight line.
  const auto& oncoming = map->map().directedAt(kOncoming).centre;
  Object truck;
  truck.id = 50;
  truck.type = ObjectType::Static;
  truck.length = 12.0;
  truck.width = 2.5;
  const auto egoFront = env.ego.pose.position;
  const auto far = oncoming.pointAt(oncoming.length() - 30.0);
  truck.pose = {geometry::lerp(egoFront, far, 0.5), std::atan2(far.y - egoFront.y, far.x - egoFront.x) + 1.5708};
  add(env, truck);
  const Command c = cross.command(env, Time{0.0});
  ASSERT_TRUE(c.corridor);
  EXPECT_TRUE(c.corridor->speedCap.has_value()) << c.note;
  EXPECT_NE(c.note.find("view blocked"), std::string::npos) << c.note;
}

}  // namespace
}  // namespace arbiter::behaviors
