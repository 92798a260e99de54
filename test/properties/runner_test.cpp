// The runner behind `arbiter properties`: exit codes, property selection, fixed graphs, and the
// report of a failing property (shrunk counterexample, seed to reproduce it).
#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/properties/runner.hpp"
#include "shadowed_fallback.hpp"

namespace arb = arbiter::arbitration;
namespace props = arbiter::properties;

namespace {

struct Result {
  int code;
  std::string out;
  std::string err;
};

Result run(std::vector<std::string_view> args, const props::GraphLoader& loader = {}) {
  std::ostringstream out, err;
  const int code = props::runPropertiesCommand(args, loader, out, err);
  return {code, out.str(), err.str()};
}

using arbiter::properties::testing::shadowedFallback;

}  // namespace

TEST(PropertiesRunner, ListsEveryProperty) {
  const auto r = run({"--list"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("I6_LifecycleStateful"), std::string::npos);
  EXPECT_NE(r.out.find("C_ContractMonitors"), std::string::npos);
}

TEST(PropertiesRunner, BadInputIsExitCode2) {
  EXPECT_EQ(run({"--runs", "zero"}).code, 2);
  EXPECT_EQ(run({"--only", "NoSuchProperty"}).code, 2);
  EXPECT_EQ(run({"--graph", "no-such-graph.json"}).code, 2);  // no loader in this test
  EXPECT_EQ(run({"--bogus"}).code, 2);
  const auto r = run({"--graph", "broken.json"}, [](const std::string& path) -> arb::GraphStructure {
    throw std::runtime_error(path + ": line 3: expected a node");
  });
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("broken.json: line 3"), std::string::npos);
}

TEST(PropertiesRunner, HoldsOnRandomGraphs) {
  const auto r = run({"--runs", "30", "--seed", "7", "--only", "I3_CommitmentRespected,I5_CostOrder"});
  EXPECT_EQ(r.code, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("seed 7"), std::string::npos);
  EXPECT_NE(r.out.find("30 cases  holds"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("summary: 2 hold, 0 failed"), std::string::npos) << r.out;
}

TEST(PropertiesRunner, HoldsOnTheBuiltInGraphs) {
  for (const auto* graph : {"experiment", "automated-driving"}) {
    const auto r = run({"--runs", "40", "--seed", "3", "--graph", graph});
    EXPECT_EQ(r.code, 0) << r.out << r.err;
    EXPECT_NE(r.out.find("well-formed"), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("0 failed, 0 skipped"), std::string::npos) << r.out;
  }
}

TEST(PropertiesRunner, ReportsAShrunkCounterexampleAndTheSeed) {
  const auto loader = [](const std::string&) { return shadowedFallback(); };
  const auto r = run({"--runs", "50", "--seed", "11", "--graph", "shadowed.json", "--only", "I2_FallbackNotShadowed,I1_NeverNoDecision"},
                     loader);
  std::cout << r.out;  // docs/properties.md shows this output
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("I2_FallbackNotShadowed"), std::string::npos);
  EXPECT_NE(r.out.find("FAILED"), std::string::npos);
  EXPECT_NE(r.out.find("shadowed"), std::string::npos);
  EXPECT_NE(r.out.find("reproduce: arbiter properties --only I2_FallbackNotShadowed --seed 11 --runs 50 --graph shadowed.json"),
            std::string::npos);
  EXPECT_NE(r.out.find("summary: 1 hold, 1 failed"), std::string::npos) << r.out;
}
