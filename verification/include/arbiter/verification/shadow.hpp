#pragma once
// I2's "not shadowed" clause, decided exactly (docs/semantics.md, section 11): for every state
// satisfying Inv there are inputs for which the fallback F is selected. One definition of "sure
// to decide" for lint, the SMT engine and the run-time check of replays.
//
// The inputs of a tick are independent per behavior and per cost option, so what a node can be
// in a tick is a set of outcomes: tuples (invocable, committed, accepted, yields F) that some
// admissible input gives it. A node's set follows from its options' sets by its scheme's rule;
// the root's set says whether F can be selected. The time is an input too: any outcome of a
// tick in which a dwell time (K4) runs is also an outcome of a tick after every dwell ended
// (the costs can make the dwelling option win), so the analysis lets every dwell end. Draws
// are part of the state (the generator state): a random arbitrator on the way to F must select
// F's branch whatever it draws.
//
// States come in classes: the initial state (nothing in control), and for every behavior b the
// states in which the path from the root to b is in control (G1). States of one class differ
// only in `since`, which matters only through dwell times, so each class is decided as a whole.
// The analysis is linear in the graph (per node, the distinct outcome sets of its states).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::verification {

namespace arb = arbiter::arbitration;

/// One outcome of a node in one tick, as its parent reads it (A1-A3, A6): a tuple of bits.
/// `kYieldsF`: the node is accepted and its selected path ends at the fallback (for a random
/// arbitrator: whatever it draws).
enum OutcomeBit : std::uint8_t { kInvocable = 1, kCommitted = 2, kAccepted = 4, kYieldsF = 8 };
/// A set of outcomes: bit t set when the tuple t is possible.
using Outcomes = std::uint16_t;

/// A class of states of I2's quantifier: `leaf` -1 is the initial state (nothing in control);
/// otherwise the path from the root to the behavior `leaf` is in control.
struct StateClass {
  std::int32_t leaf = -1;
  friend bool operator==(const StateClass&, const StateClass&) = default;
};

/// Every class: the initial state first, then one per behavior in pre-order.
std::vector<StateClass> stateClasses(const arb::GraphStructure& structure);

/// One concrete tick: the inputs of every behavior and cost option, and the time.
struct TickInputs {
  arb::AbstractInputs inputs;  ///< behaviors: conditions, verdict, fault; options of cost arbitrators: cost
  double time = 0.0;
};

struct ShadowVerdict {
  std::int32_t fallback = -1;
  std::size_t classes = 0;  ///< state classes decided: 1 + the number of behaviors
  bool shadowed = false;
  StateClass at;            ///< when shadowed: a class from which no inputs select F (the initial state first)
  /// When shadowed: a root option sure to decide from `at` (applicable and accepted for every
  /// admissible input), -1 when no single option is (then `why` says what keeps F out).
  std::int32_t decidedBy = -1;
  std::string why;          ///< in words
};

class ShadowAnalysis {
 public:
  /// Decides every state class. `fallback` is fallbackOf(structure); -1: F is never selected.
  /// Throws std::invalid_argument on an invalid structure.
  ShadowAnalysis(const arb::GraphStructure& structure, std::int32_t fallback);

  [[nodiscard]] const ShadowVerdict& verdict() const noexcept { return verdict_; }

  /// The outcomes of `node` in a state of the class (`node` inactive there, or on its path).
  [[nodiscard]] Outcomes outcomes(std::int32_t node, StateClass state) const;
  /// Applicable and accepted for every admissible input, from the class.
  [[nodiscard]] bool sureToDecide(std::int32_t node, StateClass state) const;
  /// Sure to decide from every state of the graph (the initial one and every active path below it).
  [[nodiscard]] bool sureInEveryState(std::int32_t node) const;
  /// Some input selects F from the class, whatever the random arbitrators draw.
  [[nodiscard]] bool canSelectFallback(StateClass state) const;

  /// Inputs (and a time after every dwell time ended) that select F from the class, for every
  /// draw; std::nullopt when the class is shadowed.
  [[nodiscard]] std::optional<TickInputs> witness(StateClass state) const;
  /// Inputs under which every root option that can fail from the class fails, and F's branch
  /// selects F if it can: the tick a counterexample replays.
  [[nodiscard]] TickInputs hostile(StateClass state) const;

  /// A state of the class: the path in control, every `since` 0, generators at their seeds.
  [[nodiscard]] arb::GraphState stateOf(StateClass state) const;
  /// The class of a state satisfying Inv.
  [[nodiscard]] StateClass classOf(const arb::GraphState& state) const;
  /// The nodes in control in the class, root first (empty for the initial state).
  [[nodiscard]] std::vector<std::int32_t> pathOf(StateClass state) const;
  /// "the initial state" or "the state in which 'A' > 'B' > 'b' is in control".
  [[nodiscard]] std::string describe(StateClass state) const;

 private:
  struct Entry {
    Outcomes mask = 0;
    std::int32_t option = -1;  ///< the active option (arbitrators), -1 for a behavior
    std::int32_t childEntry = -1;
  };
  [[nodiscard]] std::vector<Outcomes> pathMasks(StateClass state) const;  // per node on the path (by node index)
  [[nodiscard]] Outcomes activeMask(std::int32_t node, std::int32_t option, Outcomes child) const;
  void realize(std::int32_t node, std::uint8_t target, const std::vector<Outcomes>& path, const std::vector<char>& onPath,
               TickInputs& out) const;
  [[nodiscard]] bool onPathOf(std::int32_t node, StateClass state) const;
  [[nodiscard]] std::vector<char> onPathFlags(StateClass state) const;
  void decide();

  const arb::GraphStructure& s_;
  std::int32_t fallback_;
  std::vector<Outcomes> idle_;                   // per node: outcomes when not in control
  std::vector<std::vector<Outcomes>> prefix_;    // per arbitrator: element sets of options [0, j)
  std::vector<std::vector<Outcomes>> suffix_;    // per arbitrator: element sets of options [j, k)
  std::vector<std::vector<Entry>> active_;       // per node: distinct outcome sets of its active states
  ShadowVerdict verdict_;
};

}  // namespace arbiter::verification
