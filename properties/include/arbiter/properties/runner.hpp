#pragma once
// The property runner behind `arbiter properties`: runs the selected properties with a given
// number of cases and seed, on random graphs or on one fixed graph (a built-in example or a
// user's graph file read by the caller), prints one line per property and, on failure, the
// shrunk counterexample and how to reproduce it.

#include <cstdint>
#include <functional>
#include <iosfwd>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/trace.hpp"

namespace arbiter::properties {

/// One property's result, for callers that report it (`arbiter report`).
struct PropertyOutcome {
  std::string name;
  std::string rules;  ///< the rules of docs/semantics.md it checks
  enum class Verdict : std::uint8_t { Holds, Failed, Skipped } verdict = Verdict::Skipped;
  int cases = 0;      ///< cases run (for a failure: up to and including the failing one)
  double seconds = 0.0;
};

struct RunnerOptions {
  int runs = 100;                  ///< cases per property
  std::optional<std::uint64_t> seed;  ///< empty: a random seed (printed)
  std::vector<std::string> only;   ///< property names (empty: all)
  std::string graph;               ///< "" random graphs; a built-in name or a file
  int maxTicks = 12;
  int maxDepth = 5;
  int maxWidth = 8;
  bool shrink = true;
  std::optional<bool> progress;    ///< empty: on for runs >= 10000
  std::vector<PropertyOutcome>* outcomes = nullptr;  ///< when set, one entry per selected property
};

/// Reads a graph file into a structure; throws std::runtime_error (or std::invalid_argument)
/// with a message naming the file and the problem.
using GraphLoader = std::function<arbitration::GraphStructure(const std::string& path)>;

/// The structures of the built-in example graphs ("experiment", "automated-driving"), or empty.
std::optional<arbitration::GraphStructure> builtInGraph(std::string_view name);
std::vector<std::string> builtInGraphNames();

/// Runs the properties; returns the exit code (0 all hold, 1 a property failed, 2 bad input).
int runProperties(const RunnerOptions& options, const GraphLoader& loader, std::ostream& out, std::ostream& err);

/// Parses the command line of `arbiter properties` and runs it (exit codes as above).
/// `loader` may be empty when no graph file reader is available.
int runPropertiesCommand(std::span<const std::string_view> args, const GraphLoader& loader, std::ostream& out,
                         std::ostream& err);

}  // namespace arbiter::properties
