#pragma once
// Loading a map file of either format, told apart by its root element (<osm> or <commonRoad>),
// and a summary of what it holds (the counts `arbiter map info` prints).

#include <cstddef>
#include <filesystem>
#include <map>
#include <optional>
#include <string>

#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/projection.hpp"

namespace arbiter::geometry {

enum class MapFormat { Lanelet2, CommonRoad };

/// Detects the format from the root element; throws MapLoadError if it is neither.
MapFormat detectFormat(const std::filesystem::path& path);

struct LoadedMap {
  MapFormat format = MapFormat::Lanelet2;
  /// For CommonRoad: the scenario (its map is scenario->map); for Lanelet2 empty.
  std::optional<Scenario> scenario;
  std::optional<LaneletMap> lanelet2;
  std::vector<LoadIssue> issues;
  std::optional<ProjectionInfo> projection;  ///< Lanelet2: how it was projected
  const LaneletMap& map() const { return scenario ? scenario->map : *lanelet2; }
};

/// Loads either format; Lanelet2 files are projected with projector.
LoadedMap loadMap(const std::filesystem::path& path, const Projector& projector,
                  const LoadOptions& options = {});
/// Loads either format; Lanelet2 files are projected as options.origin and .projection say.
LoadedMap loadMap(const std::filesystem::path& path, const LoadOptions& options);

struct MapSummary {
  std::string format;
  std::size_t points = 0;
  std::size_t lineStrings = 0;
  std::size_t lanelets = 0;
  std::map<std::string, std::size_t> laneletsBySubtype;
  std::size_t areas = 0;
  std::map<std::string, std::size_t> areasBySubtype;
  std::size_t regulatoryElements = 0;
  std::map<std::string, std::size_t> regulatoryElementsByKind;
  std::size_t intersections = 0;       ///< declared by the file (CommonRoad <intersection>)
  std::size_t stopLines = 0;           ///< lanelets with a stop line of their own (CommonRoad)
  std::size_t twoWayLanelets = 0;      ///< drivable both ways (oneWay false)
  std::size_t degenerateLanelets = 0;  ///< bounds that could not be cleaned: left out of routing
  BoundingBox bounds;
  // CommonRoad only
  std::optional<std::size_t> dynamicObstacles;
  std::optional<std::size_t> staticObstacles;
  std::optional<std::size_t> planningProblems;
  std::optional<std::size_t> setBasedStates;  ///< obstacle states with a position set or an interval
  std::optional<double> timeStep;
};

MapSummary summarize(const LoadedMap& loaded);

}  // namespace arbiter::geometry
