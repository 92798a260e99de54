// I6 as a stateful test (rc::state): a reference model of the lifecycle (reference.hpp's tick:
// which nodes are in control, and the notifications L1-L3 must send) runs beside the real
// kernel over random sequences of ticks and resets; after every command the kernel's
// notifications, decision and state must be the model's, and per node gains and losses must
// alternate starting with a gain.

#include <rapidcheck/state.h>

#include "arbiter/properties/properties.hpp"
#include "arbiter/properties/reference.hpp"
#include "arbiter/properties/stateful.hpp"

namespace arbiter::properties {

namespace {

struct LifecycleModel {
  arb::GraphStructure structure;
  arb::GraphState state;
  double time = 0.0;
  std::vector<int> balance;  ///< per node: gains minus losses so far (0 or 1)
};

struct LifecycleSut {
  Harness harness;
};

using LifecycleCommand = rc::state::Command<LifecycleModel, LifecycleSut>;

void checkAlternation(const LifecycleModel& m, const std::vector<arb::LifecycleEvent>& events) {
  auto balance = m.balance;
  for (const auto& e : events) {
    auto& b = balance[static_cast<std::size_t>(e.node)];
    if (e.gained) {
      RC_ASSERT(b == 0);  // gains only after a loss (or first)
      ++b;
    } else {
      RC_ASSERT(b == 1);  // losses only after a gain
      --b;
    }
  }
}

struct TickCommand final : LifecycleCommand {
  arb::AbstractInputs inputs;
  explicit TickCommand(const LifecycleModel& m) : inputs(*genInputs(m.structure)) {}

  void apply(LifecycleModel& m) const override {
    const auto ref = referenceTick(m.structure, m.state, inputs, m.time);
    for (const auto& e : ref.events) m.balance[static_cast<std::size_t>(e.node)] += e.gained ? 1 : -1;
    m.state = ref.after;
    m.time += 1.0;
  }

  void run(const LifecycleModel& m, LifecycleSut& sut) const override {
    const auto ref = referenceTick(m.structure, m.state, inputs, m.time);
    const auto r = sut.harness.tick(inputs, m.time);
    RC_ASSERT(!r.escaped);
    RC_ASSERT(r.events == ref.events);  // arbitrators' notifications included
    checkAlternation(m, ref.events);
    RC_ASSERT(r.leaf == ref.leaf);
    if (r.command) {
      RC_ASSERT(!r.pathAfter.empty());
      RC_ASSERT(r.pathAfter.back() == r.leaf);  // the command is from a behavior in control
    }
    RC_ASSERT(sameDefinedState(r.after, ref.after));
  }

  void show(std::ostream& os) const override { os << "tick " << showInputs(inputs); }
};

struct ResetCommand final : LifecycleCommand {
  explicit ResetCommand(const LifecycleModel&) {}

  static std::vector<arb::LifecycleEvent> expected(const LifecycleModel& m) {
    std::vector<arb::LifecycleEvent> events;
    const auto path = controlPath(m.structure, m.state);
    for (auto it = path.rbegin(); it != path.rend(); ++it) events.push_back({*it, false, m.time});  // L4: L2 for the path
    return events;
  }

  void apply(LifecycleModel& m) const override {
    for (const auto& e : expected(m)) m.balance[static_cast<std::size_t>(e.node)] -= 1;
    m.state = initialState(m.structure);
    m.time += 1.0;
  }

  void run(const LifecycleModel& m, LifecycleSut& sut) const override {
    const auto events = sut.harness.reset(m.time);
    RC_ASSERT(events == expected(m));
    RC_ASSERT(sameDefinedState(sut.harness.state(), initialState(m.structure)));
  }

  void show(std::ostream& os) const override { os << "reset"; }
};

}  // namespace

void statefulLifecycle(const Scope& scope) {
  const auto s = scope.graph ? *scope.graph : *genGraphStructure(scope.shape);
  LifecycleModel model{s, initialState(s), 0.0, std::vector<int>(s.size(), 0)};
  LifecycleSut sut{Harness(s)};
  if (*rc::gen::weightedElement<bool>({{2, false}, {1, true}})) {  // start from a restored Inv state
    model.state = *genInvState(s);
    model.time = kRestoredStart;
    for (auto i : controlPath(s, model.state)) model.balance[static_cast<std::size_t>(i)] = 1;
    sut.harness.restore(model.state);
  }
  rc::state::check(model, sut,
                   rc::state::gen::execOneOfWithArgs<TickCommand, TickCommand, TickCommand, TickCommand, ResetCommand>());
}

}  // namespace arbiter::properties
