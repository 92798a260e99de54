#include "arbiter/behaviors/emergency.hpp"

#include <limits>

namespace arbiter::behaviors {

EmergencyStop::EmergencyStop(std::string name, std::shared_ptr<const Parameters> params,
                             std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)) {}
bool EmergencyStop::invocation(const Environment&, Time) { return false; }
bool EmergencyStop::commitment(const Environment&, Time) { return false; }
Command EmergencyStop::command(const Environment&, Time) { return failed("emergency stop is not invocable yet"); }

EvadeObject::EvadeObject(std::string name, std::shared_ptr<const Parameters> params, std::shared_ptr<SharedMemory> memory)
    : DrivingBehavior(std::move(name), std::move(params), std::move(memory)) {}
bool EvadeObject::invocation(const Environment&, Time) { return false; }
bool EvadeObject::commitment(const Environment&, Time) { return false; }
Command EvadeObject::command(const Environment&, Time) { return failed("evasion is not invocable yet"); }

arbitration::CostEstimator<Environment, Command> expectedDamageEstimator() {
  return [](const Environment&, const Command& c, arbitration::Time) {
    return c.damage ? c.damage->total : std::numeric_limits<double>::quiet_NaN();
  };
}

}  // namespace arbiter::behaviors
