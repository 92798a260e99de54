// The emergency scenarios of docs/emergency.md as tests on constructed situations of the US-101
// map (lanelets 31 .. 23 from left to right), ticked through the full graph.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "arbiter/behaviors/damage.hpp"
#include "arbiter/behaviors/emergency.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

using test::situation;
using test::vehicleOn;

constexpr const char* kUs101 = "commonroad/USA_US101-3_3_T-1.xml";
constexpr LaneletRef kLeftmost{31, false};
constexpr LaneletRef kSecond{33, false};
constexpr LaneletRef kMiddle{35, false};
constexpr LaneletRef kRightOfMiddle{37, false};
constexpr double k50 = 50.0 / 3.6;

/// A pedestrian at arc length s of `lane`, `lateral` metres left of its centre, walking to the
/// right across the lanes at `speed`, predicted for 5 s.
Object pedestrianCrossing(const DrivingMap& map, Id id, LaneletRef lane, double s, double lateral, double speed,
                          double t = 0.0) {
  Object o;
  o.id = id;
  o.type = ObjectType::Pedestrian;
  o.length = o.width = 0.6;
  o.pose = test::poseOn(map, lane, s, lateral);
  const double right = o.pose.yaw - std::numbers::pi / 2.0;
  o.pose.yaw = right;
  o.speed = speed;
  for (int k = 0; k <= 50; ++k) {
    const double dt = 0.1 * k;
    o.prediction.push_back({t + dt, {o.pose.position + Point2{std::cos(right), std::sin(right)} * (speed * dt), right}, speed});
    const double sigma = 0.1 + 0.1 * dt;
    o.covariance.push_back({sigma * sigma, 0.0, sigma * sigma});
  }
  return o;
}

/// Ticks the full graph once and returns the name of the decided behavior.
std::string decide(DrivingGraph& graph, const Environment& env, Command* command = nullptr) {
  const auto d = graph.tick(env, Time{env.time});
  EXPECT_TRUE(d.decided()) << test::traceText(graph);
  if (!d.decided()) return "";
  if (command) *command = *d.command;
  return graph.node(d.leaf).name();
}

bool hits(const Environment& env, const Command& c, Id object) {
  const auto hit = firstCollision(env, timedPoses(c.trajectory, 5.0));
  return hit && hit->object == object;
}

Environment evadePedestrian(std::shared_ptr<const DrivingMap> map, bool follower) {
  // 50 km/h on the leftmost lane; a pedestrian steps out from the left 25 m ahead; the lane to the
  // right is free; a car follows 18 m behind (an emergency stop would be hit from behind).
  auto env = situation(map, kLeftmost, 30.0, k50, LaneletRef{29, false});
  env.objects.push_back(pedestrianCrossing(*map, 7, kLeftmost, 55.0, 2.5, 1.5));
  if (follower) env.objects.push_back(vehicleOn(*map, 8, kLeftmost, 12.0, k50));
  env.prepare();
  return env;
}

TEST(EmergencyScenario, EvadePedestrian) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = evadePedestrian(map, true);
  const auto threat = emergencyThreat(env, Parameters{});
  ASSERT_TRUE(threat.needed) << threat.why;
  EXPECT_EQ(threat.object, 7);
  auto stack = automatedDrivingStack();
  auto graph = stack.graph();
  Command c;
  EXPECT_EQ(decide(*graph, env, &c), "EvadeObject") << test::traceText(*graph);
  ASSERT_TRUE(c.damage);
  EXPECT_FALSE(hits(env, c, 7));
  EXPECT_EQ(c.turnSignal, TurnSignal::Right);
  // The trace shows both options' costs; EvadeObject's is the lower.
  const auto& trace = graph->trace();
  const auto stop = graph->indexOf("EmergencyStop"), evade = graph->indexOf("EvadeObject");
  ASSERT_TRUE(trace.nodes[stop].hasCost && trace.nodes[evade].hasCost) << test::traceText(*graph);
  EXPECT_LT(trace.nodes[evade].cost, trace.nodes[stop].cost);
  EXPECT_NEAR(trace.nodes[evade].cost, c.damage->total, 1e-12);
  // The stop ends short of the pedestrian, but the follower runs into it.
  const auto& stopDamage = stack.memory->damage.at("EmergencyStop").estimate;
  ASSERT_EQ(stopDamage.terms.size(), 1u);
  EXPECT_EQ(stopDamage.terms.front().object, 8);
  EXPECT_GT(stopDamage.total, 100.0 * c.damage->total);
}

