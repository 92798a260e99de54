#pragma once
// The kernel's rules as executable properties (docs/properties.md): one per rule family of
// docs/semantics.md. Each property draws its own cases with RapidCheck (a random graph, or the
// scope's fixed graph; optionally a restored Inv state; a tick table) and fails with the tick
// and the rule that was broken. Use them from RC_GTEST_PROP tests, rc::check, or the runner.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/trace.hpp"
#include "arbiter/properties/generators.hpp"
#include "arbiter/properties/harness.hpp"

namespace arbiter::properties {

/// What a property is checked on.
struct Scope {
  /// A fixed graph (a user's graph): only the inputs are random. Empty: random graphs.
  std::optional<arb::GraphStructure> graph;
  ShapeConfig shape;
  int maxTicks = 12;
};

struct Property {
  std::string name;     ///< e.g. "I3_CommitmentRespected"; also the name of its GTest test
  std::string rules;    ///< the rules of docs/semantics.md it checks
  std::string summary;  ///< one line
  bool wellFormedOnly = false;  ///< needs a well-formed graph (section 11)
  void (*check)(const Scope&) = nullptr;  ///< the property body (RapidCheck context)
};

/// Every property, in the order of docs/properties.md.
const std::vector<Property>& allProperties();
/// The property with this name, or nullptr.
const Property* findProperty(std::string_view name);

/// Checks one run against one property family; an empty string when it holds, else the
/// first violation ("tick k (t=...): ..."). Pure functions over recorded runs, usable without
/// RapidCheck (verification's conformance tests, replays of counterexamples).
namespace check {
std::string stateUpdate(const Run& run);          // G1, G2
std::string snapshot(const Run& run);             // S1, A2
std::string exceptions(const Run& run);           // S3
std::string decisions(const Run& run);            // D1, D2, V1, V2
std::string neverNoDecision(const Run& run);      // I1
std::string fallbackSelected(const Run& run);     // I2
std::string commitment(const Run& run);           // I3
std::string applicability(const Run& run);        // I4
std::string priorityOrder(const Run& run);        // I5, P1
std::string sequenceProgress(const Run& run);     // I5, Q2-Q4
std::string costOrder(const Run& run);            // I5, K1-K4
std::string randomDraws(const Run& run);          // I5, R1-R3
std::string lifecycle(const Run& run);            // I6, L1-L3
std::string contractMonitors(const Run& run);     // C1-C4
std::string conformance(const Run& run);          // the reference model of reference.hpp
}  // namespace check

}  // namespace arbiter::properties
