#pragma once
// The kernel's run-time checks in closed loop. Every tick of the real driving graph is checked:
//   - I1-I5 by verification::checkTick, the same check replays of counterexamples use, with
//     each behavior's inputs (conditions, verdict, cost, fault) read back from the tick's
//     decision trace; conditions the kernel did not ask count as false, which never makes a
//     selected option look inactive;
//   - I6 (lifecycle) by a monitor across ticks: gain and lose control alternate per node, the
//     trace's activeBefore agrees with the last tick's activeAfter, and the command handed out is
//     the command of a behavior in control;
//   - contract breaches (C1-C4) as the kernel records them in the trace.

#include <string>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"
#include "arbiter/verification/replay.hpp"

namespace arbiter::simulation {

class RuntimeChecks {
 public:
  explicit RuntimeChecks(arbitration::GraphStructure structure);

  /// The violations of one tick that started from `before` (the graph's state before the tick).
  std::vector<verification::RuntimeViolation> check(const arbitration::GraphState& before,
                                                    const arbitration::DecisionTrace& trace);
  /// The abstract inputs of a real tick, from its trace (see above).
  static arbitration::AbstractInputs inputsFrom(const arbitration::GraphStructure& structure,
                                                const arbitration::DecisionTrace& trace);
  const arbitration::GraphStructure& structure() const { return structure_; }

 private:
  arbitration::GraphStructure structure_;
  std::vector<bool> inControl_;
};

}  // namespace arbiter::simulation
