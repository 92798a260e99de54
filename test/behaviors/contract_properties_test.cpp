// The behaviors' contracts against generated environments on the real maps (issue #11,
// "Contracts tested against real environments"): random ego poses on route lanelets, random
// speeds, random objects with predictions, degenerate ones included (standing, overlapping the
// ego, extreme sizes and speeds, all finite). RC_PARAMS (from ctest) fixes seed and case count.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "arbiter/arbitration/describe.hpp"
#include "arbiter/behaviors/damage.hpp"
#include "arbiter/behaviors/emergency.hpp"
#include "arbiter/planners/stop_profiles.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/behaviors/situation.hpp"
#include "support.hpp"

namespace arbiter::behaviors {
namespace {

const std::vector<std::string>& mapNames() {
  static const std::vector<std::string> names{
      "lanelet2/mapping_example.osm", "commonroad/USA_US101-3_3_T-1.xml", "commonroad/USA_Peach-4_8_T-1.xml",
      "commonroad/FRA_Anglet-1_1_T-1.xml", "commonroad/ZAM_Tjunction-1_23_T-1.xml"};
  return names;
}

/// The shared maps that are present (loaded once).
const std::vector<std::shared_ptr<const DrivingMap>>& maps() {
  static const auto loaded = [] {
    std::vector<std::shared_ptr<const DrivingMap>> out;
    for (const auto& name : mapNames()) {
      if (auto m = test::sharedMap(name)) out.push_back(m);
    }
    return out;
  }();
  return loaded;
}

std::vector<LaneletRef> drivable(const DrivingMap& map) {
  std::vector<LaneletRef> out;
  for (const auto& d : map.map().directedLanelets()) {
    if (d.lanelet->vehicleAccess && d.centre.length() > 1.0 && map.routing().routable(d.ref)) out.push_back(d.ref);
  }
  return out;
}

/// A random snapshot on one of the maps.
rc::Gen<Environment> genEnvironment() {
  return rc::gen::exec([] {
    const auto& all = maps();
    const auto map = all[*rc::gen::inRange<std::size_t>(0, all.size())];
    const auto lanes = drivable(*map);
    RC_PRE(!lanes.empty());
    Environment env;
    env.map = map;
    env.time = *rc::gen::inRange(0, 1000) * 0.1;
    // A route from a random lanelet to a random reachable one (or none at all).
    const LaneletRef start = lanes[*rc::gen::inRange<std::size_t>(0, lanes.size())];
    if (*rc::gen::inRange(0, 10) > 0) {
      const LaneletRef goal = lanes[*rc::gen::inRange<std::size_t>(0, lanes.size())];
      if (auto route = map->routing().route(start, goal)) env.route = std::make_shared<const geometry::Route>(*route);
    }
    // The ego on a route lanelet (the start, else one of the route's), with offset and heading noise.
    LaneletRef on = start;
    if (env.route && !env.route->lanelets().empty()) {
      const auto& rl = env.route->lanelets();
      on = rl[*rc::gen::inRange<std::size_t>(0, rl.size())].lanelet;
    }
    const auto& centre = map->map().directedAt(on).centre;
    const double s = centre.length() * *rc::gen::inRange(0, 1001) / 1000.0;
    env.ego.pose = test::poseOn(*map, on, s, *rc::gen::inRange(-150, 151) / 100.0);
    env.ego.pose.yaw += *rc::gen::inRange(-30, 31) / 100.0;
    const int speedKind = *rc::gen::inRange(0, 10);
    env.ego.speed = speedKind == 0 ? 0.0 : speedKind == 1 ? -*rc::gen::inRange(0, 30) / 10.0
                                         : speedKind == 2 ? *rc::gen::inRange(200, 600) / 10.0  // 20-60 m/s
                                                          : *rc::gen::inRange(0, 200) / 10.0;
    env.ego.acceleration = *rc::gen::inRange(-60, 31) / 10.0;
    env.ego.curvature = *rc::gen::inRange(-20, 21) / 100.0;
    // Objects around the ego, some degenerate.
    const int count = *rc::gen::inRange(0, 9);
    for (int i = 0; i < count; ++i) {
      Object o;
      o.id = 1000 + i;
      o.type = static_cast<ObjectType>(*rc::gen::inRange(0, 7));
      const int shape = *rc::gen::inRange(0, 6);
      o.length = shape == 0 ? 0.1 : shape == 1 ? 20.0 : *rc::gen::inRange(5, 130) / 10.0;
      o.width = shape == 0 ? 0.1 : shape == 1 ? 3.0 : *rc::gen::inRange(5, 30) / 10.0;
      const int where = *rc::gen::inRange(0, 4);
      if (where == 0) {
        o.pose = env.ego.pose;  // overlapping the ego
      } else {
        const LaneletRef lane = where == 1 ? on : lanes[*rc::gen::inRange<std::size_t>(0, lanes.size())];
        const auto& c = map->map().directedAt(lane).centre;
        o.pose = test::poseOn(*map, lane, c.length() * *rc::gen::inRange(0, 101) / 100.0);
        if (where == 3) o.pose.yaw += *rc::gen::inRange(-314, 315) / 100.0;
      }
      const int speed = *rc::gen::inRange(0, 6);
      o.speed = speed == 0 ? 0.0 : speed == 1 ? 60.0 : *rc::gen::inRange(0, 250) / 10.0;
      // Constant velocity along the heading, 0 to 50 steps (0: only the current state).
      const int steps = *rc::gen::element(0, 1, 10, 50);
      for (int k = 0; k <= steps; ++k) {
        const double dt = 0.1 * k;
        const Point2 p = o.pose.position + Point2{std::cos(o.pose.yaw), std::sin(o.pose.yaw)} * (o.speed * dt);
        o.prediction.push_back({env.time + dt, {p, o.pose.yaw}, o.speed});
        const double sigma = 0.1 + 0.5 * dt;
        o.covariance.push_back({sigma * sigma, 0.0, sigma * sigma});
      }
      env.objects.push_back(o);
    }
    // Signals of the map's lights (whatever ids the map has) and sometimes a parking goal.
    for (const auto& re : map->map().regulatoryElements()) {
      if (re.kind == geometry::RegulatoryElement::Kind::TrafficLight) {
        env.trafficLights.push_back({re.id, static_cast<SignalColor>(*rc::gen::inRange(0, 6))});
      }
    }
    if (*rc::gen::inRange(0, 3) == 0) {
      env.parkingGoal = ParkingGoal{{env.ego.pose.position + Point2{*rc::gen::inRange(-30, 31) * 1.0, *rc::gen::inRange(-30, 31) * 1.0},
                                     *rc::gen::inRange(-314, 315) / 100.0},
                                    std::nullopt};
    }
    env.prepare();
    return env;
  });
}

/// Every behavior of a graph, with its declared contracts.
std::vector<DrivingBehaviorBase*> behaviorsOf(DrivingNode& root) {
  std::vector<DrivingBehaviorBase*> out;
  for (auto* node : arbitration::describeWithNodes(root).nodes) {
    if (node->isBehavior()) out.push_back(static_cast<DrivingBehaviorBase*>(node));
  }
  return out;
}

bool finiteTrajectory(const Command& c) {
  for (const auto& p : c.trajectory.points) {
    if (!std::isfinite(p.time) || !p.position.allFinite() || !std::isfinite(p.speed) || !std::isfinite(p.acceleration) ||
        !std::isfinite(p.heading) || !std::isfinite(p.curvature)) {
      return false;
    }
  }
  return true;
}

class BehaviorContracts : public ::testing::Test {
 protected:
  void SetUp() override {
    if (maps().empty()) GTEST_SKIP() << "real data absent: " << test::sharedData("");
  }
};

RC_GTEST_FIXTURE_PROP(BehaviorContracts, SafeStopIsInvocableAndItsCommandIsComputedWithoutThrowing, ()) {
  const Environment env = *genEnvironment();
  SafeStop stop("SafeStop", std::make_shared<const Parameters>(), nullptr);
  RC_ASSERT(stop.contracts() == arbitration::Contracts::lastResort());
  bool invocable = false;
  Command command;
  try {
    invocable = stop.invocation(env, Time{env.time});
    command = stop.command(env, Time{env.time});
  } catch (const std::exception& e) {
    RC_FAIL(std::string("SafeStop threw: ") + e.what());
  }
  RC_ASSERT(invocable);
  RC_ASSERT(command.hasTrajectory());
  RC_ASSERT(finiteTrajectory(command));
  // It stops: with at most 4 m/s^2, ending at standstill.
  for (const auto& p : command.trajectory.points) RC_ASSERT(p.acceleration >= -4.0 - 1e-9);
  RC_ASSERT(std::abs(command.trajectory.points.back().speed) < 1e-6);
}

RC_GTEST_FIXTURE_PROP(BehaviorContracts, EveryBehaviorKeepsItsDeclaredContractsAndNeverThrows, ()) {
  const Environment env = *genEnvironment();
  for (const bool full : {true, false}) {
    auto root = full ? automatedDrivingGraph() : experimentGraph();
    for (auto* behavior : behaviorsOf(*root)) {
      const auto& declared = behavior->contracts();
      try {
        const bool inv = behavior->invocation(env, Time{env.time});
        if (declared.alwaysInvocable) RC_ASSERT(inv);
        // commitment is asked only while active: make it active first, as the kernel would.
        behavior->gainControl(env, Time{env.time});
        const bool com = behavior->commitment(env, Time{env.time});
        if (declared.neverCommits) RC_ASSERT(!com);
        const Command c = behavior->command(env, Time{env.time});
        RC_ASSERT(finiteTrajectory(c));
        behavior->loseControl(env, Time{env.time});
      } catch (const std::exception& e) {
        RC_FAIL(behavior->name() + " threw: " + e.what());
      }
    }
  }
}

RC_GTEST_FIXTURE_PROP(BehaviorContracts, EveryTickDecidesWithoutContractBreach, ()) {
  const Environment first = *genEnvironment();
  for (const bool full : {true, false}) {
    auto stack = full ? automatedDrivingStack() : experimentStack();
    auto graph = stack.graph();
    // Two ticks on the same snapshot, a tenth of a second apart: the second one sees what the
    // first one activated.
    for (int k = 0; k < 2; ++k) {
      const double t = first.time + 0.1 * k;
      const auto decision = graph->tick(first, Time{t});
      RC_ASSERT(decision.decided());
      RC_ASSERT(!graph->trace().anyContractViolation());
      RC_ASSERT(finiteTrajectory(*decision.command));
    }
  }
}

}  // namespace
}  // namespace arbiter::behaviors

