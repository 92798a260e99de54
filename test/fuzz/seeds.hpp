#pragma once
// Generated seeds of the fuzz corpus: replay files and trace lines made from the example graphs
// by the real writers and the real kernel, so the fuzzers start from files arbiter itself
// writes. scripts/fuzz writes them into the corpus (fuzz_seeds); replay_test.cpp runs them.

#include <string>
#include <vector>

namespace arbiter::fuzz {

struct Seed {
  std::string name;
  std::string text;
};

/// The seeds generated for a harness (empty for harnesses whose seeds are files only).
std::vector<Seed> generatedSeeds(const std::string& harness);

/// The folders and files (relative to the source tree, or under the shared data folder) whose
/// files seed a harness: examples/graphs for graphJson, test/geometry/data for the map readers.
struct SeedFiles {
  std::vector<std::string> sourceDirs;  ///< relative to ARBITER_SOURCE_DIR
  std::vector<std::string> sharedDirs;  ///< relative to the shared data folder (may be absent)
  std::string extension;                ///< ".json", ".osm", ".xml"
};
SeedFiles seedFiles(const std::string& harness);

/// The driveTrace harness's generated seeds (simulation_harnesses.cpp; where the simulator is).
std::vector<Seed> driveTraceSeeds();

}  // namespace arbiter::fuzz
