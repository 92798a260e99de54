#pragma once
// Runs the real kernel on an abstract graph over a tick table and records, per tick, everything
// the properties look at: the state before and after, the decision, the trace, the lifecycle
// notifications and the call counters of every behavior. An exception escaping a tick is
// recorded (it must never happen, S3/D2), not propagated.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::properties {

namespace arb = arbiter::arbitration;

struct TickRecord {
  double time = 0.0;
  arb::AbstractInputs inputs;
  arb::GraphState before;
  arb::GraphState after;
  bool escaped = false;  ///< an exception left Graph::tick
  std::string escapedWhat;
  std::optional<arb::AbstractCommand> command;
  std::int32_t leaf = -1;
  std::string reason;
  arb::DecisionTrace trace;
  std::vector<arb::LifecycleEvent> events;  ///< notifications of every node (behaviors and arbitrators) in this tick, in order
  std::vector<arb::CallCounts> calls;       ///< per node: calls into the behavior, the verifier on its command and its option's estimator, in this tick
  std::vector<std::int32_t> pathAfter;      ///< Graph::activePath() after the tick
};

struct HarnessOptions {
  /// The verifier throws instead of rejecting (V3).
  bool verifierThrows = false;
  /// Build the graph without the monitored contracts (alwaysInvocable, neverCommits, noThrow;
  /// trusted stays, it is a permission that changes verification, V2).
  bool stripContracts = false;
};

class Harness {
 public:
  explicit Harness(arb::GraphStructure structure, HarnessOptions options = {});

  TickRecord tick(const arb::AbstractInputs& inputs, double time);
  /// Graph::reset; returns the notifications it caused.
  std::vector<arb::LifecycleEvent> reset(double time);
  void restore(const arb::GraphState& state) { graph_->restore(state); }
  [[nodiscard]] arb::GraphState state() const { return graph_->state(); }
  [[nodiscard]] const arb::GraphStructure& structure() const noexcept { return structure_; }
  [[nodiscard]] arb::AbstractGraph& graph() noexcept { return *graph_; }

 private:
  arb::GraphStructure structure_;
  std::shared_ptr<std::vector<arb::LifecycleEvent>> log_;
  std::vector<arb::AbstractBehavior*> behaviors_;  // owned by the graph
  std::shared_ptr<std::vector<arb::CallCounts>> counts_ = std::make_shared<std::vector<arb::CallCounts>>();  // verifier, estimators
  std::unique_ptr<arb::AbstractGraph> graph_;
};

struct RunOptions {
  std::optional<arb::GraphState> start;  ///< restored before the first tick
  double startTime = 0.0;                ///< time of the first tick; tick k at startTime + k
  std::vector<double> times;             ///< when given, the time of each tick (may go back or repeat)
  HarnessOptions harness;
};

struct Run {
  arb::GraphStructure structure;
  std::vector<TickRecord> ticks;
};

/// Runs `table` on a fresh abstract graph over `structure` (stops after a tick that let an
/// exception escape).
Run runTable(const arb::GraphStructure& structure, const std::vector<arb::AbstractInputs>& table,
             const RunOptions& options = {});

/// The state's fields the semantics defines (G1): everything except activeSince of nodes
/// without an active option.
[[nodiscard]] bool sameDefinedState(const arb::GraphState& a, const arb::GraphState& b) noexcept;

/// Equality of two commands; NaN costs compare equal.
[[nodiscard]] bool sameCommand(const std::optional<arb::AbstractCommand>& a,
                               const std::optional<arb::AbstractCommand>& b) noexcept;

/// Field-by-field equality of two tick records' observable results (decision, trace, state,
/// notifications); empty when equal, else what differs.
[[nodiscard]] std::string differences(const TickRecord& a, const TickRecord& b);

}  // namespace arbiter::properties
