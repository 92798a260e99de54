// The two engines cross-check each other (docs/verification.md, "SPIN"): they are independent
// encodings of docs/semantics.md. SPIN explores the runs from the initial state, the SMT proof
// every state satisfying Inv, a superset of the reachable ones. So on any graph: a violation of
// a one-tick invariant that SPIN finds on some run, the SMT proof must find too; and when the
// SMT proof finds no state at all that selects the fallback, SPIN must find no run that does.
// (The converse need not hold: an SMT counterexample may start from an unreachable state.)

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <map>

#include "arbiter/properties/generators.hpp"
#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/smt.hpp"

namespace arbiter::verification {
namespace {

namespace arb = arbiter::arbitration;
namespace fs = std::filesystem;

RC_GTEST_PROP(Engines, WhatSpinFindsTheSmtProofFindsToo, ()) {
  if (std::system("command -v spin > /dev/null 2>&1") != 0) RC_DISCARD("spin is not installed");
  properties::ShapeConfig shape;
  shape.maxDepth = 3;
  shape.maxWidth = 3;
  shape.maxNodes = 8;
  shape.wellFormed = *rc::gen::arbitrary<bool>();
  const auto s = *properties::genGraphStructure(shape);
  std::size_t behaviors = 0;
  for (const auto& n : s) behaviors += n.kind == arb::NodeKind::Behavior ? 1 : 0;
  RC_PRE(behaviors <= 6u);  // one model of the whole graph, checked in seconds

  const auto smt = verifySmt(s, {.shrink = false});
  std::map<std::string, bool> smtViolated;
  for (const auto& r : smt.results) smtViolated[r.id] = r.verdict == CheckResult::Verdict::Violated;
  const auto dir = fs::temp_directory_path() / ("arbiter-engines-test-" + std::to_string(::getpid()));
  const auto spin = verifyWithSpin(s, false, {dir.string(), 120, 18});
  bool spinViolation = false;
  for (const auto& m : spin.models) {
    for (const auto& r : m.results) {
      RC_LOG() << r.property << ": violated " << r.violated << (r.error.empty() ? "" : ", error " + r.error) << "\n";
      RC_ASSERT(r.error.empty());
      if (r.expectViolation) {  // the witness run
        if (smtViolated["I2-witness"]) RC_ASSERT(!r.violated);
        continue;
      }
      if (!r.violated) continue;
      spinViolation = true;
      RC_ASSERT(smtViolated[r.invariant]);
    }
  }
  RC_CLASSIFY(spinViolation, "SPIN finds a violation");
  RC_CLASSIFY(!spinViolation && !smt.allHold(), "only the SMT proof finds one");
}

}  // namespace
}  // namespace arbiter::verification
