#pragma once
// A behavior block: invocation condition (can I start?), commitment condition (can I go on?)
// and command (what to do), all at an explicit time on a const environment.

#include <functional>
#include <memory>
#include <string>
#include <utility>

#include "arbiter/arbitration/node.hpp"

namespace arbiter::arbitration {

template <typename Env, typename Cmd>
class Behavior : public Node<Env, Cmd> {
 public:
  using Ptr = std::shared_ptr<Behavior>;

  explicit Behavior(std::string name, Contracts contracts = {})
      : Node<Env, Cmd>(std::move(name), NodeKind::Behavior, contracts) {}

  /// May the behavior start now? Evaluated at most once per tick (rule S1).
  virtual bool invocation(const Env& env, Time now) = 0;
  /// May the behavior, being active, go on? Evaluated at most once per tick, and only while the
  /// behavior is active (rules S1, A2).
  virtual bool commitment(const Env& env, Time now) = 0;
  /// The command for this tick. May update internal state (warm starts, caches) but never the
  /// environment. Computed at most once per tick, also for inactive behaviors whose cost is
  /// estimated (rule V1); that does not give them control.
  virtual Cmd command(const Env& env, Time now) = 0;
};

/// A behavior made of three callables: handy for tests, examples and scripted behaviors.
template <typename Env, typename Cmd>
class FunctionBehavior final : public Behavior<Env, Cmd> {
 public:
  using Condition = std::function<bool(const Env&, Time)>;
  using Command = std::function<Cmd(const Env&, Time)>;

  FunctionBehavior(std::string name, Condition invocation, Condition commitment, Command command,
                   Contracts contracts = {})
      : Behavior<Env, Cmd>(std::move(name), contracts),
        invocation_(std::move(invocation)),
        commitment_(std::move(commitment)),
        command_(std::move(command)) {}

  bool invocation(const Env& env, Time now) override { return invocation_(env, now); }
  bool commitment(const Env& env, Time now) override { return commitment_(env, now); }
  Cmd command(const Env& env, Time now) override { return command_(env, now); }

 private:
  Condition invocation_;
  Condition commitment_;
  Command command_;
};

template <typename Env, typename Cmd, typename Inv, typename Com, typename Command>
std::shared_ptr<FunctionBehavior<Env, Cmd>> makeBehavior(std::string name, Inv invocation, Com commitment,
                                                         Command command, Contracts contracts = {}) {
  return std::make_shared<FunctionBehavior<Env, Cmd>>(std::move(name), std::move(invocation),
                                                      std::move(commitment), std::move(command), contracts);
}

}  // namespace arbiter::arbitration
