// Local screening (docs/verification.md, "Local queries") must never change a verdict: for
// random graphs, with and without the contracts assumed, and for encodings with a kernel rule
// changed (so that I3-I5 can fail too),
// the report with screening equals the report where every invariant is one query on the whole
// encoding.

#include <gtest/gtest.h>
#include <rapidcheck.h>
#include <rapidcheck/gtest.h>

#include <map>
#include <string>

#include "arbiter/properties/generators.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace prop = arbiter::properties;
namespace ver = arbiter::verification;
using Verdict = ver::CheckResult::Verdict;

std::map<std::string, Verdict> verdicts(const ver::VerifyReport& report) {
  std::map<std::string, Verdict> out;
  for (const auto& r : report.results) out[r.id] = r.verdict;
  return out;
}

std::string show(const std::map<std::string, Verdict>& v) {
  std::string out;
  for (const auto& [id, verdict] : v) out += id + "=" + std::string(ver::toString(verdict)) + " ";
  return out;
}

TEST(LocalScreening, AgreesWithTheWholeEncoding) {
  std::map<std::string, int> violatedRows;  // how often each invariant failed: the property is not vacuous
  int allHold = 0;
  const auto result = rc::check("screened verdicts equal whole-encoding verdicts", [&] {
    prop::ShapeConfig shape;
    shape.maxNodes = 24;
    shape.maxDepth = 4;
    shape.maxWidth = 7;
    shape.wellFormed = *rc::gen::arbitrary<bool>();
    const auto structure = *prop::genGraphStructure(shape);
    const auto mutation =
        *rc::gen::element(ver::Mutation::None, ver::Mutation::IgnoreCommitment, ver::Mutation::IgnoreHysteresis,
                          ver::Mutation::SequenceNoAdvance, ver::Mutation::SelectUnverified, ver::Mutation::NoHold,
                          ver::Mutation::PriorityEveryCandidate);
    ver::EncodingOptions options{.mutation = mutation, .assumeContracts = *rc::gen::arbitrary<bool>(), .shrink = false};
    const auto screened = verdicts(ver::verifySmt(structure, options));
    options.localScreening = false;
    const auto whole = verdicts(ver::verifySmt(structure, options));
    RC_LOG() << prop::showStructure(structure) << "\nscreened: " << show(screened) << "\nwhole: " << show(whole) << "\n";
    RC_ASSERT(screened == whole);
    bool any = false;
    for (const auto& [id, verdict] : whole) {
      if (verdict == Verdict::Violated) {
        ++violatedRows[id];
        any = true;
      }
    }
    if (!any) ++allHold;
  });
  EXPECT_TRUE(result);
  EXPECT_GT(allHold, 0);
  for (const char* id : {"Inv", "I1", "I2", "I3", "I4", "I5", "I2-witness"}) EXPECT_GT(violatedRows[id], 0) << id << " never failed";
}

}  // namespace
