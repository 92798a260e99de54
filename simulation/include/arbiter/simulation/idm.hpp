#pragma once
// The traffic's driver models as pure functions over parameter structs (STYLE.md: small policy
// objects with their parameters and source in one place).
//
// IDM, the Intelligent Driver Model (Treiber, Hennecke, Helbing, "Congested traffic states in
// empirical observations and microscopic simulations", Phys. Rev. E 62, 2000):
//   a = a_max [1 - (v/v0)^delta - (s*/s)^2],  s* = s0 + max(0, v T + v dv / (2 sqrt(a_max b)))
// with s the bumper-to-bumper gap to the leader and dv = v - v_leader. Defaults are the city
// values of Treiber and Kesting, "Traffic Flow Dynamics" (Springer 2013), Table 11.2:
// T = 1.0 s, s0 = 2 m, a = 1.0 m/s^2, b = 1.5 m/s^2, delta = 4; the desired speed v0 is the
// lane's limit times a driver's factor. In equilibrium (a = 0 behind a leader at the same
// constant speed v) the gap is s_e(v) = (s0 + v T) / sqrt(1 - (v/v0)^delta).
//
// MOBIL, lane changes (Kesting, Treiber, Helbing, "General lane-changing model MOBIL for
// car-following models", Transportation Research Record 1999, 2007): a change is safe when the
// new follower need not brake harder than b_safe, and wanted when
//   (a~_c - a_c) + p ((a~_n - a_n) + (a~_o - a_o)) > a_th + bias,
// c the changer, n the new follower, o the old follower, ~ after the change; the bias keeps
// drivers right (European rule: a change to the left needs the bias more, to the right less).

namespace arbiter::simulation {

struct IdmParameters {
  double timeHeadway = 1.0;       ///< T, s
  double minimumGap = 2.0;        ///< s0, m
  double maxAcceleration = 1.0;   ///< a, m/s^2
  double comfortableDeceleration = 1.5;  ///< b, m/s^2
  double exponent = 4.0;          ///< delta
  double maxDeceleration = 9.0;   ///< m/s^2: the physical bound the result is clamped to
};

/// The IDM acceleration; `gap` < 0 or no leader (gap = infinity) are allowed.
double idmAcceleration(const IdmParameters& p, double speed, double desiredSpeed, double gap, double leaderSpeed);
/// The equilibrium gap s_e(v) behind a leader at the same speed (infinite at v >= v0).
double idmEquilibriumGap(const IdmParameters& p, double speed, double desiredSpeed);

struct MobilParameters {
  double politeness = 0.3;        ///< p: between selfish (0) and altruistic (1); Kesting et al. use 0.2-0.5
  double threshold = 0.2;         ///< a_th, m/s^2
  double keepRightBias = 0.2;     ///< m/s^2
  double safeDeceleration = 4.0;  ///< b_safe, m/s^2
};

/// The accelerations MOBIL compares (NaN-free; use 0 for a follower that does not exist).
struct MobilInputs {
  double self = 0.0, selfAfter = 0.0;
  double newFollower = 0.0, newFollowerAfter = 0.0;
  double oldFollower = 0.0, oldFollowerAfter = 0.0;
};

struct MobilDecision {
  bool safe = false;
  double incentive = 0.0;  ///< left-hand side minus the threshold and bias
  bool change = false;
};

MobilDecision mobil(const MobilParameters& p, const MobilInputs& in, bool toLeft);

}  // namespace arbiter::simulation
