#pragma once
// Second loading stage for Lanelet2 maps: raw OSM model -> semantic LaneletMap. Lanelets need
// a left and a right way of at least two nodes. Bounds are re-oriented as Lanelet2 does: the
// left one when it runs against the right one (about half the lanelets of Lanelet2's example
// map store it so), then both when the left bound would otherwise lie on the right.
// Multipolygon relations become areas (their outer ways are joined into closed rings),
// regulatory_element relations become regulatory elements. Speed limits and lane-change
// permissions follow Lanelet2's German vehicle traffic rules unless the map says otherwise.

#include <filesystem>
#include <optional>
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
  /// Lanelet2 files loaded without a projector: the origin (default: suggestedOrigin of the
  /// file) and the projection (default Auto: UTM in the origin's zone, as Lanelet2 does, where
  /// every node lies in the UTM band within 4 degrees of the zone's central meridian;
  /// otherwise a transverse Mercator around the origin).
  std::optional<GeoPoint> origin;
  ProjectionKind projection = ProjectionKind::Auto;
};

struct MapLoadResult {
  LaneletMap map;
  std::vector<LoadIssue> issues;  ///< warnings (and, when not strict, the skipped errors)
  std::optional<ProjectionInfo> projection;  ///< the projection used (nullopt: a custom projector)
};

MapLoadResult loadLanelet2(const std::filesystem::path& path, const Projector& projector,
                           const LoadOptions& options = {});
/// Projected as options.origin and options.projection say.
MapLoadResult loadLanelet2(const std::filesystem::path& path, const LoadOptions& options);
/// The second stage alone, from an already parsed OSM file.
MapLoadResult buildLanelet2Map(const osm::File& file, const Projector& projector,
                               const LoadOptions& options = {},
                               std::vector<LoadIssue> issues = {});
MapLoadResult buildLanelet2Map(const osm::File& file, const LoadOptions& options,
                               std::vector<LoadIssue> issues = {});

/// The origin a map's own coordinates suggest: the south-west corner of its nodes, rounded down
/// to a tenth of a degree (for Lanelet2's example map lat 49, lon 8.4, the origin its examples
/// use); nullopt for a file without nodes.
std::optional<GeoPoint> suggestedOrigin(const osm::File& file);

}  // namespace arbiter::geometry
