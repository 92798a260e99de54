#pragma once
// Names the simulation module uses from geometry (metres, radians, map ids).

#include "arbiter/geometry/types.hpp"

namespace arbiter::simulation {

using geometry::Id;
using geometry::Point2;
using geometry::Pose2;

}  // namespace arbiter::simulation