TEST(EmergencyScenario, EvadeBlocked) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  // The same, with an oncoming truck in the lane to the right.
  auto env = evadePedestrian(map, false);
  Object truck = vehicleOn(*map, 9, kSecond, 80.0, 0.0, 0.0, ObjectType::Truck);
  truck.length = 10.0;
  truck.width = 2.5;
  truck.pose.yaw += std::numbers::pi;
  truck.speed = 15.0;
  truck.prediction.clear();
  for (int k = 0; k <= 50; ++k) {
    const double dt = 0.1 * k;
    truck.prediction.push_back({dt, {truck.pose.position + Point2{std::cos(truck.pose.yaw), std::sin(truck.pose.yaw)} * (15.0 * dt), truck.pose.yaw}, 15.0});
  }
  truck.covariance.clear();
  env.objects.push_back(truck);
  env.prepare();
  auto stack = automatedDrivingStack();
  auto graph = stack.graph();
  Command c;
  EXPECT_EQ(decide(*graph, env, &c), "EmergencyStop") << test::traceText(*graph);
  // Nothing is hit, or the pedestrian at the lowest delta-v any option reaches.
  EXPECT_FALSE(hits(env, c, 9));
  if (hits(env, c, 7)) {
    const auto& record = stack.memory->damage.at("EvadeObject");
    for (const auto& term : record.estimate.terms) {
      if (term.object == 7) {
        EXPECT_LE(c.damage->terms.front().deltaVOther, term.deltaVOther);
      }
    }
  }
}

TEST(EmergencyScenario, UnavoidableTakesTheLowerExpectedDamageByHand) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  // A stalled car 10 m ahead in the middle lane; cars alongside on both neighbouring lanes.
  auto env = situation(map, kMiddle, 40.0, k50, LaneletRef{26, false});
  Object stalled = vehicleOn(*map, 20, kMiddle, 54.65, 0.0);
  stalled.covariance.assign(stalled.prediction.size(), Covariance2{});  // exactly known
  env.objects.push_back(stalled);
  env.objects.push_back(vehicleOn(*map, 21, kSecond, 40.0, k50));
  env.objects.push_back(vehicleOn(*map, 22, kRightOfMiddle, 40.0, k50));
  for (auto& o : env.objects) o.covariance.assign(o.prediction.size(), Covariance2{});  // all exactly known
  env.prepare();
  ASSERT_TRUE(emergencyThreat(env, Parameters{}).needed);
  auto stack = automatedDrivingStack();
  auto graph = stack.graph();
  Command c;
  const auto chosen = decide(*graph, env, &c);
  ASSERT_TRUE(chosen == "EmergencyStop" || chosen == "EvadeObject") << test::traceText(*graph);
  const auto& trace = graph->trace();
  const double stopCost = trace.nodes[graph->indexOf("EmergencyStop")].cost;
  const double evadeCost = trace.nodes[graph->indexOf("EvadeObject")].cost;
  EXPECT_EQ(chosen, stopCost <= evadeCost ? "EmergencyStop" : "EvadeObject");
  EXPECT_GT(std::min(stopCost, evadeCost), 0.0);  // both collide

  // By hand, the emergency stop's damage: the stalled car's position is exact, so P = 1 from the
  // first overlapping sample on, and the harm is largest there (the ego slows afterwards).
  const auto& stop = stack.memory->damage.at("EmergencyStop").estimate;
  ASSERT_EQ(stop.terms.size(), 1u);
  const auto& term = stop.terms.front();
  EXPECT_EQ(term.object, 20);
  EXPECT_NEAR(term.probability, 1.0, 1e-12);
  const auto stopTrajectory = planners::emergencyStop(env.plannerEgo(), egoLanePath(env), env.vehicle.limits);
  const auto contact = std::find_if(stopTrajectory.points.begin(), stopTrajectory.points.end(), [&](const auto& q) {
    return std::abs(q.time - term.time) < 1e-9;
  });
  ASSERT_NE(contact, stopTrajectory.points.end());
  const double v = contact->speed;                       // closing speed: the car stands
  const double mEgo = 1500.0;                            // Vehicle::mass
  const double mCar = -1333.5 + 526.9 * std::pow(4.5 * 1.8, 0.8);
  const double dvEgo = v * mCar / (mEgo + mCar), dvCar = v * mEgo / (mEgo + mCar);
  const double harmEgo = 1.0 / (1.0 + std::exp(-(-4.457 + 0.177 * dvEgo)));           // front
  const double harmCar = 1.0 / (1.0 + std::exp(-(-4.457 + 0.177 * dvCar - 0.431)));   // rear
  EXPECT_NEAR(term.deltaVEgo, dvEgo, 1e-9);
  EXPECT_NEAR(term.deltaVOther, dvCar, 1e-9);
  EXPECT_NEAR(term.harmEgo, harmEgo, 1e-12);
  EXPECT_NEAR(term.harmOther, harmCar, 1e-12);
  EXPECT_NEAR(stop.total, harmEgo + harmCar, 1e-9);
  EXPECT_NEAR(stopCost, stop.total, 1e-12);
}

