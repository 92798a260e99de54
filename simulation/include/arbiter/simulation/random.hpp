#pragma once
// Seeded random numbers for the simulator. The standard library's distributions differ between
// implementations, so the draws are defined here (splitmix64, the kernel's generator, and
// Box-Muller for normal draws): a seed gives the same drive everywhere (STYLE.md: determinism is
// explicit, no global random state).

#include <cmath>
#include <cstdint>
#include <numbers>

#include "arbiter/arbitration/graph.hpp"

namespace arbiter::simulation {

class Random {
 public:
  explicit Random(std::uint64_t seed = 0) : state_(seed) {}
  std::uint64_t next() { return arbitration::splitmix64(state_); }
  /// Uniform in [0, 1).
  double uniform() { return arbitration::unitInterval(next()); }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n).
  std::size_t index(std::size_t n) { return n == 0 ? 0 : static_cast<std::size_t>(uniform() * static_cast<double>(n)); }
  /// Standard normal (Box-Muller, one of the pair).
  double normal() {
    const double u1 = 1.0 - uniform();  // (0, 1]
    const double u2 = uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
  }
  /// An independent generator for a sub-system, derived from this one's state and a salt.
  Random fork(std::uint64_t salt) {
    std::uint64_t s = next() ^ (salt * 0x9E3779B97F4A7C15ull);
    return Random(arbitration::splitmix64(s));
  }

 private:
  std::uint64_t state_;
};

}  // namespace arbiter::simulation
