#pragma once
// Promela model of an arbitration graph under docs/semantics.md, for the SPIN model checker.
//
// One tick of the kernel is one `atomic` block of straight-line code generated per node (no
// interpreter): conditions, verdicts and dwell clocks are inputs chosen lazily, only when the
// tick's logic reads them, and held fixed for the rest of the tick (S1, S2). Cost and random
// choices are free choices among the accepted applicable candidates: with free costs and
// positive weights every candidate can win a tick, so this is exact per tick (docs/verification.md).
// At the end of a tick the model computes one flag per property and prints one
// machine-readable line per tick, so a trail replays into a trace of the real kernel.

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"
#include "arbiter/verification/format.hpp"

namespace arbiter::verification {

/// A property of the Promela model, checked as one LTL formula.
struct PromelaProperty {
  std::string name;         ///< LTL block name, e.g. "I3_commitment"
  std::string invariant;    ///< the invariant of docs/semantics.md it checks (I1 ... I5)
  std::string description;  ///< what it says, in words
  bool expectViolation = false;  ///< true for witnesses: SPIN must find a run (e.g. fallback reachable)
};

struct PromelaOptions {
  /// Replace every option of the root by a free behavior that respects the option's declared
  /// contracts, and let the context drop the root's state between ticks (compositional mode:
  /// the model of one arbitrator in any context).
  bool freeOptions = false;
  /// Check I1 and I2 (they concern the root of the whole graph: off for the compositional
  /// model of an arbitrator below the root).
  bool checkRootInvariants = true;
  /// When set, inputs are not chosen but read from this table, one row per tick, and the
  /// model runs for that many ticks (for simulation and conformance). Costs are then compared
  /// exactly (fixed point, 1e-6) instead of chosen freely. Random arbitrators stay free.
  std::optional<std::vector<arbitration::AbstractInputs>> table;
  /// The state the model starts from (default: the initial state, nothing in control).
  std::optional<arbitration::GraphState> initialState;
  /// A title for the header comment.
  std::string title;
};

struct PromelaModel {
  std::string text;                          ///< the .pml file
  std::vector<PromelaProperty> properties;   ///< the LTL blocks it contains, in order
  arbitration::GraphStructure structure;     ///< the graph the model is of (after freeOptions)
};

/// The structure of one arbitrator's compositional model: `arbitrator` as root with every
/// option replaced by a behavior carrying the option's flags, weight and contracts (an option
/// that is itself an arbitrator gets the contracts its structure guarantees, see
/// guaranteedContracts). Throws std::invalid_argument if `arbitrator` is a behavior.
arbitration::GraphStructure isolateArbitrator(const arbitration::GraphStructure& structure, std::int32_t arbitrator);

/// Contracts a sub-graph guarantees by its structure alone: always invocable if (priority,
/// cost, random) some option is, or (sequence) its first step is; no other contract is derived
/// for an arbitrator (in particular never neverCommits: its commitment is "some option
/// applicable", A2, which an invocable option makes true).
arbitration::Contracts guaranteedContracts(const arbitration::GraphStructure& structure, std::int32_t node);

/// Generates the model. Throws std::invalid_argument for an invalid structure.
PromelaModel toPromela(const arbitration::GraphStructure& structure, const PromelaOptions& options = {});

/// One tick as the model printed it: the state before, the inputs it read, the decision.
struct ModelTick {
  arbitration::GraphState before;            ///< activeOption and rootInControl (no times, no rng)
  std::vector<arbitration::LeafInputs> inputs;  ///< by node index; values not read stay false
  std::vector<std::int32_t> selected;        ///< per arbitrator: the option selected in the tick, -1 none
  std::vector<bool> evaluated;               ///< per node: was evaluated in the tick
  bool dwellRunning = false;
  std::vector<bool> dwell;                   ///< per node: the dwell input of cost arbitrators
  bool contextDropped = false;               ///< compositional mode: the context reset the root after the tick
  std::int32_t winner = -1;                  ///< behavior whose command was handed out, -1 none
};

/// Parses the ARBITER lines the model prints (from `spin -t` or a simulation run).
/// Throws std::invalid_argument on a malformed line, naming it.
std::vector<ModelTick> parseModelOutput(const std::string& output, const arbitration::GraphStructure& structure);

/// Turns model ticks into inputs for the real kernel: the conditions and verdicts as read, and
/// costs chosen so that every cost arbitrator of the tick picks what the model picked (solved
/// as difference constraints). Returns std::nullopt if no such costs exist.
std::optional<std::vector<arbitration::AbstractInputs>> kernelInputsFor(const std::vector<ModelTick>& ticks,
                                                                       const arbitration::GraphStructure& structure);

}  // namespace arbiter::verification

