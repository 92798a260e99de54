#pragma once
// The SMT encoding of one tick of docs/semantics.md (z3), the inductive proof of the
// structural invariant Inv and of I1-I5, counterexamples with greedy shrinking, the SMT-LIB
// export, and a concrete evaluation of the encoding for the conformance check. z3 stays in
// src/smt.cpp: nothing here includes z3++.h.
//
// Free variables of one tick (exactly the AbstractInputs of the abstract graph):
//   per behavior i: inv_i, com_i (a throwing condition counts as false), acc_i (the verdict),
//                   ok_i (its command was computed without throwing);
//   per option o of a cost arbitrator: cost_o (Real) and costOk_o (the estimate is not NaN);
//   per random arbitrator: pick_A (which admissible candidate the draws end on);
//   the time t. State: rootInControl, active_A_k (one-hot Booleans, all false = none),
//   since_A (Real).

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/state.hpp"
#include "arbiter/arbitration/trace.hpp"
#include "arbiter/verification/format.hpp"

namespace arbiter::verification {

namespace arb = arbiter::arbitration;

/// A deliberate change of one kernel rule in the encoding, for the kill check: the
/// conformance property must notice it.
enum class Mutation : std::uint8_t {
  None,
  IgnoreCommitment,     ///< A3 without commitment: applicable = invocable
  IgnoreHysteresis,     ///< K3 without the hysteresis margin
  SequenceNoAdvance,    ///< Q3: a committed sequence never advances
  SelectUnverified,     ///< A4: a candidate need not be accepted (breaks I1, I4)
  NoHold,               ///< A4: nothing is held, committed or not (breaks I3)
  PriorityEveryCandidate,  ///< P1: every candidate is selected, not the first (breaks Inv, I5)
};

struct EncodingOptions {
  Mutation mutation = Mutation::None;
  /// Assume the declared contracts (C1, C2, C4) of every behavior.
  bool assumeContracts = true;
  /// Shrink counterexamples greedily.
  bool shrink = true;
  /// Try each arbitrator's part of Inv, I1, I3-I5 on its slice first (docs/verification.md,
  /// "Local queries"); false: every invariant is one query on the whole encoding (slower on
  /// large graphs; the tests compare both).
  bool localScreening = true;
  /// Called now and then with what the proof is doing (for a progress display); may be empty.
  std::function<void(const std::string&)> progress = {};
};

/// One concrete tick: a state satisfying Inv, the inputs and the time.
struct Counterexample {
  arb::GraphState state;
  arb::AbstractInputs inputs;  ///< behaviors: conditions, verdict, fault; cost options: cost
  double time = 0.0;
  std::vector<std::int32_t> randomPicks;  ///< per node: the pick of a random arbitrator, -1 otherwise
  /// Per node: the option a random arbitrator selects in the model (held or drawn), -1 none or
  /// not random; the replay searches a generator state under which the kernel does the same.
  std::vector<std::int32_t> randomSelections;
  std::string detail;                     ///< which node and rule the violation concerns
};

struct CheckResult {
  std::string id;      ///< "Inv", "I1" ... "I5", "I2-witness", "I6"
  std::string title;
  enum class Verdict : std::uint8_t { Holds, Violated, NotChecked } verdict = Verdict::NotChecked;
  std::string engine = "smt";
  double seconds = 0.0;
  std::string detail;
  std::optional<Counterexample> counterexample;
  std::vector<std::int32_t> nodes;  ///< the nodes the violation concerns (its arbitrators), when violated
};

/// I2's "not shadowed" half (docs/semantics.md, section 11), decided per class of states: the
/// initial state, and for every behavior the states with the path to it in control.
struct ShadowCheck {
  CheckResult::Verdict verdict = CheckResult::Verdict::NotChecked;
  std::size_t classes = 0;           ///< classes decided
  std::size_t witnessesChecked = 0;  ///< classes whose witness inputs were run through the kernel
  double seconds = 0.0;
  std::string detail;
};

struct VerifyReport {
  std::vector<CheckResult> results;
  CheckResult::Verdict i2Reach = CheckResult::Verdict::NotChecked;  ///< I2's first half alone (row I2 has both)
  ShadowCheck shadow;
  double encodeSeconds = 0.0;
  std::size_t variables = 0;
  std::size_t assertions = 0;
  /// Every claim of the engine holds. A claim "not checked" (the solver answered unknown, or
  /// the engines disagreed) is no "holds"; only I6, which is no SMT claim (engine "tests"), is
  /// left out.
  [[nodiscard]] bool allHold() const noexcept {
    for (const auto& r : results) {
      if (r.verdict != CheckResult::Verdict::Holds && r.engine != "tests") return false;
    }
    return true;
  }
  /// Some claim is violated (as opposed to not checked).
  [[nodiscard]] bool anyViolated() const noexcept {
    for (const auto& r : results) {
      if (r.verdict == CheckResult::Verdict::Violated) return true;
    }
    return false;
  }
};

std::string_view toString(CheckResult::Verdict v) noexcept;

/// Proves Inv inductive and I1-I5 (plus the witness that the fallback can be selected) for
/// every state satisfying Inv. Throws std::invalid_argument on an invalid structure.
VerifyReport verifySmt(const arb::GraphStructure& structure, const EncodingOptions& options = {});

/// The same queries as SMT-LIB 2 (one (check-sat) per check, between push/pop, each announced
/// by (echo "<id>")). unsat answers "holds", except for I2-witness where sat does.
std::string exportSmtlib(const arb::GraphStructure& structure, const EncodingOptions& options = {});

/// What the encoding says one tick does, from a concrete state, inputs and time.
struct EncodedStep {
  bool satisfiable = false;           ///< false: no run of the encoding has these inputs (and picks)
  bool decided = false;
  std::int32_t leaf = -1;             ///< the behavior whose command is handed out
  std::vector<std::int32_t> selected; ///< per node: selected option of an arbitrator (-1 none)
  arb::GraphState next;               ///< rootInControl, activeOption and activeSince (rng untouched)
};

/// Evaluates the encoding on concrete values. `randomPicks` (per node, -1 = free) fixes the
/// random arbitrators' choices; contracts are not assumed here (the step is defined for all
/// inputs). Costs of options are read from `inputs.nodes[option].cost` (NaN: costOk false).
EncodedStep evaluateEncoding(const arb::GraphStructure& structure, const arb::GraphState& state,
                             const arb::AbstractInputs& inputs, double time,
                             const std::vector<std::int32_t>& randomPicks, Mutation mutation = Mutation::None);

/// A replay file of a counterexample (graph inline, or by `graphFile` if not empty).
ReplayFile replayOf(const arb::GraphStructure& structure, const CheckResult& result, const std::string& graphFile = {});

}  // namespace arbiter::verification
