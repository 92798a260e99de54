#pragma once
// Adversarial graphs of examples/graphs/ for I2 (docs/semantics.md, section 11): traps reachable
// only after some ticks, shadows nested 2 to 500 deep, near misses that must hold, and a large
// random graph with one planted defect. Each comes with its verdict, derived by hand from the
// rules, and the lint findings it must raise. The files are generated from here
// (ARBITER_UPDATE_EXAMPLES=1 build/test-bin/verification_tests rewrites them).

#include <string>
#include <vector>

#include "arbiter/verification/lint.hpp"
#include "graph_text.hpp"

namespace arbiter::test {

struct AdversarialExample {
  std::string file;
  arbitration::GraphStructure structure;
  bool shadowed = false;          ///< I2's "not shadowed" fails
  std::vector<std::string> lint;  ///< lint ids it must raise
  std::string why;
};

/// A chain `depth` levels deep below the root's first option: priority, random, sequence in
/// turn, each with one behavior after the chain, ending in `end`.
inline arbitration::GraphStructure chainGraph(int depth, const std::string& end) {
  std::string text = end;
  for (int k = depth; k-- > 0;) {
    const char kind = "PRS"[k % 3];
    text = std::string(1, kind) + ":L" + std::to_string(k) + "(" + text + ", b" + std::to_string(k) + ")";
  }
  return graph("P:Root(~Cruise, " + text + ", SafeStop!)");
}

inline std::vector<AdversarialExample> adversarialExamples() {
  return {
      {"trap-after-two-ticks.json",
       graph("P:AutomatedDriving(~ParkNearGoal, S:MergeIntoLane(ApproachGap, IndicateIntention, "
             "P:Merge(MergeIntoGap, HoldLane!)), SafeStop!)"),
       true, {"L002"},
       "entered, then advanced twice: at its third step the sequence's commitment holds (HoldLane is applicable, "
       "A2), so it stays (Q3) and Merge decides; before that a committed rejected step aborts it (Q4)"},
      {"trap-never-commits.json", graph("P:Root(~Cruise, S:Park(Approach{never}, Hold!), SafeStop!)"), true, {"L002"},
       "after one tick at Approach, which never commits, the next step Hold is invocable, so the sequence is "
       "committed and advances to Hold (A2, Q3)"},
      {"shadow-nested-2.json", graph("P:Root(~Cruise, P:Outer(Lane, R:Inner(Left, Stay!)), SafeStop!)"), true, {"L002"},
       "Inner redraws until Stay (R3), Outer takes Inner (P1): both always decide"},
      {"shadow-random-redraw.json", graph("P:Root(~Cruise, R:Explore(Left, Right, Stay!), SafeStop!)"), true, {"L002"},
       "a random arbitrator with a last resort always decides (R3)"},
      {"shadow-finite-cost.json", graph("P:Root(~Cruise, C:Urban[finite](FollowLane, StandStill!), SafeStop!)"), true,
       {"L002"}, "with finite costs (C5) StandStill is always costed (K1), so Urban always decides"},
      {"shadow-held-in-cost.json", graph("P:Root(~Cruise, C:Urban(P:Lane(Follow, Hold!), Change), SafeStop!)"), true,
       {"L002"}, "once Lane is active it is committed (Hold applicable, A2) and held (A4): no cost is asked"},
      {"shadow-chain-500.json", chainGraph(500, "LR!"), true, {"L002"},
       "500 levels of priority, random and sequence over a last resort: each level is sure to decide from the "
       "initial state"},
      {"near-miss-sequence-abort.json", graph("P:Root(~Cruise, S:Overtake(Pass, Return!), SafeStop!)"), false, {},
       "at Pass, Pass committed and rejected aborts the sequence (Q4); at Return, not committed, it is re-entered "
       "through Pass, which may fail"},
      {"near-miss-nan-cost.json", graph("P:Root(~Cruise, C:Urban(FollowLane, StandStill!), SafeStop!)"), false,
       {"L008"}, "StandStill's estimate may be NaN (K2): costs are inputs; with finite costs it would shadow SafeStop"},
      {"near-miss-dwell.json", graph("P:Root(~Cruise, C:Urban[d=2](FollowLane, StandStill!), SafeStop!)"), false,
       {"L008"}, "a later tick ends the dwell (K4); then StandStill's estimate may be NaN"},
      {"near-miss-interruptable-in-cost.json", graph("P:Root(~Cruise, C:Urban(~P:Lane(Follow, Hold!), Change), SafeStop!)"),
       false, {"L008"}, "Lane is interruptable: not held, so its estimate may be NaN"},
      {"near-miss-contract.json", graph("P:Root(~Cruise, P:Safe(Brake{inv,trusted}), SafeStop!)"), false, {},
       "Brake is no last resort: it may throw (no noThrow)"},
      {"near-miss-chain-500.json", chainGraph(500, "LR{inv,trusted}"), false, {},
       "the same 500 levels over a behavior that may throw: every level can fail"},
      {"planted-400.json", verification::plantedStructure(400, 1), true, {"L002"},
       "a random graph of 400 behaviors with a chain planted as the root's first option (export --example planted:400)"},
  };
}

}  // namespace arbiter::test
