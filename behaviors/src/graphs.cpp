#include "arbiter/behaviors/graphs.hpp"

#include "arbiter/arbitration/cost_arbitrator.hpp"
#include "arbiter/arbitration/priority_arbitrator.hpp"
#include "arbiter/arbitration/sequence_arbitrator.hpp"
#include "arbiter/behaviors/costs.hpp"
#include "arbiter/behaviors/emergency.hpp"
#include "arbiter/behaviors/verifier.hpp"

namespace arbiter::behaviors {

namespace {

namespace arb = arbitration;
using PriorityArb = arb::PriorityArbitrator<Environment, Command>;
using Sequence = arb::SequenceArbitrator<Environment, Command>;
using Cost = arb::CostArbitrator<Environment, Command>;
constexpr arb::OptionFlags kInterruptable{arb::OptionFlag::Interruptable};

struct Builder {
  std::shared_ptr<const Parameters> params;
  std::shared_ptr<SharedMemory> memory = std::make_shared<SharedMemory>();

  template <typename T, typename... Args>
  std::shared_ptr<T> make(Args&&... args) {
    return std::make_shared<T>(std::forward<Args>(args)..., params, memory);
  }

  std::shared_ptr<DrivingNode> changeLane(std::string name, geometry::Side side, RoadMode mode,
                                          ChangeLane::Kind kind = ChangeLane::Kind::Plain) {
    return make<ChangeLane>(std::move(name), side, mode, kind);
  }

  std::shared_ptr<DrivingNode> mergeIntoLane(const std::string& sideName, geometry::Side side) {
    auto gap = std::make_shared<MergeGap>();
    auto seq = std::make_shared<Sequence>("MergeIntoLane" + sideName);
    seq->addOption(make<ApproachGap>("ApproachGap" + sideName, side, gap))
        .addOption(make<IndicateIntention>("IndicateIntention" + sideName, side, gap))
        .addOption(changeLane("MergeIntoGap" + sideName, side, RoadMode::Urban, ChangeLane::Kind::MergeIntoGap));
    return seq;
  }

  std::shared_ptr<Cost> urbanDriving(bool withMerges) {
    auto urban = std::make_shared<Cost>("UrbanDriving", travelCostEstimator(params->travel),
                                        arb::CostSettings{params->costHysteresis, arb::Time{0.0}});
    urban->addOption(make<FollowLane>("FollowEgoLane", RoadMode::Urban), kInterruptable)
        .addOption(changeLane("ChangeLaneLeft", geometry::Side::Left, RoadMode::Urban))
        .addOption(changeLane("ChangeLaneRight", geometry::Side::Right, RoadMode::Urban));
    if (withMerges) {
      urban->addOption(mergeIntoLane("Left", geometry::Side::Left)).addOption(mergeIntoLane("Right", geometry::Side::Right));
    }
    return urban;
  }
};

}  // namespace

arb::Verifier<Environment, Command> DrivingStack::verifier() const {
  return drivingVerifier(params ? params->verifier : VerifierParameters{}, memory);
}

std::unique_ptr<DrivingGraph> DrivingStack::graph(arb::GraphOptions options) const {
  return std::make_unique<DrivingGraph>(root, verifier(), options);
}

DrivingStack automatedDrivingStack(const Parameters& parameters) {
  Builder b{std::make_shared<const Parameters>(parameters)};
  auto avoid = std::make_shared<Cost>("AvoidCollisionInLastResort", expectedDamageEstimator());
  avoid->addOption(b.make<EmergencyStop>("EmergencyStop")).addOption(b.make<EvadeObject>("EvadeObject"));

  auto parking = std::make_shared<PriorityArb>("Parking");
  parking->addOption(b.make<Parking>("LeaveGarage", Parking::Kind::LeaveGarage))
      .addOption(b.make<Parking>("ParkNearGoal", Parking::Kind::ParkNearGoal));

  auto highway = std::make_shared<Cost>("HighwayDriving", travelCostEstimator(b.params->travel),
                                        arb::CostSettings{b.params->costHysteresis, arb::Time{0.0}});
  highway->addOption(b.changeLane("MergeOntoHighway", geometry::Side::Left, RoadMode::Highway, ChangeLane::Kind::OntoHighway))
      .addOption(b.make<FollowLane>("FollowHighwayLane", RoadMode::Highway), kInterruptable)
      .addOption(b.changeLane("ChangeHighwayLaneLeft", geometry::Side::Left, RoadMode::Highway))
      .addOption(b.changeLane("ChangeHighwayLaneRight", geometry::Side::Right, RoadMode::Highway))
      .addOption(b.make<ExitFromHighway>("ExitFromHighway"));

  auto root = std::make_shared<PriorityArb>("AutomatedDriving");
  root->addOption(avoid, kInterruptable)
      .addOption(parking, kInterruptable)
      .addOption(b.make<CrossIntersection>("CrossIntersection"), kInterruptable)
      .addOption(b.urbanDriving(true), kInterruptable)
      .addOption(highway, kInterruptable)
      .addOption(b.make<SafeStop>("SafeStop"));
  return {root, b.memory, b.params};
}

DrivingStack experimentStack(const Parameters& parameters) {
  Builder b{std::make_shared<const Parameters>(parameters)};
  auto root = std::make_shared<PriorityArb>("AutomatedDriving");
  root->addOption(b.make<Parking>("ParkNearGoal", Parking::Kind::ParkNearGoal), kInterruptable)
      .addOption(b.urbanDriving(false), kInterruptable)
      .addOption(b.make<SafeStop>("SafeStop"));
  return {root, b.memory, b.params};
}

std::shared_ptr<DrivingNode> automatedDrivingGraph(const Parameters& params) { return automatedDrivingStack(params).root; }
std::shared_ptr<DrivingNode> experimentGraph(const Parameters& params) { return experimentStack(params).root; }

std::optional<GraphKind> graphKindFromString(std::string_view name) {
  if (name == "full") return GraphKind::Full;
  if (name == "experiment") return GraphKind::Experiment;
  return std::nullopt;
}

DrivingStack makeStack(GraphKind kind, const Parameters& params) {
  return kind == GraphKind::Full ? automatedDrivingStack(params) : experimentStack(params);
}

}  // namespace arbiter::behaviors
