// The property bodies and their registry. Each body draws a case (graph, optional start state,
// tick table), runs the real kernel (harness.hpp) and applies one check of checks.cpp.

#include "arbiter/properties/properties.hpp"

#include <algorithm>
#include <cstdint>
#include <ostream>

#include "arbiter/properties/fallback_search.hpp"
#include "arbiter/properties/reference.hpp"
#include "arbiter/properties/stateful.hpp"

namespace arbiter::properties {

namespace {

// Named picks, so counterexamples read "start: restored state" instead of "bool: true".
enum class Start : std::uint8_t { Initial, Restored };
enum class VerifierMode : std::uint8_t { Rejects, Throws };
void showValue(Start s, std::ostream& os) { os << (s == Start::Initial ? "initial state, t=0" : "restored state, t=10"); }
void showValue(VerifierMode m, std::ostream& os) {
  os << (m == VerifierMode::Rejects ? "rejects commands marked x" : "throws on commands marked x (V3)");
}

struct Case {
  arb::GraphStructure structure;
  RunOptions options;
  std::vector<arb::AbstractInputs> table;
};

Case drawCase(const Scope& scope, bool wellFormed, InputConfig inputs = {}) {
  Case c;
  if (scope.graph) {
    c.structure = *scope.graph;
  } else {
    auto shape = scope.shape;
    shape.wellFormed = wellFormed;
    c.structure = *genGraphStructure(shape);
  }
  inputs.allowFaults = inputs.allowFaults && scope.shape.allowFaults;
  // Half of the cases start from a random state satisfying Inv (restore), the rest from the
  // initial state; shrinking prefers the initial state.
  if (*rc::gen::element(Start::Initial, Start::Restored) == Start::Restored) {
    c.options.start = *genInvState(c.structure);
    c.options.startTime = kRestoredStart;
  }
  c.table = *genTicks(c.structure, scope.maxTicks, inputs);
  // A third of the cases run on a clock that repeats and goes back: the rules hold whatever the
  // caller's times (K4 says so for the dwell time); the rest run one second apart.
  if (*rc::gen::weightedElement<int>({{2, 0}, {1, 1}}) == 1) {
    double t = c.options.startTime;
    for (std::size_t k = 0; k < c.table.size(); ++k) {
      c.options.times.push_back(t);
      t += *rc::gen::element(1.0, 1.0, 0.0, -1.0, -2.5, 0.5, 3.0);
    }
  }
  return c;
}

void require(const std::string& error) {
  if (!error.empty()) RC_FAIL(error);
}

Run runCase(const Case& c) { return runTable(c.structure, c.table, c.options); }

template <std::string (*Check)(const Run&), bool WellFormed = false>
void simple(const Scope& scope) {
  require(Check(runCase(drawCase(scope, WellFormed))));
}

void noExceptionEscapes(const Scope& scope) {
  InputConfig inputs;
  inputs.allowFaults = true;
  auto c = drawCase(scope, false, inputs);
  c.options.harness.verifierThrows = *rc::gen::element(VerifierMode::Rejects, VerifierMode::Throws) == VerifierMode::Throws;
  require(check::exceptions(runCase(c)));
}

void fallbackNotShadowed(const Scope& scope) {
  arb::GraphStructure s;
  if (scope.graph) {
    s = *scope.graph;
  } else {
    auto shape = scope.shape;
    shape.wellFormed = true;
    s = *genGraphStructure(shape);
    // Random graphs: the fallback is the only last resort. Then no other option is sure to
    // decide (that needs a behavior that is always invocable and never fails), so by the
    // semantics the fallback can be selected from every state; the kernel must agree.
    RC_PRE(std::count_if(s.begin(), s.end(), [](const arb::NodeInfo& n) { return isLastResort(n); }) == 1);
  }
  RC_PRE(isWellFormed(s));
  const auto state = *genInvState(s);
  // I2: from every Inv state, *some* admissible inputs select the fallback: conditions, verdicts,
  // faults, cost estimates (NaN too, unless finiteCost) and the time, exhaustively through the
  // kernel (fallback_search.hpp). Fixed "hostile" inputs are not enough: a committed step that
  // is rejected aborts its sequence (Q4), where an uncommitted one would advance.
  const auto fallback = s[0].children.back();
  const auto found = searchFallbackInputs(s, state, fallback);
  RC_PRE(found.result != FallbackSearch::Result::TooLarge);
  if (found.result == FallbackSearch::Result::NoInputs) {
    RC_FAIL("from this state no inputs select the fallback '" + s[static_cast<std::size_t>(fallback)].name + "' (searched " +
            std::to_string(found.ticks) + " ticks through the kernel): it is shadowed (I2)");
  }
}

void contractMonitors(const Scope& scope) {
  InputConfig inputs;
  inputs.breakContracts = true;
  const auto c = drawCase(scope, false, inputs);
  const auto run = runCase(c);
  require(check::contractMonitors(run));
  // The monitors only record: without the monitored contracts the decisions are the same.
  auto stripped = c.options;
  stripped.harness.stripContracts = true;
  const auto plain = runTable(c.structure, c.table, stripped);
  for (std::size_t k = 0; k < run.ticks.size() && k < plain.ticks.size(); ++k) {
    const auto& a = run.ticks[k];
    const auto& b = plain.ticks[k];
    if (!sameCommand(a.command, b.command) || !sameDefinedState(a.after, b.after) || a.events != b.events) {
      RC_FAIL("tick " + std::to_string(k) + ": a contract breach changed the decision (C: monitors only record)");
    }
  }
}

// The reference comparison, half of the cases with inputs that break the declared contracts:
// the decisions do not depend on them, and the trace's breaches are compared with the ones the
// reference derives (a second observation of the monitors, beside C_ContractMonitors).
void referenceConformance(const Scope& scope) {
  InputConfig inputs;
  inputs.breakContracts = *rc::gen::element(false, true);
  require(check::conformance(runCase(drawCase(scope, false, inputs))));
}

void determinism(const Scope& scope) {
  const auto c = drawCase(scope, false);
  const auto a = runCase(c);
  const auto b = runCase(c);
  RC_ASSERT(a.ticks.size() == b.ticks.size());
  for (std::size_t k = 0; k < a.ticks.size(); ++k) {
    const auto diff = differences(a.ticks[k], b.ticks[k]);
    if (!diff.empty()) RC_FAIL("tick " + std::to_string(k) + ": the same inputs gave a different result: " + diff);
  }
}

void replay(const Scope& scope) {
  const auto c = drawCase(scope, false);
  const auto recorded = runCase(c);
  RC_PRE(!recorded.ticks.empty());
  const auto cut = *rc::gen::inRange<std::size_t>(0, recorded.ticks.size());
  Harness h(c.structure, c.options.harness);
  h.restore(recorded.ticks[cut].before);
  if (!(h.state() == recorded.ticks[cut].before)) RC_FAIL("restore(state()) does not give back the state");
  for (std::size_t k = cut; k < recorded.ticks.size(); ++k) {
    const auto again = h.tick(recorded.ticks[k].inputs, recorded.ticks[k].time);
    const auto diff = differences(recorded.ticks[k], again);
    if (!diff.empty()) {
      RC_FAIL("replaying from the state before tick " + std::to_string(cut) + ": tick " + std::to_string(k) +
              " differs from the recording: " + diff);
    }
  }
}

std::vector<Property> makeRegistry() {
  using namespace check;
  return {
      {"G_StateUpdate", "G1, G2", "every tick keeps Inv, and active options and dwell clocks follow G2", false,
       &simple<&stateUpdate>},
      {"S1_Snapshot", "S1, A2", "each condition and command is computed at most once per tick; commitment only of nodes in control",
       false, &simple<&snapshot>},
      {"S3_NoExceptionEscapes", "S3, V3, D2",
       "no exception of a behavior or verifier leaves a tick; a throwing condition counts as false", false, &noExceptionEscapes},
      {"D_Decisions", "D1, D2, V1, V2",
       "a decision is the verified (or trusted) command of the behavior ending the new path; otherwise none, never a substitute",
       false, &simple<&decisions>},
      {"I1_NeverNoDecision", "I1", "every tick of a well-formed graph has a verified or trusted decision", true,
       &simple<&neverNoDecision, true>},
      {"I2_FallbackSelected", "I2", "when every other root option is not applicable or fails, the fallback is selected", true,
       &simple<&fallbackSelected, true>},
      {"I2_FallbackNotShadowed", "I2", "from every Inv state, some inputs select the fallback", true, &fallbackNotShadowed},
      {"I3_CommitmentRespected", "I3, A4, Q3",
       "an active, committed, non-interruptable option that is accepted is kept", false, &simple<&commitment>},
      {"I4_OnlyApplicableSelected", "I4, A3, Q2", "every selected option is applicable; sequences are entered at an invocable first step",
       false, &simple<&applicability>},
      {"I5_PriorityOrder", "I5, P1, A4, A5", "priority selects the held option or the first applicable accepted one", false,
       &simple<&priorityOrder>},
      {"I5_SequenceProgress", "I5, Q2, Q3, Q4", "a sequence enters at step 1, stays or advances by one, aborts when that step fails",
       false, &simple<&sequenceProgress>},
      {"I5_CostOrder", "I5, K1-K4", "cost selects the held/dwelling option or the cheapest effective cost, ties to the active then the earlier",
       false, &simple<&costOrder>},
      {"I5_RandomDraws", "I5, R1-R3", "random selects by the seeded splitmix64 draws among applicable candidates, redrawing after failures",
       false, &simple<&randomDraws>},
      {"I6_Lifecycle", "I6, L1-L3", "gain/lose alternate per node, losses before gains, only along the path change; commands from nodes in control",
       false, &simple<&lifecycle>},
      {"I6_LifecycleStateful", "I6, L1-L4", "random ticks and resets against a reference lifecycle model (rc::state)", false,
       &statefulLifecycle},
      {"C_ContractMonitors", "C1-C4", "monitors record a breach exactly when a declared contract is broken, and never change the decision",
       false, &contractMonitors},
      {"Determinism", "G1, R1", "the same state and inputs give the same decisions, traces and notifications", false, &determinism},
      {"Replay", "G1", "restoring a recorded state and re-running the table reproduces the recording", false, &replay},
      {"Conformance", "all: G2, S1, S2, A1-A6, P1, Q1-Q4, R1-R3, K1-K4, V1, V2, C1-C4, L1-L3, D1",
       "the kernel agrees with the reference model of docs/semantics.md (reference.hpp) tick by tick, also in what it computes and the breaches it records",
       false, &referenceConformance},
  };
}

}  // namespace

const std::vector<Property>& allProperties() {
  static const std::vector<Property> registry = makeRegistry();
  return registry;
}

const Property* findProperty(std::string_view name) {
  const auto& all = allProperties();
  const auto it = std::find_if(all.begin(), all.end(), [&](const Property& p) { return p.name == name; });
  return it == all.end() ? nullptr : &*it;
}

}  // namespace arbiter::properties