// --- Expected damage (docs/emergency.md) as properties -------------------------------------------

namespace arbiter::behaviors {
namespace {

rc::Gen<Covariance2> genCovariance() {
  return rc::gen::exec([] {
    const double sx = *rc::gen::inRange(0, 3000) / 1000.0, sy = *rc::gen::inRange(0, 3000) / 1000.0;
    const double rho = *rc::gen::inRange(-999, 1000) / 1000.0;
    return Covariance2{sx * sx, rho * sx * sy, sy * sy};
  });
}

RC_GTEST_PROP(DamageProperties, CollisionProbabilityLiesInTheUnitInterval, ()) {
  const geometry::OrientedBox ego{{0.0, 0.0}, *rc::gen::inRange(-314, 315) / 100.0, *rc::gen::inRange(1, 200) / 10.0,
                                  *rc::gen::inRange(1, 40) / 10.0};
  const Pose2 pose{{*rc::gen::inRange(-300, 301) / 10.0, *rc::gen::inRange(-300, 301) / 10.0},
                   *rc::gen::inRange(-314, 315) / 100.0};
  const double p = collisionProbability(ego, pose, *rc::gen::inRange(0, 200) / 10.0, *rc::gen::inRange(0, 40) / 10.0,
                                        *genCovariance());
  RC_ASSERT(std::isfinite(p));
  RC_ASSERT(p >= 0.0);
  RC_ASSERT(p <= 1.0);
}

RC_GTEST_PROP(DamageProperties, HarmIsNonNegativeAndNonDecreasingInDeltaV, ()) {
  const HarmParameters h;
  const double a = *rc::gen::inRange(0, 100000) / 1000.0;
  const double b = a + *rc::gen::inRange(0, 100000) / 1000.0;
  for (const auto area : {ImpactArea::Front, ImpactArea::Side, ImpactArea::Rear}) {
    RC_ASSERT(injuryProbability(a, area, h) >= 0.0);
    RC_ASSERT(injuryProbability(a, area, h) <= injuryProbability(b, area, h));
  }
  RC_ASSERT(vulnerableInjuryProbability(a, h) >= 0.0);
  RC_ASSERT(vulnerableInjuryProbability(a, h) <= vulnerableInjuryProbability(b, h));
}

RC_GTEST_FIXTURE_PROP(BehaviorContracts, ExpectedDamageIsFiniteForEveryGeneratedEnvironment, ()) {
  const Environment env = *genEnvironment();
  const auto stop = planners::emergencyStop(env.plannerEgo(), egoLanePath(env), env.vehicle.limits);
  const auto d = expectedDamage(env, stop, HarmParameters{});
  RC_ASSERT(std::isfinite(d.total));
  RC_ASSERT(d.total >= 0.0);
  for (const auto& t : d.terms) RC_ASSERT(t.probability >= 0.0 && t.probability <= 1.0);
}

RC_GTEST_FIXTURE_PROP(BehaviorContracts, ExpectedDamageIsZeroWhenNoObjectCanBeReached, ()) {
  Environment env = *genEnvironment();
  // Move every object beyond what the horizon can reach: both parties' speeds over 5 s, both
  // footprints' half diagonals and 8 standard deviations of its largest covariance.
  const double horizon = 5.0;
  const auto stop = planners::emergencyStop(env.plannerEgo(), egoLanePath(env), env.vehicle.limits);
  for (auto& o : env.objects) {
    double sigma = 0.0;
    for (const auto& c : o.covariance) sigma = std::max({sigma, std::sqrt(c.xx), std::sqrt(c.yy)});
    const double reach = (std::abs(env.ego.speed) + std::abs(o.speed)) * horizon +
                         0.5 * std::hypot(env.vehicle.length(), env.vehicle.width()) + 0.5 * std::hypot(o.length, o.width) +
                         8.0 * sigma + 1.0;
    const Point2 shift{2.0 * reach + 100.0, 0.0};
    o.pose.position = o.pose.position + shift;
    for (auto& s : o.prediction) s.pose.position = s.pose.position + shift;
  }
  env.prepare();
  DamageOptions options;
  options.horizon = horizon;
  options.roadDeparture = false;
  RC_ASSERT(expectedDamage(env, stop, HarmParameters{}, options).total == 0.0);
}

}  // namespace
}  // namespace arbiter::behaviors
