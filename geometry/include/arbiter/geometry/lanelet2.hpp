#pragma once
// Second loading stage for Lanelet2 maps: raw OSM model -> semantic LaneletMap. Lanelets need
// a left and a right way of at least two nodes. Bounds are re-oriented as Lanelet2 does: the
// left one when it runs against the right one (about half the lanelets of Lanelet2's example
// map store it so), then both when the left bound would otherwise lie on the right.
// Multipolygon relations become areas (their outer ways are joined into closed rings),
// regulatory_element relations become regulatory elements. Speed limits and lane-change
// permissions follow Lanelet2's German vehicle traffic rules unless the map says otherwise.

#include <filesystem>
#include <vector>

#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/osm.hpp"
#include "arbiter/geometry/projection.hpp"

namespace arbiter::geometry {

struct LoadOptions {
  /// Throw MapLoadError if the file has any error (default). When false, broken elements are
  /// left out and every problem is returned in LoadResult::issues, never silently.
  bool strict = true;
  /// Speed limit (m/s) when neither the map nor the traffic rules give one.
  double defaultSpeedLimit = 50.0 / 3.6;
};

struct MapLoadResult {
  LaneletMap map;
  std::vector<LoadIssue> issues;  ///< warnings (and, when not strict, the skipped errors)
};

MapLoadResult loadLanelet2(const std::filesystem::path& path, const Projector& projector,
                           const LoadOptions& options = {});
/// The second stage alone, from an already parsed OSM file.
MapLoadResult buildLanelet2Map(const osm::File& file, const Projector& projector,
                               const LoadOptions& options = {},
                               std::vector<LoadIssue> issues = {});

}  // namespace arbiter::geometry
