#pragma once
// Weighted random choice among the applicable options, reproducible from the seed
// (docs/semantics.md, R1-R3: splitmix64, one draw per option tried).

#include <cstdint>

#include "arbiter/arbitration/arbitrator.hpp"

namespace arbiter::arbitration {

template <typename Env, typename Cmd>
class RandomArbitrator : public Arbitrator<Env, Cmd> {
 public:
  using Ptr = std::shared_ptr<RandomArbitrator>;

  RandomArbitrator(std::string name, std::uint64_t seed)
      : Arbitrator<Env, Cmd>(std::move(name), NodeKind::Random), seed_(seed) {}

  /// Adds an option drawn with probability proportional to `weight` (finite, > 0) among the
  /// applicable options.
  RandomArbitrator& addOption(std::shared_ptr<Node<Env, Cmd>> node, double weight = 1.0, OptionFlags flags = {}) {
    if (!(std::isfinite(weight) && weight > 0.0)) {
      throw std::invalid_argument("arbiter: random arbitrator '" + this->name() +
                                  "': option weight must be finite and > 0");
    }
    this->addOptionChecked({std::move(node), flags, weight, {}});
    return *this;
  }

  [[nodiscard]] std::uint64_t seed() const noexcept { return seed_; }

 private:
  std::uint64_t seed_;
};

}  // namespace arbiter::arbitration
