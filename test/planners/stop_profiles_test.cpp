// SafeStop and EmergencyStop: bounded deceleration and jerk, standstill at the end, and a
// trajectory for every input.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "arbiter/planners/scenarios.hpp"
#include "arbiter/planners/stop_profiles.hpp"

namespace arbiter::planners {
namespace {

RoadScenario curvedRoad(double speed, double offset = 0.0) {
  RoadScenarioOptions o;
  o.radius = 60.0;
  o.leadIn = 15.0;
  o.egoSpeed = speed;
  o.egoOffset = offset;
  return makeRoadScenario(o);
}

void expectWellFormed(const Trajectory& t, double step) {
  ASSERT_GE(t.points.size(), 2u);
  for (std::size_t k = 0; k < t.points.size(); ++k) {
    const auto& p = t.points[k];
    EXPECT_TRUE(p.position.allFinite() && std::isfinite(p.speed) && std::isfinite(p.heading) &&
                std::isfinite(p.acceleration) && std::isfinite(p.curvature));
    EXPECT_GE(p.speed, 0.0);
    if (k > 0) {
      EXPECT_NEAR(p.time - t.points[k - 1].time, step, 1e-9);
      // Distance travelled matches the speeds (trapezoid), i.e. no jumps.
      const double travelled = (p.position - t.points[k - 1].position).norm();
      EXPECT_NEAR(travelled, 0.5 * (p.speed + t.points[k - 1].speed) * step, 0.02 + 0.02 * travelled);
    }
  }
  EXPECT_EQ(t.points.back().speed, 0.0);
  EXPECT_GE(t.points.back().time - t.points.front().time, 5.0 - 1e-9);
}

TEST(planners_SafeStop, StopsAlongTheLaneWithinDecelerationAndJerkBounds) {
  const auto road = curvedRoad(15.0, 0.3);
  StopProfileOptions o;
  const Trajectory t = safeStop(road.problem.ego, road.problem.reference, o);
  expectWellFormed(t, o.stepTime);
  for (std::size_t k = 1; k < t.points.size(); ++k) {
    const double accel = (t.points[k].speed - t.points[k - 1].speed) / o.stepTime;
    EXPECT_GE(accel, -o.deceleration - 0.05);
    const double jerk = (t.points[k].acceleration - t.points[k - 1].acceleration) / o.stepTime;
    EXPECT_LE(std::abs(jerk), o.jerk + 1e-9) << "t=" << t.points[k].time;
  }
  // 15 m/s at 3 m/s^2 with 2 m/s^3 ramps: about 5 s + ramps, 40-60 m.
  const double distance = stoppingDistance(t);
  EXPECT_GT(distance, 15.0 * 15.0 / (2.0 * o.deceleration));
  EXPECT_LT(distance, 60.0);
  // Stays in the lane at the ego's offset: distance from the arc's centre is R - offset.
  for (const auto& p : t.points) {
    if (p.position.x() > 20.0) {
      EXPECT_NEAR((p.position - Eigen::Vector2d(15.0, 60.0)).norm(), 60.0 - 0.3, 0.05);
    }
  }
}

TEST(planners_EmergencyStop, BrakesHarderAndShorterThanSafeStop) {
  const auto road = curvedRoad(15.0);
  VehicleParameters vehicle;
  const Trajectory e = emergencyStop(road.problem.ego, road.problem.reference, vehicle);
  const Trajectory s = safeStop(road.problem.ego, road.problem.reference);
  expectWellFormed(e, 0.1);
  double minAccel = 0.0;
  for (std::size_t k = 1; k < e.points.size(); ++k) {
    minAccel = std::min(minAccel, e.points[k].acceleration);
    const double jerk = (e.points[k].acceleration - e.points[k - 1].acceleration) / 0.1;
    if (e.points[k].speed > 0.0) {
      EXPECT_LE(std::abs(jerk), vehicle.emergencyJerk + 1e-9);
    }
  }
  EXPECT_NEAR(minAccel, -vehicle.emergencyDeceleration, 1e-9);
  EXPECT_LT(stoppingDistance(e), stoppingDistance(s));
  EXPECT_LT(stoppingDistance(e), 15.0 * 15.0 / (2.0 * vehicle.emergencyDeceleration) + 15.0 * 0.3);
}

TEST(planners_StopProfiles, NeverFailToProduceATrajectory) {
  EgoState ego;
  ego.speed = std::numeric_limits<double>::quiet_NaN();
  ego.heading = 0.3;
  expectWellFormed(safeStop(ego, {}), 0.1);                         // no path at all
  ego.speed = 10.0;
  expectWellFormed(safeStop(ego, {{0, 0}, {0, 0}}), 0.1);           // degenerate path
  expectWellFormed(safeStop(ego, {{50, 0}, {0, 0}}), 0.1);          // path against the heading
  expectWellFormed(emergencyStop(ego, {{500, 500}, {600, 500}}, {}), 0.1);  // far away
  ego.speed = 0.0;
  const Trajectory standing = safeStop(ego, {{-10, 0}, {10, 0}});
  expectWellFormed(standing, 0.1);
  EXPECT_LT(stoppingDistance(standing), 1e-9);
}

}  // namespace
}  // namespace arbiter::planners
