#pragma once
// Highest priority first: the first applicable option (in the order added) whose command is
// accepted wins, unless the active option is held by its commitment (docs/semantics.md, P1).

#include "arbiter/arbitration/arbitrator.hpp"

namespace arbiter::arbitration {

template <typename Env, typename Cmd>
class PriorityArbitrator : public Arbitrator<Env, Cmd> {
 public:
  using Ptr = std::shared_ptr<PriorityArbitrator>;

  explicit PriorityArbitrator(std::string name) : Arbitrator<Env, Cmd>(std::move(name), NodeKind::Priority) {}

  /// Adds an option with lower priority than every option added before.
  PriorityArbitrator& addOption(std::shared_ptr<Node<Env, Cmd>> node, OptionFlags flags = {}) {
    this->addOptionChecked({std::move(node), flags, 1.0, {}});
    return *this;
  }
};

}  // namespace arbiter::arbitration
