// Harm and expected damage against hand computations written here (docs/emergency.md).

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "arbiter/behaviors/damage.hpp"
#include "arbiter/behaviors/harm.hpp"

namespace arbiter::behaviors {
namespace {

constexpr double kPi = std::numbers::pi;

TEST(Harm, ClosingSpeedHeadOnAndSameDirection) {
  EXPECT_NEAR(closingSpeed(10.0, 5.0, 0.0), 15.0, 1e-12);        // head-on
  EXPECT_NEAR(closingSpeed(10.0, 5.0, kPi), 5.0, 1e-12);         // rear-end
  EXPECT_NEAR(closingSpeed(3.0, 4.0, kPi / 2.0), 5.0, 1e-12);    // at right angles
}

TEST(Harm, DeltaVSplitsByTheOthersMassFraction) {
  const auto [a, b] = deltaV(20.0, 1500.0, 500.0);
  EXPECT_NEAR(a, 20.0 * 500.0 / 2000.0, 1e-12);  // the heavier party changes speed less
  EXPECT_NEAR(b, 20.0 * 1500.0 / 2000.0, 1e-12);
  EXPECT_NEAR(a + b, 20.0, 1e-12);
}

TEST(Harm, InjuryProbabilityByHand) {
  const HarmParameters p;
  // Front, dv = 10 m/s: 1 / (1 + exp(4.457 - 1.77)) = 1 / (1 + exp(2.687)).
  EXPECT_NEAR(injuryProbability(10.0, ImpactArea::Front, p), 1.0 / (1.0 + std::exp(2.687)), 1e-12);
  // Side adds 0.244, rear subtracts 0.431.
  EXPECT_NEAR(injuryProbability(10.0, ImpactArea::Side, p), 1.0 / (1.0 + std::exp(2.687 - 0.244)), 1e-12);
  EXPECT_NEAR(injuryProbability(10.0, ImpactArea::Rear, p), 1.0 / (1.0 + std::exp(2.687 + 0.431)), 1e-12);
  // Vulnerable road users, dv = 10 m/s: 1 / (1 + exp(3.164 - 2.88)).
  EXPECT_NEAR(vulnerableInjuryProbability(10.0, p), 1.0 / (1.0 + std::exp(0.284)), 1e-12);
}

TEST(Harm, ImpactAreas) {
  EXPECT_EQ(impactArea(0.0), ImpactArea::Front);
  EXPECT_EQ(impactArea(0.7), ImpactArea::Front);
  EXPECT_EQ(impactArea(kPi / 2.0), ImpactArea::Side);
  EXPECT_EQ(impactArea(-kPi / 2.0), ImpactArea::Side);
  EXPECT_EQ(impactArea(kPi), ImpactArea::Rear);
  EXPECT_EQ(impactArea(-3.0), ImpactArea::Rear);
  EXPECT_EQ(impactArea(2.0 * kPi), ImpactArea::Front);
}

TEST(Harm, MassesByType) {
  const HarmParameters p;
  Object car;
  car.type = ObjectType::Car;
  car.length = 4.5;
  car.width = 1.8;
  EXPECT_NEAR(objectMass(car, p), -1333.5 + 526.9 * std::pow(8.1, 0.8), 1e-9);
  car.mass = 2000.0;
  EXPECT_EQ(objectMass(car, p), 2000.0);  // its own mass when known
  Object walker;
  walker.type = ObjectType::Pedestrian;
  EXPECT_EQ(objectMass(walker, p), 75.0);
  Object barrier;
  barrier.type = ObjectType::Static;
  barrier.length = 20.0;
  EXPECT_EQ(objectMass(barrier, p), p.fixedObstacleMass);
  EXPECT_TRUE(harmless(barrier, p));
  EXPECT_TRUE(unprotected(ObjectType::Bicycle));
  EXPECT_FALSE(unprotected(ObjectType::Truck));
}

// --- Rectangle probabilities -------------------------------------------------------------------

double phi(double z) { return 0.5 * std::erfc(-z / std::sqrt(2.0)); }

TEST(RectangleProbability, IndependentAxesEqualTheClosedForm) {
  const Covariance2 s{0.8 * 0.8, 0.0, 0.5 * 0.5};
  const double expected = (phi((2.0 - 1.0) / 0.8) - phi((-2.0 - 1.0) / 0.8)) * (phi((1.0 + 0.3) / 0.5) - phi((-1.0 + 0.3) / 0.5));
  EXPECT_NEAR(rectangleProbability(1.0, -0.3, s, 2.0, 1.0), expected, 1e-12);
}

TEST(RectangleProbability, CorrelatedAgreesWithTheRotatedIndependentCase) {
  // An isotropic Gaussian is rotation invariant, so a correlated covariance that is an
  // independent one rotated, over a square centred on the mean, gives a known value:
  // rotating [[4, 0], [0, 1]] by 45 degrees gives [[2.5, 1.5], [1.5, 2.5]].
  // Reference by fine brute-force quadrature over the square.
  const Covariance2 s{2.5, 1.5, 2.5};
  double brute = 0.0;
  const int n = 1200;
  const double a = 1.5, b = 1.0, mx = 0.4, my = -0.2;
  const double det = s.xx * s.yy - s.xy * s.xy;
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) {
      const double x = -a + (i + 0.5) * 2 * a / n - mx, y = -b + (j + 0.5) * 2 * b / n - my;
      const double q = (s.yy * x * x - 2 * s.xy * x * y + s.xx * y * y) / det;
      brute += std::exp(-0.5 * q) / (2 * kPi * std::sqrt(det)) * (2 * a / n) * (2 * b / n);
    }
  }
  EXPECT_NEAR(rectangleProbability(mx, my, s, a, b), brute, 1e-6);
}

