#pragma once
// A fixed sequence of steps (Lauer et al. 2010): entered through the first step, advances when
// the current step's commitment ends and the next step is invocable, ends after the last step
// (docs/semantics.md, Q1-Q4).

#include "arbiter/arbitration/arbitrator.hpp"

namespace arbiter::arbitration {

template <typename Env, typename Cmd>
class SequenceArbitrator : public Arbitrator<Env, Cmd> {
 public:
  using Ptr = std::shared_ptr<SequenceArbitrator>;

  explicit SequenceArbitrator(std::string name) : Arbitrator<Env, Cmd>(std::move(name), NodeKind::Sequence) {}

  /// Appends a step. Steps take no flags: a sequence never pre-empts its current step for
  /// another one, so Interruptable would have no meaning here.
  SequenceArbitrator& addOption(std::shared_ptr<Node<Env, Cmd>> node) {
    this->addOptionChecked({std::move(node), {}, 1.0, {}});
    return *this;
  }
};

}  // namespace arbiter::arbitration
