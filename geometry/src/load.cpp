#include "arbiter/geometry/load.hpp"

#include <pugixml.hpp>

#include <fstream>
#include <iterator>

#include "xml_util.hpp"

namespace arbiter::geometry {

MapFormat detectFormat(const std::filesystem::path& path) {
  pugi::xml_document doc;
  // Only the root element matters; parse_minimal keeps this cheap.
  const pugi::xml_parse_result parsed = doc.load_file(path.c_str(), pugi::parse_minimal);
  std::string problem;
  std::optional<long> line;
  if (!parsed) {
    if (parsed.status == pugi::status_file_not_found || parsed.status == pugi::status_io_error) {
      problem = "cannot open the file";
    } else {
      problem = std::string("not well-formed XML: ") + parsed.description();
      std::ifstream in(path, std::ios::binary);
      const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
      line = detail::lineOfOffset(text.data(), text.size(), parsed.offset);
    }
  } else {
    const std::string root = doc.document_element().name();
    if (root == "osm") return MapFormat::Lanelet2;
    if (root == "commonRoad") return MapFormat::CommonRoad;
    problem = "root element <" + root + "> is neither <osm> (Lanelet2) nor <commonRoad>";
  }
  throw MapLoadError({{LoadIssue::Severity::Error, path.string(), "", std::nullopt, problem, line}});
}

namespace {
/// Either format; loadLanelet2 says how a Lanelet2 file is projected.
template <typename LoadLanelet2>
LoadedMap load(const std::filesystem::path& path, const LoadOptions& options, LoadLanelet2&& loadLanelet2) {
  LoadedMap loaded;
  loaded.format = detectFormat(path);
  if (loaded.format == MapFormat::CommonRoad) {
    loaded.scenario = loadCommonRoad(path, options);
    loaded.issues = loaded.scenario->issues;
  } else {
    MapLoadResult result = loadLanelet2();
    loaded.lanelet2 = std::move(result.map);
    loaded.issues = std::move(result.issues);
    loaded.projection = result.projection;
  }
  return loaded;
}
}  // namespace

LoadedMap loadMap(const std::filesystem::path& path, const Projector& projector,
                  const LoadOptions& options) {
  return load(path, options, [&] { return loadLanelet2(path, projector, options); });
}

LoadedMap loadMap(const std::filesystem::path& path, const LoadOptions& options) {
  return load(path, options, [&] { return loadLanelet2(path, options); });
}

MapSummary summarize(const LoadedMap& loaded) {
  const LaneletMap& map = loaded.map();
  MapSummary s;
  s.format = map.format();
  s.points = map.points().size();
  s.lineStrings = map.lineStrings().size();
  s.lanelets = map.lanelets().size();
  for (const Lanelet& l : map.lanelets()) ++s.laneletsBySubtype[l.subtype];
  s.areas = map.areas().size();
  for (const Area& a : map.areas()) ++s.areasBySubtype[a.subtype.empty() ? "unknown" : a.subtype];
  s.regulatoryElements = map.regulatoryElements().size();
  for (const RegulatoryElement& r : map.regulatoryElements()) {
    ++s.regulatoryElementsByKind[r.kind == RegulatoryElement::Kind::Other ? r.subtype : toString(r.kind)];
  }
  s.intersections = map.intersections().size();
  for (const Lanelet& l : map.lanelets()) {
    s.stopLines += l.stopLine ? 1 : 0;
    s.twoWayLanelets += l.oneWay ? 0 : 1;
    s.degenerateLanelets += l.degenerate ? 1 : 0;
  }
  s.bounds = map.bounds();
  if (loaded.scenario) {
    std::size_t dynamic = 0;
    std::size_t setBased = 0;
    for (const Obstacle& o : loaded.scenario->obstacles) {
      dynamic += o.dynamic ? 1 : 0;
      setBased += o.initial.exact() ? 0 : 1;
      for (const ObstacleState& state : o.trajectory) setBased += state.exact() ? 0 : 1;
    }
    s.setBasedStates = setBased;
    s.dynamicObstacles = dynamic;
    s.staticObstacles = loaded.scenario->obstacles.size() - dynamic;
    s.planningProblems = loaded.scenario->planningProblems.size();
    s.timeStep = loaded.scenario->timeStep;
  }
  return s;
}

}  // namespace arbiter::geometry
