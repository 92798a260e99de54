#pragma once
// I2's "there are inputs for which F is selected" (docs/semantics.md, section 11), decided by
// brute force through the real kernel: from one state, every valuation of what the tick reads
// (conditions, verdicts and faults allowed by the contracts, cost estimates including NaN
// unless the cost arbitrator declares finiteCost, and the tick's time) is tried until one
// selects the fallback. Values are chosen lazily, only when the kernel asks for them, so the
// search enumerates exactly the distinct ticks. Independent of verification/: the SMT verdict
// and lint are tested against it.
//
// Finite grids cover every outcome: costs 0, S, 2S, ... (S = 2h + 1) realize every order of the
// costed options of an arbitrator with hysteresis h; times just before and just after each
// running dwell time's end realize every set of running dwell times. Draws come from the
// state's generators (the search answers for that state; I2 quantifies over generator states).

#include <cstddef>
#include <cstdint>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::properties {

namespace arb = arbiter::arbitration;

struct FallbackSearch {
  enum class Result : std::uint8_t { Found, NoInputs, TooLarge } result = Result::NoInputs;
  std::size_t ticks = 0;      ///< kernel ticks run
  arb::AbstractInputs inputs; ///< when found: behaviors' conditions, verdict, fault; cost options' cost
  double time = 0.0;          ///< when found
};

/// Searches from `state` (must satisfy Inv) for inputs under which the kernel selects the
/// behavior `fallback`; gives up after `budget` ticks (Result::TooLarge).
FallbackSearch searchFallbackInputs(const arb::GraphStructure& structure, const arb::GraphState& state,
                                    std::int32_t fallback, std::size_t budget = 200000);

}  // namespace arbiter::properties
