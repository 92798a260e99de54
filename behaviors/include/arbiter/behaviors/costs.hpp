#pragma once
// The travel cost of UrbanDriving and HighwayDriving (PAPER.md):
//   J = -v_hat + n_LCNeeded * J_LCNeeded (+ J_LCManeuver for a lane-change maneuver)
// with J_LCNeeded = 10 km/h and J_LCManeuver = 5 km/h, every term in km/h.
//
// v_hat, the expected speed on a corridor, is the mean speed of the kinematic speed profile
// from the ego's position to the corridor's end (at most TravelParameters::horizon ahead):
//   v_obj(s)  = min(speed limit(s), sqrt(a_lat / |kappa(s)|), speed cap)   velocity objective
//   v(s)      = min(v_obj(s), forward pass from the ego's speed with a_comf,
//                   backward pass from standstill at the end with b_comf)
//   T         = integral of ds / v(s)   (segment by segment, constant acceleration in each)
//   v_hat     = L / T
// A corridor that ends early forces a stop at its end and so has a low v_hat; one cut by the
// horizon ends with the backward pass started at the horizon (the ego could go on). The formula
// is ours: PAPER.md gives only the numbers of point E (74 m -> 25.0 km/h, 243 m -> 33.4 km/h);
// docs/behaviors.md has the derivation and test/behaviors/costs_test.cpp rebuilds point E.

#include "arbiter/arbitration/arbitrator.hpp"
#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"

namespace arbiter::behaviors {

struct SpeedProfileSample {
  double s = 0.0;  ///< m from the ego
  double v = 0.0;  ///< m/s
};

/// The expected travel of a corridor from the ego's position: v_hat, the profile, its time.
struct TravelProfile {
  double length = 0.0;  ///< m considered (min(corridor rest, horizon))
  double time = 0.0;    ///< s
  double vHat = 0.0;    ///< m/s
  bool endsInStop = true;
  std::vector<SpeedProfileSample> samples;
};

/// v_hat of the corridor ahead of arc length `egoS` of its reference, starting at `egoSpeed`.
/// `speedCap` (m/s) caps the objective everywhere when > 0.
TravelProfile expectedTravel(const geometry::Corridor& corridor, double egoS, double egoSpeed,
                             const TravelParameters& params, double speedCap = 0.0);

/// J in km/h from the command's travel estimate.
double travelCost(const TravelEstimate& travel, const TravelParameters& params);

/// The cost estimator of UrbanDriving and HighwayDriving: travelCost of the command.
arbitration::CostEstimator<Environment, Command> travelCostEstimator(TravelParameters params);

inline constexpr double kmh(double metresPerSecond) { return metresPerSecond * 3.6; }
inline constexpr double metresPerSecond(double kilometresPerHour) { return kilometresPerHour / 3.6; }

}  // namespace arbiter::behaviors
