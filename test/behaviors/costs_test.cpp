// The travel cost of UrbanDriving and HighwayDriving (PAPER.md; behaviors/costs.hpp).

#include <gtest/gtest.h>

#include <cmath>

#include "arbiter/behaviors/costs.hpp"

namespace arbiter::behaviors {
namespace {

geometry::Corridor straight(double length, double limit) {
  geometry::Corridor c;
  std::vector<geometry::Point2> pts;
  for (double s = 0.0; s <= length + 1e-9; s += 5.0) pts.push_back({s, 0.0});
  c.reference = geometry::Polyline(pts);
  c.left = geometry::Polyline({{0.0, 1.75}, {length, 1.75}});
  c.right = geometry::Polyline({{0.0, -1.75}, {length, -1.75}});
  c.speedLimits.assign(pts.size(), limit);
  return c;
}

TEST(TravelCost, PaperPointEArithmetic) {
  // PAPER.md: J_FollowEgoLane = -25.0 + 1 * 10.0 = -15.0, J_ChangeLaneRight = -33.4 + 0 + 5.0 = -28.4.
  const TravelParameters p;
  EXPECT_NEAR(travelCost({metresPerSecond(25.0), 74.0, 1, false}, p), -15.0, 1e-9);
  EXPECT_NEAR(travelCost({metresPerSecond(33.4), 243.0, 0, true}, p), -28.4, 1e-9);
}

TEST(TravelCost, LongStraightCorridorAtTheLimitGivesTheLimit) {
  // Beyond the horizon the profile does not stop: cruising at the limit from the limit.
  const TravelParameters p;
  const auto t = expectedTravel(straight(400.0, 13.0), 0.0, 13.0, p);
  EXPECT_FALSE(t.endsInStop);
  EXPECT_NEAR(t.length, p.horizon, 1e-9);
  EXPECT_NEAR(t.vHat, 13.0, 1e-6);
}

TEST(TravelCost, ShortCorridorEndsInAStopAnalytically) {
  // From standstill, accelerate at a, brake at b to a stop at L, never reaching the limit:
  // the peak speed v solves v^2/(2a) + v^2/(2b) = L, the time is v/a + v/b.
  TravelParameters p;
  p.comfortAcceleration = 1.5;
  p.comfortDeceleration = 2.0;
  const double L = 40.0;
  const auto t = expectedTravel(straight(L, 30.0), 0.0, 0.0, p);
  const double v = std::sqrt(2.0 * L / (1.0 / p.comfortAcceleration + 1.0 / p.comfortDeceleration));
  const double time = v / p.comfortAcceleration + v / p.comfortDeceleration;
  EXPECT_TRUE(t.endsInStop);
  EXPECT_NEAR(t.time, time, 0.05 * time);
  EXPECT_NEAR(t.vHat, L / time, 0.05 * L / time);
}

TEST(TravelCost, ShorterCorridorIsSlower) {
  const TravelParameters p;
  const double a = expectedTravel(straight(74.0, 13.9), 0.0, 8.0, p).vHat;
  const double b = expectedTravel(straight(243.0, 13.9), 0.0, 8.0, p).vHat;
  EXPECT_LT(a, b);
}

TEST(TravelCost, SpeedCapAndCurvatureLowerTheEstimate) {
  const TravelParameters p;
  const auto base = expectedTravel(straight(400.0, 13.0), 0.0, 13.0, p);
  const auto capped = expectedTravel(straight(400.0, 13.0), 0.0, 13.0, p, 5.0);
  EXPECT_LT(capped.vHat, base.vHat);
  EXPECT_LE(capped.vHat, 13.0);
  // A circular arc of radius 20 m: v <= sqrt(a_lat * r).
  geometry::Corridor arc;
  std::vector<geometry::Point2> pts;
  for (int i = 0; i <= 300; ++i) {
    const double phi = i * 0.01;
    pts.push_back({20.0 * std::sin(phi), 20.0 * (1.0 - std::cos(phi))});
  }
  arc.reference = geometry::Polyline(pts);
  arc.speedLimits.assign(pts.size(), 13.0);
  const auto curved = expectedTravel(arc, 0.0, 5.0, p);
  const double cap = std::sqrt(p.comfortLateralAcceleration * 20.0);
  ASSERT_LT(cap, 13.0);
  for (const auto& sample : curved.samples) EXPECT_LE(sample.v, cap + 0.2);
}

TEST(TravelCost, DegenerateInputsGiveZeroNotNaN) {
  const TravelParameters p;
  EXPECT_EQ(expectedTravel(geometry::Corridor{}, 0.0, 5.0, p).vHat, 0.0);
  const auto t = expectedTravel(straight(100.0, 10.0), 0.0, std::nan(""), p);
  EXPECT_TRUE(std::isfinite(t.vHat));
  EXPECT_EQ(expectedTravel(straight(100.0, 0.0), 0.0, 0.0, p).vHat, 0.0);  // a limit of 0 cannot be driven
}

}  // namespace
}  // namespace arbiter::behaviors
