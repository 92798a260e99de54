#pragma once
// An arbitrator is a node whose options are behaviors or arbitrators. It keeps one active
// option. The scheme classes (priority, sequence, random, cost) only add options with their
// scheme's data; the tick algorithm of every scheme is in graph.hpp and docs/semantics.md.

#include <cmath>
#include <functional>
#include <memory>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/arbitration/node.hpp"

namespace arbiter::arbitration {

/// Cost of an option's (verified) command; lower is better. NaN makes the option fail (K2).
template <typename Env, typename Cmd>
using CostEstimator = std::function<double(const Env&, const Cmd&, Time)>;

template <typename Env, typename Cmd>
struct Option {
  std::shared_ptr<Node<Env, Cmd>> node;
  OptionFlags flags;
  double weight = 1.0;                   ///< random arbitrators only
  CostEstimator<Env, Cmd> costEstimator;  ///< cost arbitrators only (empty: the arbitrator's)
};

template <typename Env, typename Cmd>
class Arbitrator : public Node<Env, Cmd> {
 public:
  using Ptr = std::shared_ptr<Arbitrator>;
  using OptionType = Option<Env, Cmd>;

  [[nodiscard]] const std::vector<OptionType>& options() const noexcept { return options_; }
  /// True once a Graph runs this arbitrator: from then on its options are fixed.
  [[nodiscard]] bool frozen() const noexcept { return frozen_; }

 protected:
  Arbitrator(std::string name, NodeKind kind, Contracts contracts = {})
      : Node<Env, Cmd>(std::move(name), kind, contracts) {}

  void addOptionChecked(OptionType option) {
    if (frozen_) {
      throw std::logic_error("arbiter: arbitrator '" + this->name() +
                             "' is already part of a Graph; its options can no longer change");
    }
    if (!option.node) {
      throw std::invalid_argument("arbiter: arbitrator '" + this->name() + "': option is null");
    }
    if (option.node.get() == this) {
      throw std::invalid_argument("arbiter: arbitrator '" + this->name() + "' cannot be its own option");
    }
    options_.push_back(std::move(option));
  }

 private:
  template <typename, typename>
  friend class Graph;
  void freeze() noexcept { frozen_ = true; }

  std::vector<OptionType> options_;
  bool frozen_ = false;
};

}  // namespace arbiter::arbitration
