#pragma once
// The decision trace of one tick: for every node, what its conditions said, what became of its
// command (verdict, reason, cost, exception), whether it was active before and after, and why
// each arbitrator chose what it chose. Plain data, no templates: printing (print.hpp) and
// serialization (verification module) live outside.

#include <cstddef>
#include <cstdint>
#include <iterator>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/contracts.hpp"
#include "arbiter/arbitration/fixed_string.hpp"
#include "arbiter/arbitration/node.hpp"
#include "arbiter/arbitration/time.hpp"

namespace arbiter::arbitration {

/// A condition's value in this tick: not asked (lazy evaluation, rule S2), false or true.
/// A condition that threw counts as false; the record keeps the exception text.
enum class Truth : std::uint8_t { NotEvaluated, False, True };

/// What became of a node's evaluation in this tick (rule V1-V3, K2, D2).
enum class Outcome : std::uint8_t {
  NotEvaluated,   ///< not tried this tick
  Accepted,       ///< leaf: command accepted (or trusted); arbitrator: it selected an option
  Rejected,       ///< leaf: the verifier rejected the command
  CommandThrew,   ///< leaf: command() threw
  VerifierThrew,  ///< leaf: the verifier threw on its command
  CostFailed,     ///< accepted, but its cost estimate threw or was NaN, so the cost arbitrator dropped it
  NoDecision,     ///< arbitrator: no option applicable and accepted
};

/// Why an arbitrator selected the option it selected (rules A3, P1, Q2-Q3, R2, K3-K4).
enum class Selection : std::uint8_t {
  None,              ///< nothing selected
  Held,              ///< active, committed and not interruptable: kept (A3)
  Dwell,             ///< cost: active for less than the minimum dwell time (K4)
  FirstApplicable,   ///< priority: first applicable accepted option (P1)
  LowestCost,        ///< cost: lowest effective cost among applicable accepted options (K3)
  RandomDraw,        ///< random: weighted draw among applicable options (R2)
  SequenceEnter,     ///< sequence: entered (or re-entered) through its first step (Q2)
  SequenceContinue,  ///< sequence: current step still committed (Q3)
  SequenceAdvance,   ///< sequence: current step's commitment ended, next step invocable (Q3)
};

std::string_view toString(Truth value) noexcept;
std::string_view toString(Outcome value) noexcept;

/// What each Selection is called in traces, by enum value.
inline constexpr std::string_view kSelectionText[] = {
    "none",
    "held (committed, not interruptable)",
    "held (minimum dwell time)",
    "first applicable",
    "lowest cost",
    "random draw",
    "sequence entered",
    "sequence step continues",
    "sequence advanced",
};

constexpr std::string_view toString(Selection value) noexcept {
  const auto k = static_cast<std::size_t>(value);
  return k < std::size(kSelectionText) ? kSelectionText[k] : std::string_view("?");
}

struct NodeRecord {
  // The small fields first and together: clear() then costs a few stores.
  Truth invocation = Truth::NotEvaluated;
  Truth commitment = Truth::NotEvaluated;
  Outcome outcome = Outcome::NotEvaluated;
  bool hasCost = false;
  bool activeBefore = false;   ///< in control before the tick
  bool activeAfter = false;    ///< in control after the tick
  bool gainedControl = false;  ///< gainControl was called in this tick
  bool lostControl = false;    ///< loseControl was called in this tick
  Selection selection = Selection::None;  ///< arbitrators: why `selectedOption` won
  ContractViolation violations = ContractViolation::None;  ///< breaches seen this tick (C1-C4)
  std::int32_t selectedOption = -1;       ///< arbitrators: index of the selected option, -1 none
  double cost = 0.0;           ///< as estimated (cost arbitrator options only)
  double effectiveCost = 0.0;  ///< cost minus the hysteresis margin for the active option (K3)
  Reason reason;            ///< the verifier's reason, or why the node failed
  ExceptionText exception;  ///< the text of the last exception this node's calls threw

  /// Back to the state of a new tick. Cheaper than assigning NodeRecord{}: the text buffers are
  /// emptied, not overwritten (this runs for every node the last traced tick wrote).
  void clear(bool inControlBefore) noexcept {
    invocation = commitment = Truth::NotEvaluated;
    outcome = Outcome::NotEvaluated;
    hasCost = false;
    activeBefore = inControlBefore;
    activeAfter = gainedControl = lostControl = false;
    selection = Selection::None;
    violations = ContractViolation::None;
    selectedOption = -1;
    cost = effectiveCost = 0.0;
    reason.clear();
    exception.clear();
  }

  /// True when this node's evaluation failed (rejected, threw, cost failed, no decision).
  [[nodiscard]] bool failed() const noexcept {
    return outcome != Outcome::NotEvaluated && outcome != Outcome::Accepted;
  }
};

/// Static description of one node of a graph, in pre-order (index 0 is the root).
struct NodeInfo {
  std::string name;
  NodeKind kind = NodeKind::Behavior;
  std::int32_t parent = -1;         ///< -1 for the root
  std::int32_t indexInParent = -1;  ///< position among the parent's options
  std::int32_t depth = 0;
  std::vector<std::int32_t> children;  ///< node indices of the options, in option order
  OptionFlags flags;                   ///< flags of this node as an option of its parent
  double weight = 1.0;                 ///< weight as an option of a random parent
  Contracts contracts;
  double hysteresis = 0.0;    ///< cost arbitrators
  double minDwell = 0.0;      ///< cost arbitrators, seconds
  std::uint64_t seed = 0;     ///< random arbitrators
  bool finiteCost = false;    ///< cost arbitrators: the declared contract C5 of their estimators
};

using GraphStructure = std::vector<NodeInfo>;

struct DecisionTrace {
  std::uint64_t tick = 0;  ///< 1 for the first tick of a graph (or after reset)
  Time time{0.0};
  bool decided = false;              ///< a command was handed out
  std::int32_t selectedLeaf = -1;    ///< node index of the behavior whose command was handed out
  Reason summary;                    ///< one line: what was chosen, or why there is no decision
  std::vector<NodeRecord> nodes;     ///< by node index (see GraphStructure)

  /// Nodes whose declared contracts were breached in this tick.
  [[nodiscard]] bool anyContractViolation() const noexcept {
    for (const auto& n : nodes) {
      if (n.violations != ContractViolation::None) return true;
    }
    return false;
  }
};

}  // namespace arbiter::arbitration
