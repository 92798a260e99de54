#pragma once
// The paper's graphs built from the real driving behaviors (PAPER.md, "The graph"):
//   AutomatedDriving = priority(AvoidCollisionInLastResort, Parking, CrossIntersection,
//                               UrbanDriving, HighwayDriving, SafeStop)
// and the experiment's AutomatedDriving = priority(ParkNearGoal, UrbanDriving = cost{FollowEgoLane,
// ChangeLaneLeft, ChangeLaneRight}, SafeStop). Their describe() equals the graph files
// examples/graphs/paper-automated-driving.json and paper-experiment.json (structure, flags,
// contracts), so what `arbiter verify` proves of those files holds for these graphs.

#include <memory>
#include <string_view>

#include "arbiter/arbitration/graph.hpp"
#include "arbiter/behaviors/command.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"
#include "arbiter/behaviors/environment.hpp"
#include "arbiter/behaviors/parameters.hpp"

namespace arbiter::behaviors {

using DrivingGraph = arbitration::Graph<Environment, Command>;

/// A graph's root with what its behaviors share (the verifier needs the same memory).
struct DrivingStack {
  std::shared_ptr<DrivingNode> root;
  std::shared_ptr<SharedMemory> memory;
  std::shared_ptr<const Parameters> params;
  /// The verifier for this stack (drivingVerifier with the stack's memory).
  arbitration::Verifier<Environment, Command> verifier() const;
  /// A runnable graph over this stack.
  std::unique_ptr<DrivingGraph> graph(arbitration::GraphOptions options = {}) const;
};

/// PAPER.md's full AutomatedDriving graph.
DrivingStack automatedDrivingStack(const Parameters& params = {});
/// PAPER.md's experiment graph.
DrivingStack experimentStack(const Parameters& params = {});

/// The roots alone (what describe() is called on).
std::shared_ptr<DrivingNode> automatedDrivingGraph(const Parameters& params = {});
std::shared_ptr<DrivingNode> experimentGraph(const Parameters& params = {});

enum class GraphKind { Full, Experiment };
/// "full" or "experiment"; nullopt for anything else.
std::optional<GraphKind> graphKindFromString(std::string_view name);
DrivingStack makeStack(GraphKind kind, const Parameters& params = {});

}  // namespace arbiter::behaviors
