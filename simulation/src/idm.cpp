#include "arbiter/simulation/idm.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arbiter::simulation {

double idmAcceleration(const IdmParameters& p, double speed, double desiredSpeed, double gap, double leaderSpeed) {
  const double v = std::max(0.0, speed);
  const double v0 = std::max(0.1, desiredSpeed);
  const double free = 1.0 - std::pow(v / v0, p.exponent);
  double interaction = 0.0;
  if (std::isfinite(gap)) {
    const double dv = v - leaderSpeed;
    const double desired =
        p.minimumGap + std::max(0.0, v * p.timeHeadway + v * dv / (2.0 * std::sqrt(p.maxAcceleration * p.comfortableDeceleration)));
    const double s = std::max(gap, 0.1);  // touching or overlapping: brake as hard as allowed
    interaction = (desired / s) * (desired / s);
  }
  const double a = p.maxAcceleration * (free - interaction);
  return std::clamp(a, -p.maxDeceleration, p.maxAcceleration);
}

double idmEquilibriumGap(const IdmParameters& p, double speed, double desiredSpeed) {
  const double ratio = std::pow(std::max(0.0, speed) / desiredSpeed, p.exponent);
  if (ratio >= 1.0) return std::numeric_limits<double>::infinity();
  return (p.minimumGap + speed * p.timeHeadway) / std::sqrt(1.0 - ratio);
}

MobilDecision mobil(const MobilParameters& p, const MobilInputs& in, bool toLeft) {
  MobilDecision d;
  d.safe = in.newFollowerAfter >= -p.safeDeceleration;
  const double gain = (in.selfAfter - in.self) +
                      p.politeness * ((in.newFollowerAfter - in.newFollower) + (in.oldFollowerAfter - in.oldFollower));
  d.incentive = gain - p.threshold - (toLeft ? p.keepRightBias : -p.keepRightBias);
  d.change = d.safe && d.incentive > 0.0;
  return d;
}

}  // namespace arbiter::simulation
