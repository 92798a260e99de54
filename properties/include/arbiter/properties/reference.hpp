#pragma once
// A reference model of docs/semantics.md over abstract graphs, written from the text alone and
// independent of graph.hpp: the values of every condition in a tick (A1-A3), and a whole
// reference tick (selection P1, Q2-Q4, R1-R3, K1-K4, state update G2, lifecycle L1-L3) that the
// properties compare the kernel with. It computes values, not call orders; which conditions S2
// computes (a set, whatever the order) is derived by reading the conditions lazily, as the rules
// read them, and compared with the kernel's trace.

#include <cstdint>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::properties {

namespace arb = arbiter::arbitration;

/// A behavior's invocation in a tick: its input, false when it throws (S3).
[[nodiscard]] bool leafInvocation(const arb::LeafInputs& v) noexcept;
/// A behavior's commitment in a tick: its input, false when it throws (S3).
[[nodiscard]] bool leafCommitment(const arb::LeafInputs& v) noexcept;
/// A behavior's acceptance (V1-V2): its command is computed and trusted or accepted.
[[nodiscard]] bool leafAccepted(const arb::NodeInfo& node, const arb::LeafInputs& v) noexcept;

/// The nodes in control according to a state (G1).
[[nodiscard]] std::vector<bool> inControl(const arb::GraphStructure& s, const arb::GraphState& state);
/// The path in control according to a state (root first).
[[nodiscard]] std::vector<std::int32_t> controlPath(const arb::GraphStructure& s, const arb::GraphState& state);

/// Values of the conditions of every node in a tick (A1-A3). `com` is only meaningful for
/// nodes in control (A2 reads it only for them); it is false for the others.
struct Conditions {
  std::vector<bool> wasActive, inv, com, committed, applicable;
};
[[nodiscard]] Conditions conditions(const arb::GraphStructure& s, const arb::GraphState& before,
                                    const arb::AbstractInputs& in);

/// Whether option `c` (a node index) is interruptable as an option of its parent (sequence
/// steps never are).
[[nodiscard]] bool interruptable(const arb::GraphStructure& s, std::int32_t c) noexcept;

/// The outcome of one reference tick.
struct ReferenceTick {
  bool decided = false;
  std::int32_t leaf = -1;
  std::vector<bool> evaluated;       ///< per node: evaluated in this tick (A6)
  std::vector<bool> accepted;        ///< per node: accepted (A6), for evaluated nodes
  std::vector<std::int32_t> selected;  ///< per arbitrator: the selected option, -1 none
  std::vector<bool> invocationComputed;  ///< per node: S2 computes its invocation in this tick
  std::vector<bool> commitmentComputed;  ///< per node: S2 computes its commitment (A2: only in control)
  std::vector<bool> verified;            ///< per behavior: its command goes to the verifier (V1, V2)
  std::vector<bool> costed;              ///< per option of a cost arbitrator: its estimator is called (K1)
  /// Per node: the contract breaches of this tick (C1-C5), from the declared contracts, the
  /// inputs and the computations above; what the trace's violations must say.
  std::vector<arb::ContractViolation> breaches;
  arb::GraphState after;
  /// Notifications in order (L1-L2), of every node; filter by kind to compare with the
  /// abstract behaviors' log.
  std::vector<arb::LifecycleEvent> events;
};
[[nodiscard]] ReferenceTick referenceTick(const arb::GraphStructure& s, const arb::GraphState& before,
                                          const arb::AbstractInputs& in, double now);

/// The reference initial state (G1): nobody in control, generators at their seeds.
[[nodiscard]] arb::GraphState initialState(const arb::GraphStructure& s);

/// One splitmix64 draw mapped to [0, 1) (R1), written from the text.
[[nodiscard]] double referenceDraw(std::uint64_t& state) noexcept;

}  // namespace arbiter::properties
