#include "arbiter/behaviors/costs.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace arbiter::behaviors {

namespace {

constexpr double kStep = 1.0;            // m between profile samples
constexpr double kCurvatureWindow = 5.0;  // m either side for the heading difference

/// Curvature from the heading change over +-kCurvatureWindow: lanelet centre lines are
/// polylines with kinks, whose vertex angles would give spikes.
double curvatureAt(const geometry::Polyline& line, double s) {
  const double a = std::max(0.0, s - kCurvatureWindow);
  const double b = std::min(line.length(), s + kCurvatureWindow);
  if (b - a < 1e-3) return 0.0;
  const double turn = geometry::normalizeAngle(line.headingAt(b) - line.headingAt(a));
  return turn / (b - a);
}

}  // namespace

TravelProfile expectedTravel(const geometry::Corridor& corridor, double egoS, double egoSpeed,
                             const TravelParameters& params, double speedCap) {
  TravelProfile out;
  const auto& line = corridor.reference;
  if (line.size() < 2) return out;
  egoS = std::clamp(egoS, 0.0, line.length());
  const double rest = line.length() - egoS;
  out.length = std::min(rest, params.horizon);
  out.endsInStop = rest <= params.horizon;
  if (out.length < kStep) {
    out.samples.push_back({0.0, 0.0});
    return out;
  }
  const auto n = static_cast<std::size_t>(std::ceil(out.length / kStep));
  const double ds = out.length / static_cast<double>(n);
  std::vector<double> objective(n + 1);
  for (std::size_t i = 0; i <= n; ++i) {
    const double s = egoS + ds * static_cast<double>(i);
    double v = corridor.speedLimitAt(s);
    if (!(v > 0.0)) v = 0.0;
    const double kappa = std::abs(curvatureAt(line, s));
    if (kappa > 1e-6) v = std::min(v, std::sqrt(params.comfortLateralAcceleration / kappa));
    if (speedCap > 0.0) v = std::min(v, speedCap);
    objective[i] = v;
  }
  // Forward pass from the ego's speed, backward pass from the end (standstill if the corridor
  // ends within the horizon).
  std::vector<double> v(n + 1);
  v[0] = std::max(0.0, std::isfinite(egoSpeed) ? egoSpeed : 0.0);
  for (std::size_t i = 1; i <= n; ++i) {
    v[i] = std::min(objective[i], std::sqrt(v[i - 1] * v[i - 1] + 2.0 * params.comfortAcceleration * ds));
  }
  if (out.endsInStop) v[n] = 0.0;
  for (std::size_t i = n; i-- > 0;) {
    v[i] = std::min(v[i], std::sqrt(v[i + 1] * v[i + 1] + 2.0 * params.comfortDeceleration * ds));
  }
  double time = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    const double sum = v[i] + v[i + 1];
    // Constant acceleration over the segment; a segment at standstill at both ends (a speed
    // limit of 0) cannot be driven at all.
    time += sum > 1e-9 ? 2.0 * ds / sum : std::numeric_limits<double>::infinity();
  }
  out.time = time;
  out.vHat = std::isfinite(time) && time > 0.0 ? out.length / time : 0.0;
  out.samples.reserve(n + 1);
  for (std::size_t i = 0; i <= n; ++i) out.samples.push_back({ds * static_cast<double>(i), v[i]});
  return out;
}

double travelCost(const TravelEstimate& travel, const TravelParameters& params) {
  return -kmh(travel.vHat) + travel.laneChangesNeeded * params.laneChangeNeededCost +
         (travel.laneChange ? params.laneChangeManeuverCost : 0.0);
}

arbitration::CostEstimator<Environment, Command> travelCostEstimator(TravelParameters params) {
  return [params](const Environment&, const Command& command, arbitration::Time) {
    return travelCost(command.travel, params);
  };
}

}  // namespace arbiter::behaviors
