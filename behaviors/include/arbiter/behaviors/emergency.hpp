#pragma once
// AvoidCollisionInLastResort = cost by expected damage {EmergencyStop, EvadeObject}.

#include <memory>
#include <string>

#include "arbiter/arbitration/arbitrator.hpp"
#include "arbiter/behaviors/driving_behaviors.hpp"

namespace arbiter::behaviors {

/// EmergencyStop: full braking along the lane when a collision is predicted.
class EmergencyStop final : public DrivingBehavior {
 public:
  EmergencyStop(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;
};

/// EvadeObject: a lateral evasive maneuver around a predicted collision.
class EvadeObject final : public DrivingBehavior {
 public:
  EvadeObject(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory);
  bool invocation(const Environment& env, Time now) override;
  bool commitment(const Environment& env, Time now) override;
  Command command(const Environment& env, Time now) override;
};

/// The cost of AvoidCollisionInLastResort: the command's expected damage (NaN, so a failed
/// option, when the command carries none).
arbitration::CostEstimator<Environment, Command> expectedDamageEstimator();

}  // namespace arbiter::behaviors