TEST(RectangleProbability, StronglyCorrelatedAgreesWithSampling) {
  const Covariance2 s{1.0, 0.95, 1.0};
  std::mt19937_64 rng(3);
  std::normal_distribution<double> n01;
  const double l = std::sqrt(1.0 - 0.95 * 0.95);
  int inside = 0;
  const int samples = 1'000'000;
  for (int i = 0; i < samples; ++i) {
    const double u = n01(rng), v = n01(rng);
    const double x = 0.5 + u, y = 0.2 + 0.95 * u + l * v;
    if (std::abs(x) <= 1.0 && std::abs(y) <= 0.6) ++inside;
  }
  const double sampled = static_cast<double>(inside) / samples;
  EXPECT_NEAR(rectangleProbability(0.5, 0.2, s, 1.0, 0.6), sampled, 4.0 * std::sqrt(sampled * (1 - sampled) / samples));
}

TEST(RectangleProbability, DegenerateAndFarCases) {
  EXPECT_EQ(rectangleProbability(0.5, 0.5, {}, 1.0, 1.0), 1.0);  // exact position inside
  EXPECT_EQ(rectangleProbability(1.5, 0.5, {}, 1.0, 1.0), 0.0);  // outside
  EXPECT_EQ(rectangleProbability(100.0, 0.0, {1.0, 0.0, 1.0}, 2.0, 1.0), 0.0);  // 98 sigma away: exactly 0
  EXPECT_EQ(rectangleProbability(0.0, 0.0, {1.0, 0.0, 1.0}, 0.0, 1.0), 0.0);    // empty region
  const double p = rectangleProbability(0.0, 0.0, {1e6, 0.0, 1e6}, 2.0, 1.0);  // huge uncertainty
  EXPECT_GT(p, 0.0);
  EXPECT_LT(p, 1e-5);
}

TEST(CollisionProbability, AnObjectOnTheEgoIsCertainAndFarIsZero) {
  const geometry::OrientedBox ego{{0.0, 0.0}, 0.3, 4.8, 1.9};
  EXPECT_NEAR(collisionProbability(ego, {{0.0, 0.0}, 1.0}, 4.5, 1.8, {0.01, 0.0, 0.01}), 1.0, 1e-9);
  EXPECT_EQ(collisionProbability(ego, {{50.0, 0.0}, 0.0}, 4.5, 1.8, {0.25, 0.0, 0.25}), 0.0);
  // Touching lengthwise: the centres 4.65 m apart along the heading, half the mass inside.
  const Point2 ahead{std::cos(0.3) * 4.65, std::sin(0.3) * 4.65};
  EXPECT_NEAR(collisionProbability(ego, {ahead, 0.3}, 4.5, 1.8, {0.09, 0.0, 0.09}), 0.5, 1e-6);
}

}  // namespace
}  // namespace arbiter::behaviors
