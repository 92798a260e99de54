#pragma once
// Lowest expected cost wins, with a hysteresis against oscillation and an optional minimum
// dwell time (docs/semantics.md, K1-K5). Use sparingly, with simple comparable costs (PAPER.md).

#include "arbiter/arbitration/arbitrator.hpp"

namespace arbiter::arbitration {

struct CostSettings {
  /// Switching away from the active option needs a cost improvement strictly larger than this
  /// margin (K3). Finite, >= 0.
  double hysteresis = 0.0;
  /// The active option is kept, whatever the costs, while it has been active for less than
  /// this and is applicable and accepted (K4). Finite, >= 0; 0 disables it.
  Time minDwell{0.0};
  /// C5: a declared contract of the estimators: every estimate of an option's command is a
  /// number (never NaN) and no estimator throws. The checkers may assume it (docs/semantics.md,
  /// section 11); the kernel monitors it and records a breach on this arbitrator.
  bool finiteCost = false;
};

template <typename Env, typename Cmd>
class CostArbitrator : public Arbitrator<Env, Cmd> {
 public:
  using Ptr = std::shared_ptr<CostArbitrator>;

  /// `estimator` is used for every option added without one of its own.
  CostArbitrator(std::string name, CostEstimator<Env, Cmd> estimator, CostSettings settings = {})
      : Arbitrator<Env, Cmd>(std::move(name), NodeKind::Cost), estimator_(std::move(estimator)), settings_(settings) {
    if (!(std::isfinite(settings_.hysteresis) && settings_.hysteresis >= 0.0)) {
      throw std::invalid_argument("arbiter: cost arbitrator '" + this->name() + "': hysteresis must be finite and >= 0");
    }
    if (!(std::isfinite(settings_.minDwell.count()) && settings_.minDwell.count() >= 0.0)) {
      throw std::invalid_argument("arbiter: cost arbitrator '" + this->name() + "': minDwell must be finite and >= 0");
    }
  }

  CostArbitrator& addOption(std::shared_ptr<Node<Env, Cmd>> node, OptionFlags flags = {},
                            CostEstimator<Env, Cmd> estimator = {}) {
    if (!estimator && !estimator_) {
      throw std::invalid_argument("arbiter: cost arbitrator '" + this->name() + "': option '" +
                                  (node ? node->name() : std::string("<null>")) +
                                  "' has no cost estimator and the arbitrator has no default");
    }
    this->addOptionChecked({std::move(node), flags, 1.0, std::move(estimator)});
    return *this;
  }

  [[nodiscard]] const CostSettings& settings() const noexcept { return settings_; }
  [[nodiscard]] const CostEstimator<Env, Cmd>& defaultEstimator() const noexcept { return estimator_; }

 private:
  CostEstimator<Env, Cmd> estimator_;
  CostSettings settings_;
};

}  // namespace arbiter::arbitration
