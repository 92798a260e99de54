// IDM against its equilibrium gap, and MOBIL's rule.

#include <gtest/gtest.h>

#include <cmath>

#include "arbiter/simulation/idm.hpp"

namespace arbiter::simulation {
namespace {

TEST(Idm, EquilibriumGapGivesZeroAcceleration) {
  const IdmParameters p;
  for (const double v : {2.0, 8.0, 12.0, 13.0}) {
    const double gap = idmEquilibriumGap(p, v, 13.9);
    EXPECT_NEAR(gap, (p.minimumGap + v * p.timeHeadway) / std::sqrt(1.0 - std::pow(v / 13.9, p.exponent)), 1e-9);
    EXPECT_NEAR(idmAcceleration(p, v, 13.9, gap, v), 0.0, 1e-9) << v;
    EXPECT_GT(idmAcceleration(p, v, 13.9, gap * 1.1, v), 0.0);
    EXPECT_LT(idmAcceleration(p, v, 13.9, gap * 0.9, v), 0.0);
  }
  EXPECT_TRUE(std::isinf(idmEquilibriumGap(p, 14.0, 13.9)));
}

// A follower behind a leader at constant speed settles at the equilibrium gap (integrated).
TEST(Idm, FollowerSettlesAtTheEquilibriumGap) {
  const IdmParameters p;
  const double v0 = 15.0, vLeader = 10.0, dt = 0.05;
  double x = 0.0, v = 14.0, leader = 60.0;
  for (int k = 0; k < 4000; ++k) {
    const double a = idmAcceleration(p, v, v0, leader - x, vLeader);
    v = std::max(0.0, v + a * dt);
    x += v * dt;
    leader += vLeader * dt;
  }
  EXPECT_NEAR(v, vLeader, 1e-3);
  EXPECT_NEAR(leader - x, idmEquilibriumGap(p, vLeader, v0), 0.05);
}

TEST(Idm, FreeRoadApproachesTheDesiredSpeedAndBrakingIsBounded) {
  const IdmParameters p;
  EXPECT_NEAR(idmAcceleration(p, 0.0, 13.9, std::numeric_limits<double>::infinity(), 0.0), p.maxAcceleration, 1e-12);
  EXPECT_NEAR(idmAcceleration(p, 13.9, 13.9, std::numeric_limits<double>::infinity(), 0.0), 0.0, 1e-12);
  EXPECT_GE(idmAcceleration(p, 20.0, 13.9, 0.5, 0.0), -p.maxDeceleration);
}

TEST(Mobil, ChangesOnlyWhenSafeAndWorthIt) {
  const MobilParameters p;
  MobilInputs in;
  in.self = -1.0;
  in.selfAfter = 0.5;  // gains 1.5 m/s^2
  EXPECT_TRUE(mobil(p, in, true).change);
  in.newFollowerAfter = -p.safeDeceleration - 0.1;  // the new follower would brake too hard
  EXPECT_FALSE(mobil(p, in, true).safe);
  EXPECT_FALSE(mobil(p, in, true).change);
  MobilInputs small;
  small.selfAfter = 0.1;  // below the threshold
  EXPECT_FALSE(mobil(p, small, true).change);
}

}  // namespace
}  // namespace arbiter::simulation
