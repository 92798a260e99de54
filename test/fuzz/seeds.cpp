// Generated seeds (seeds.hpp).

#include "seeds.hpp"

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "arbiter/verification/format.hpp"
#include "arbiter/verification/replay.hpp"

namespace arbiter::fuzz {

namespace ver = arbiter::verification;
namespace arb = arbiter::arbitration;

namespace {

// A few ticks over the graph's behaviors with conditions, verdicts, costs and faults varying
// from tick to tick, so the seeds reach the verdict, cost and exception paths of the readers.
ver::ReplayFile replayOf(const arb::GraphStructure& structure, int ticks) {
  ver::ReplayFile replay;
  replay.structure = structure;
  replay.state = ver::initialState(structure);
  replay.description = "generated fuzz seed";
  for (int k = 0; k < ticks; ++k) {
    ver::ReplayTick tick;
    tick.time = static_cast<double>(k);
    tick.inputs.nodes.resize(structure.size());
    for (std::size_t i = 0; i < structure.size(); ++i) {
      auto& leaf = tick.inputs.nodes[i];
      const auto n = static_cast<int>(i) + k;
      leaf.invocation = n % 2 == 0;
      leaf.commitment = n % 3 != 0;
      leaf.accepted = n % 5 != 0;
      leaf.cost = 1.5 * static_cast<double>(i) - static_cast<double>(k);
      if (n % 7 == 3) leaf.fault = arb::Fault::CommandThrows;
      const auto& c = structure[i].contracts;
      if (c.alwaysInvocable) leaf.invocation = true;
      if (c.neverCommits) leaf.commitment = false;
      if (c.noThrow) leaf.fault = arb::Fault::None;
    }
    replay.ticks.push_back(std::move(tick));
  }
  return replay;
}

std::vector<std::filesystem::path> exampleGraphs() {
  std::vector<std::filesystem::path> out;
  for (const auto& e : std::filesystem::directory_iterator(ARBITER_SOURCE_DIR "/examples/graphs")) {
    if (e.path().extension() == ".json") out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

std::vector<Seed> generatedSeeds(const std::string& harness) {
  std::vector<Seed> seeds;
#if defined(ARBITER_FUZZ_HAVE_SIMULATION)
  if (harness == "driveTrace") return driveTraceSeeds();
#endif
  if (harness != "replayFile" && harness != "traceJsonl") return seeds;
  for (const auto& path : exampleGraphs()) {
    const auto structure = ver::readGraphFile(path);
    const std::string stem = path.stem().string();
    const auto replay = replayOf(structure, 4);
    if (harness == "replayFile") {
      seeds.push_back({stem + ".replay.json", ver::writeReplay(replay)});
      continue;
    }
    std::vector<ver::ReplayTickResult> results;
    try {
      results = ver::runReplay(replay);
    } catch (const std::invalid_argument&) {
      continue;
    }
    for (std::size_t k = 0; k < results.size(); ++k) {
      seeds.push_back({stem + ".tick" + std::to_string(k) + ".jsonl", ver::writeTraceLine(results[k].trace)});
    }
  }
  return seeds;
}

SeedFiles seedFiles(const std::string& harness) {
  if (harness == "graphJson") return {{"examples/graphs"}, {}, ".json"};
  if (harness == "osmReader" || harness == "lanelet2Loader") {
    return {{"test/geometry/data", "test/geometry/data/broken"}, {"lanelet2"}, ".osm"};
  }
  if (harness == "commonroadLoader") return {{"test/geometry/data", "test/geometry/data/broken"}, {"commonroad"}, ".xml"};
  return {};
}

}  // namespace arbiter::fuzz