TEST(EmergencyScenario, CutIn) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  // A car cuts in 8 m ahead (bumper to bumper) at 15 km/h less, from the lane to the left.
  auto env = situation(map, kMiddle, 40.0, k50, LaneletRef{26, false});
  Object car = vehicleOn(*map, 30, kMiddle, 40.0 + 2.4 + 8.0 + 2.25, k50 - 15.0 / 3.6);
  car.pose = test::poseOn(*map, kMiddle, 40.0 + 12.65, 1.5);
  for (std::size_t k = 0; k < car.prediction.size(); ++k) {
    const double dt = car.prediction[k].t;
    const double lateral = std::max(0.0, 1.5 * (1.0 - dt));  // into the lane centre within 1 s
    car.prediction[k].pose = test::poseOn(*map, kMiddle, 40.0 + 12.65 + car.speed * dt, lateral);
  }
  env.objects.push_back(car);
  env.prepare();
  auto stack = automatedDrivingStack();
  auto graph = stack.graph();
  Command c;
  const auto chosen = decide(*graph, env, &c);
  EXPECT_NE(chosen, "SafeStop") << test::traceText(*graph);
  EXPECT_FALSE(hits(env, c, 30)) << chosen;
}

TEST(EmergencyScenario, FalseAlarmLeavesControlAtOnce) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 40.0, k50, LaneletRef{26, false});
  Object ghost = vehicleOn(*map, 40, kMiddle, 52.0, 0.0);  // a phantom standing 12 m ahead
  env.objects.push_back(ghost);
  env.prepare();
  auto stack = automatedDrivingStack();
  auto graph = stack.graph();
  Command c;
  const auto first = decide(*graph, env, &c);
  EXPECT_TRUE(first == "EmergencyStop" || first == "EvadeObject") << test::traceText(*graph);
  // One tick later the ghost is gone; the ego braked for 0.1 s.
  Environment next = situation(map, kMiddle, 40.0 + k50 * 0.1, k50 - 0.4, LaneletRef{26, false}, 0.1);
  next.ego.acceleration = -4.0;
  next.driving = c.trajectory;
  next.prepare();
  Command second;
  const auto name = decide(*graph, next, &second);
  EXPECT_NE(name, "EmergencyStop") << test::traceText(*graph);
  EXPECT_NE(name, "EvadeObject") << test::traceText(*graph);
  EXPECT_FALSE(graph->inControl(graph->indexOf("AvoidCollisionInLastResort")));
  // It releases the brake: the acceleration rises from the first sample on.
  ASSERT_TRUE(second.hasTrajectory());
  EXPECT_GT(second.trajectory.points[10].acceleration, second.trajectory.points.front().acceleration);
}

TEST(Emergency, NotInvokedWhenANominalStopSuffices) {
  ARBITER_REQUIRE_MAP(map, kUs101);
  auto env = situation(map, kMiddle, 40.0, k50, LaneletRef{26, false});
  env.objects.push_back(vehicleOn(*map, 50, kMiddle, 40.0 + 45.0, 0.0));  // 45 m ahead: room to brake
  env.prepare();
  const auto threat = emergencyThreat(env, Parameters{});
  EXPECT_FALSE(threat.needed) << threat.why;
}

}  // namespace
}  // namespace arbiter::behaviors
