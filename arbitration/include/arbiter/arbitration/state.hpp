#pragma once
// The persistent state of a graph between ticks, as plain data: which option each arbitrator
// has active, since when, and each random arbitrator's generator. Exposed so that replays and
// conformance checks can start a tick from any state that satisfies the structural invariant
// (docs/semantics.md, G1).

#include <cstdint>
#include <vector>

namespace arbiter::arbitration {

struct GraphState {
  bool rootInControl = false;             ///< the last tick handed out a command
  std::vector<std::int32_t> activeOption;  ///< per node index: the active option's index, or -1
  std::vector<double> activeSince;         ///< per node index: seconds; when the active option became active
  std::vector<std::uint64_t> rng;          ///< per node index: generator state (random arbitrators)
  std::uint64_t tick = 0;                  ///< ticks run so far

  friend bool operator==(const GraphState&, const GraphState&) = default;
};

}  // namespace arbiter::arbitration
