// The real graphs against the graph files the checkers prove (issue #11, "The graph").

#include <gtest/gtest.h>

#include <filesystem>

#include "arbiter/arbitration/describe.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/verification/format.hpp"

namespace arbiter::behaviors {
namespace {

std::filesystem::path example(const char* name) {
  return std::filesystem::path(ARBITER_SOURCE_DIR) / "examples/graphs" / name;
}

TEST(Graphs, FullGraphDescribesAsThePaperGraphFile) {
  const auto root = automatedDrivingGraph();
  const auto described = arbitration::describe(*root);
  const auto file = verification::readGraphFile(example("paper-automated-driving.json"));
  // Same structure, flags, contracts and scheme data, node by node (pre-order).
  EXPECT_EQ(verification::writeGraph(described), verification::writeGraph(file));
}

TEST(Graphs, ExperimentGraphDescribesAsThePaperGraphFile) {
  const auto root = experimentGraph();
  EXPECT_EQ(verification::writeGraph(arbitration::describe(*root)),
            verification::writeGraph(verification::readGraphFile(example("paper-experiment.json"))));
}

TEST(Graphs, SafeStopIsTheLastResort) {
  const auto s = arbitration::describe(*automatedDrivingGraph());
  ASSERT_EQ(s.back().name, "SafeStop");
  EXPECT_EQ(s.back().contracts, arbitration::Contracts::lastResort());
}

TEST(Graphs, KindsByName) {
  EXPECT_EQ(graphKindFromString("full"), GraphKind::Full);
  EXPECT_EQ(graphKindFromString("experiment"), GraphKind::Experiment);
  EXPECT_FALSE(graphKindFromString("Full"));
}

}  // namespace
}  // namespace arbiter::behaviors
