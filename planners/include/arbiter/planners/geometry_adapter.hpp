#pragma once
// Adapters from the geometry module's types to the planners' inputs: a corridor of
// FollowEgoLane / ChangeLane (geometry::Corridor) becomes a CorridorProblem, a
// geometry::PredictedObject an ObjectPrediction.

#include <string>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/planners/types.hpp"

namespace arbiter::planners {

/// Bounds, reference line and speed limits of the corridor (no leaders or stops: the behavior
/// adds the objects it flags). Ego state as given.
CorridorProblem toCorridorProblem(const geometry::Corridor& corridor, const EgoState& ego);

/// The prediction re-timed relative to the ego's time (the planners' convention).
ObjectPrediction toObjectPrediction(const geometry::PredictedObject& object, double egoTime);

}  // namespace arbiter::planners