namespace arbiter::verification {

/// The verdict of SPIN on one property of a model.
struct SpinResult {
  std::string property;
  std::string invariant;
  bool expectViolation = false;
  bool violated = false;         ///< pan reported errors (its exit code is 0 either way)
  bool passed = false;           ///< violated == expectViolation
  std::uint64_t states = 0;      ///< states stored
  std::uint64_t transitions = 0;
  double memoryMb = 0.0;         ///< pan's total actual memory usage
  double seconds = 0.0;          ///< wall time of pan for this property
  std::vector<ModelTick> trail;  ///< the run SPIN found, when violated
  std::string error;             ///< set when SPIN itself could not run; then passed is false
  /// Checked in one search with the other invariants (the claim `all_invariants` held); the
  /// figures are that search's.
  bool checkedTogether = false;
  /// pan's search was cut short by its depth limit (-m): what it did not find may still be
  /// there, so a property without a violation is "bounded", never "holds" (passed is false).
  bool bounded = false;
};

struct SpinOptions {
  SpinOptions() = default;
  SpinOptions(std::string dir, int timeout = 300, int bits = 20)  // NOLINT: {dir, timeout, bits}
      : workDir(std::move(dir)), timeoutSeconds(timeout), hashBits(bits) {}

  std::string workDir;       ///< where model.pml, pan and trails are written (created)
  int timeoutSeconds = 300;  ///< per pan run
  int hashBits = 20;         ///< pan -w
  int maxDepth = 1000000;    ///< pan -m (steps of the search; a tick is a few)
  /// Called with one line before each model and each pan run (for a progress display).
  std::function<void(const std::string&)> progress = {};
};

/// Runs `spin -a`, compiles pan at -O0 and checks every property of the model; for a violation
/// it replays the trail with `spin -t` and parses the run. Throws std::runtime_error when spin
/// or the C compiler is missing or fails on the model.
std::vector<SpinResult> runSpin(const PromelaModel& model, const SpinOptions& options);

/// Runs the model in SPIN's simulation mode (a table model runs its rows) and parses its ticks.
std::vector<ModelTick> simulate(const PromelaModel& model, const std::string& workDir, int seed = 1);

/// Runs model ticks through the real kernel (the abstract graph of `structure`, started from the
/// first tick's state) and returns the kernel's winner per tick (-1: no decision). A tick after
/// a compositional context drop restarts from the initial state.
std::vector<std::int32_t> replayInKernel(const arbitration::GraphStructure& structure, const std::vector<ModelTick>& ticks);

}  // namespace arbiter::verification

namespace arbiter::verification {

/// SPIN's verdicts on the model of one arbitrator (compositional) or of the whole graph.
struct SpinModelReport {
  std::int32_t node = 0;     ///< the model's root in the graph (0 for the whole graph)
  std::string name;
  std::size_t options = 0;   ///< options of that arbitrator (compositional), nodes otherwise
  bool compositional = true;
  arbitration::GraphStructure structure;  ///< the model's graph (the isolated arbitrator, compositional)
  double compileSeconds = 0.0;  ///< spin -a and the C compiler
  std::vector<SpinResult> results;
  /// Compositional: the index in SpinVerification::models of an earlier model that is the same
  /// Promela model up to names, whose results these are (SPIN ran once); -1 if SPIN ran here.
  std::int32_t sameAs = -1;
};

/// What SPIN says about a claim as a whole.
enum class SpinClaim : std::uint8_t { Holds, Violated, NotChecked };

/// A claim of docs/semantics.md, section 11, that SPIN did not establish, and why.
struct SpinNotChecked {
  std::string invariant;  ///< "I2"
  std::string claim;      ///< "not shadowed"
  std::string reason;
};

struct SpinVerification {
  std::vector<SpinModelReport> models;
  double seconds = 0.0;
  /// I2's "not shadowed": for every state satisfying Inv, some inputs select F. SPIN explores
  /// runs from the initial state, and no LTL property of runs says "some inputs" per state: it
  /// is never "holds". It is "violated" when no run of the whole graph's model ever selects F
  /// (then from the initial state no inputs do), otherwise not checked.
  SpinClaim notShadowed = SpinClaim::NotChecked;
  std::vector<SpinNotChecked> notChecked;
  /// Every property that SPIN checked passed (claims not checked are in notChecked).
  [[nodiscard]] bool allPassed() const;
};

/// Whether SPIN's model of the graph can be built: "" if it can, else what is wrong and what to
/// do. The whole graph's model nests one Promela inline per level, and SPIN accepts only
/// kPromelaMaxDepth levels; node indices are bytes (kPromelaMaxNodes). A compositional model
/// has one arbitrator and its options.
std::string spinLimitProblem(const arbitration::GraphStructure& structure, bool compositional);
inline constexpr std::size_t kPromelaMaxNodes = 250;
inline constexpr std::int32_t kPromelaMaxDepth = 6;

/// Checks the graph with SPIN: compositionally (one model per arbitrator, options as free
/// behaviors; docs/verification.md gives the argument) or as one model of the whole graph.
/// Throws std::invalid_argument with spinLimitProblem's text when the model cannot be built.
SpinVerification verifyWithSpin(const arbitration::GraphStructure& structure, bool compositional,
                                const SpinOptions& options);

/// A replay file (verification/format.hpp) of a SPIN trail for `arbiter replay`: the model's
/// structure (for a compositional model, the isolated arbitrator), the state and inputs of the
/// trail's ticks after the context's last drop. Throws std::runtime_error when the trail is
/// empty or its cost choices cannot be realized.
ReplayFile replayOfTrail(const arbitration::GraphStructure& modelStructure, const SpinResult& result);

/// The default: compositional for graphs with more than this many behaviors (or whose whole
/// model SPIN cannot take, spinLimitProblem).
inline constexpr std::size_t kMonolithicBehaviorLimit = 8;

}  // namespace arbiter::verification
