#pragma once
// Replays run through the real kernel: a GraphStructure becomes an abstract graph whose
// behaviors read their conditions, verdict and faults from the tick's input row, and whose
// cost estimators read the cost of each option from the row's entry of that option (for a
// behavior option that is the behavior's own cost, as in arb::buildAbstract). Each tick is
// then checked against I1-I5 at run time, from the kernel's own decision trace.

#include <memory>
#include <string>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/verification/format.hpp"

namespace arbiter::verification {

namespace arb = arbiter::arbitration;

/// The abstract graph of a replay (see above).
std::shared_ptr<arb::Node<arb::AbstractInputs, arb::AbstractCommand>> buildReplayGraph(const arb::GraphStructure& s);

struct RuntimeViolation {
  std::string invariant;  ///< "I1" ... "I5"
  std::string message;
};

/// Checks one kernel tick (from `before`, with `inputs`) against I1-I5 using its trace.
std::vector<RuntimeViolation> checkTick(const arb::GraphStructure& s, const arb::GraphState& before,
                                        const arb::AbstractInputs& inputs, const arb::DecisionTrace& trace);

struct ReplayTickResult {
  arb::DecisionTrace trace;
  arb::GraphState before;
  arb::GraphState after;
  std::vector<RuntimeViolation> violations;
};

/// Restores the replay's state (throws std::invalid_argument if it breaks G1) and runs every tick.
std::vector<ReplayTickResult> runReplay(const ReplayFile& replay);

}  // namespace arbiter::verification
