#pragma once
// RapidCheck generators over the kernel's abstract graphs (arbitration/abstract.hpp): random
// graph structures (GraphStructure), per-tick input rows (AbstractInputs) that script every
// behavior's invocation, commitment, verdict, cost and faults, tables of such rows, and graph
// states satisfying the structural invariant Inv of docs/semantics.md (G1).
//
// Everything shrinks towards small, boring values: fewer nodes, behaviors instead of
// arbitrators, no flags, zero costs, false conditions, accepted commands, no faults, fewer
// ticks. So a counterexample comes out as the few nodes and ticks that matter. Every type has a
// compact showValue (and operator<<) so RapidCheck prints counterexamples readably.

#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <rapidcheck.h>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::properties {

namespace arb = arbiter::arbitration;

/// Shape of the random graphs. The generation size of RapidCheck scales the widths (small
/// graphs first); maxNodes caps the total (deeper options beyond it are dropped).
struct ShapeConfig {
  int maxDepth = 5;          ///< depth of the deepest node, the root has depth 0
  int maxWidth = 8;          ///< options per arbitrator
  bool allowRandom = true;   ///< random arbitrators
  bool allowFaults = true;   ///< genInputs: scripted exceptions (S3) in behaviors not declared noThrow
  bool allowCost = true;     ///< cost arbitrators
  bool allowSequence = true; ///< sequence arbitrators
  bool allowContracts = true;  ///< behaviors declare random contracts (C1-C4)
  bool allowEmpty = true;    ///< arbitrators without options
  /// Well-formed (section 11): the root is a priority arbitrator whose last option is a last
  /// resort behavior "SafeStop" (alwaysInvocable, trusted, noThrow).
  bool wellFormed = false;
  int maxNodes = 40;
  /// Per mille chance that a non-root node at depth 1 is an arbitrator (it falls with depth).
  int branchPerMille = 400;
};

/// How genInputs fills a row.
struct InputConfig {
  bool allowFaults = true;        ///< scripted exceptions in behaviors not declared noThrow
  bool breakContracts = false;    ///< ignore declared contracts (to exercise the monitors, C1-C4)
  bool allowSpecialCosts = true;  ///< +-infinity and NaN costs (K2)
};

/// Random graph structures, valid per arbitration::validateStructure: all four arbitrator
/// kinds, random Interruptable flags (not on sequence steps), weights, hysteresis, dwell times,
/// seeds and behavior contracts. Node names: P<i> priority, S<i> sequence, R<i> random,
/// C<i> cost, b<i> behavior, where <i> is the node index; the fallback is "SafeStop".
rc::Gen<arb::GraphStructure> genGraphStructure(ShapeConfig config = {});

/// One tick's inputs for `structure`: an entry per node (arbitrators' entries stay default).
/// Declared contracts are respected unless config.breakContracts.
rc::Gen<arb::AbstractInputs> genInputs(const arb::GraphStructure& structure, InputConfig config = {});
rc::Gen<arb::AbstractInputs> genInputs(const arb::GraphStructure& structure, const ShapeConfig& shape);

/// Any state satisfying Inv (G1) for `structure`: the root in control or not, an active path
/// from the root to a behavior, activeSince in [0, kRestoredStart] for the arbitrators on it (0
/// elsewhere, G1), random generator states.
rc::Gen<arb::GraphState> genInvState(const arb::GraphStructure& structure);

/// Tables of 1..maxTicks rows of genInputs.
rc::Gen<std::vector<arb::AbstractInputs>> genTicks(const arb::GraphStructure& structure, int maxTicks,
                                                  InputConfig config = {});

/// Time of tick `k` (0-based) of a table started at `start`: one second apart, so dwell
/// times (K4) compare exactly.
constexpr double tickTime(std::size_t k, double start = 0.0) noexcept { return start + static_cast<double>(k); }
/// Tables run after restoring a genInvState state start at this time (>= every activeSince).
inline constexpr double kRestoredStart = 10.0;

/// Helpers for the generators' users.
[[nodiscard]] bool isLastResort(const arb::NodeInfo& node) noexcept;
/// Root is a priority arbitrator whose last option is a last-resort behavior.
[[nodiscard]] bool isWellFormed(const arb::GraphStructure& structure) noexcept;
/// Makes every declared contract true of `inputs` (alwaysInvocable: invocable; neverCommits:
/// not committing; noThrow: no fault).
void enforceContracts(const arb::GraphStructure& structure, arb::AbstractInputs& inputs) noexcept;

/// Compact text forms (also used by showValue and operator<<).
std::string showStructure(const arb::GraphStructure& structure);
std::string showInputs(const arb::AbstractInputs& inputs);
std::string showTicks(const std::vector<arb::AbstractInputs>& ticks);
std::string showState(const arb::GraphState& state);

}  // namespace arbiter::properties

// RapidCheck finds showValue by argument-dependent lookup, so the overloads live in the
// namespace of the kernel's types (declared here, outside the kernel's own headers).
namespace arbiter::arbitration {

void showValue(const GraphStructure& structure, std::ostream& os);
void showValue(const AbstractInputs& inputs, std::ostream& os);
void showValue(const std::vector<AbstractInputs>& ticks, std::ostream& os);
void showValue(const GraphState& state, std::ostream& os);
void showValue(const LeafInputs& leaf, std::ostream& os);

std::ostream& operator<<(std::ostream& os, const GraphStructure& structure);
std::ostream& operator<<(std::ostream& os, const AbstractInputs& inputs);
std::ostream& operator<<(std::ostream& os, const std::vector<AbstractInputs>& ticks);
std::ostream& operator<<(std::ostream& os, const GraphState& state);
std::ostream& operator<<(std::ostream& os, const LeafInputs& leaf);

}  // namespace arbiter::arbitration
