#pragma once
// The closed-loop part of `arbiter campaign` (--graph full, docs/reliability.md): the full
// automated-driving graph driven by the simulator on the town and on map files, with faults
// drawn at random per tick and injected into the real behaviors, cost estimators, verifier,
// planners and perception.

#include <cstdint>
#include <string>
#include <vector>

namespace arbiter::tools {

struct ClosedLoopOptions {
  std::uint64_t ticks = 100'000;  ///< closed-loop ticks in all, over as many drives as they take
  std::uint64_t seed = 1;
  /// "town" (the embedded town) or Lanelet2/CommonRoad files; the drives cycle through them.
  std::vector<std::string> maps;
  double faultRate = 0.01;     ///< per node and tick (behaviors, estimators), per tick (the rest)
  double breachRate = 0.001;   ///< per tick: one declared contract broken on purpose
  std::uint64_t driveTicks = 3000;  ///< at most this many ticks per drive (300 s)
  bool json = false;
  /// If set, each drive's trace (simulation/recording.hpp) goes to DIR/drive-<n>.jsonl.
  std::string traceDir;
};

/// Runs the campaign and prints its report (a table, or JSON); returns the exit code: 0 when
/// every check held, 1 when one failed, 2 for a map that cannot be driven.
int runClosedLoopCampaign(const ClosedLoopOptions& options);

}  // namespace arbiter::tools
