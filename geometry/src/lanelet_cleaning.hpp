#pragma once
// Cleaning lanelet bounds at load (private to geometry/src), shared by both loaders: repeated
// points are removed, a bound end bent back behind the lanelet's start or end edge (its outline
// then crosses itself) is dropped, and what cannot be cleaned — a bound shorter than 1 cm, a bound
// that crosses itself, bounds that cross each other — marks the lanelet degenerate, which keeps it
// out of routing. Every change and every degenerate lanelet is returned as a warning message.

#include <cstddef>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "arbiter/geometry/map.hpp"

namespace arbiter::geometry::detail {

/// Cleans l.left and l.right (already oriented along the lanelet) in place and sets
/// l.degenerate; the caller recomputes the centre line. Returns the warnings, one per change.
std::vector<std::string> cleanLaneletBounds(Lanelet& l);

/// The first two non-adjacent segments of a polyline that cross each other (both strictly on
/// either side of the other), if any, as 0-based segment indices. Quadratic, but bounds have tens
/// of vertices.
std::optional<std::pair<std::size_t, std::size_t>> firstSelfCrossing(const std::vector<Point2>& pts);

}  // namespace arbiter::geometry::detail
