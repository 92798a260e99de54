#pragma once
// Replays run through the real kernel: a GraphStructure becomes an abstract graph whose
// behaviors read their conditions, verdict and faults from the tick's input row, and whose
// cost estimators read the cost of each option from the row's entry of that option (for a
// behavior option that is the behavior's own cost, as in arb::buildAbstract). Each tick is
// then checked against I1-I5 at run time, from the kernel's own decision trace.

#include <cstdint>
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

/// Checks one kernel tick (from the state `before`) against I1-I5 using its trace. I2's "not
/// shadowed" is a claim about the state: it is reported when F is not selected and no input
/// could have selected it from `before` (the exact analysis of shadow.hpp).
std::vector<RuntimeViolation> checkTick(const arb::GraphStructure& s, const arb::GraphState& before,
                                        const arb::DecisionTrace& trace);

struct ReplayTickResult {
  arb::DecisionTrace trace;
  arb::GraphState before;
  arb::GraphState after;
  std::vector<RuntimeViolation> violations;
};

/// Restores the replay's state (throws std::invalid_argument if it breaks G1) and runs every tick.
std::vector<ReplayTickResult> runReplay(const ReplayFile& replay);

/// A counterexample says which option each random arbitrator selects, not what its generator
/// (R1) holds. Searches generator states for the replay's initial state under which the real
/// kernel's random arbitrators select `targets[tick][node]` (-1: any) in every tick where
/// they are evaluated, and stores the first it finds in `replay.state.rng`. Returns false,
/// leaving the replay as it was, if no state is found within `attempts` per arbitrator.
bool matchRandomDraws(ReplayFile& replay, const std::vector<std::vector<std::int32_t>>& targets, int attempts = 20000);

}  // namespace arbiter::verification
