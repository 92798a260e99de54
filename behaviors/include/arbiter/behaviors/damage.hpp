#pragma once
// Expected damage of a trajectory (docs/emergency.md): the sum over the objects of the maximum
// over time of P(collision at t) x harm(t), plus the harm of leaving the drivable area.
//   P(collision at t): the object's predicted centre is Gaussian (mean: its prediction, covariance:
//   its position covariance); the collision region is the ego footprint grown by the object's
//   extents in the ego's frame, so P is a rectangle probability of a correlated 2-D Gaussian,
//   integrated exactly in one axis (normal CDF of the conditional) and by Gauss-Legendre
//   quadrature in the other.
//   harm(t): harm.hpp's injury probabilities at the delta-v of both parties at t, weighted.

#include <vector>

#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/harm.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::behaviors {

/// The probability that a Gaussian point (mean mu, covariance sigma, in the region's frame)
/// lies in the axis-aligned rectangle [-a, a] x [-b, b]. Exact for a degenerate (zero)
/// covariance; otherwise the quadrature's error is below 1e-6 (test/behaviors/damage_test.cpp
/// checks it against the closed form for independent axes and against sampling). Beyond 8
/// standard deviations from the rectangle it is 0 exactly (the neglected mass is below 1e-15).
double rectangleProbability(double muX, double muY, const Covariance2& sigma, double a, double b);

/// P(collision) of the ego footprint and an object at one instant: the object's centre is
/// Gaussian around `objectPose` with `sigma` (map frame).
double collisionProbability(const geometry::OrientedBox& ego, const Pose2& objectPose, double objectLength,
                            double objectWidth, const Covariance2& sigma);

/// The object's position covariance at time t (interpolated between its prediction states; zero
/// when it has none).
Covariance2 covarianceAt(const Object& object, double t);

struct DamageOptions {
  double horizon = 5.0;  ///< s of the trajectory considered
  bool roadDeparture = true;
};

/// The expected damage of the trajectory in the snapshot, with its parts (one term per object
/// with a non-zero part). Finite for every finite input; never NaN.
DamageEstimate expectedDamage(const Environment& env, const planners::Trajectory& trajectory,
                              const HarmParameters& harm, const DamageOptions& options = {});

}  // namespace arbiter::behaviors
