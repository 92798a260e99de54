// Harnesses of the geometry module's map readers: the OSM reader (first stage), the Lanelet2
// loader (both stages) and the CommonRoad loader.

#include <atomic>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/osm.hpp"
#include "harness.hpp"

namespace arbiter::fuzz {

namespace geo = arbiter::geometry;

namespace {

void expectFinite(geo::Point2 p, const std::string& what) {
  if (!std::isfinite(p.x) || !std::isfinite(p.y)) throw HarnessFailure(what + " has a non-finite coordinate");
}

// What a loaded map promises its users (corridors, routing, the planners): lanelets with two
// bounds of at least two finite points, finite speed limits.
void checkMap(const geo::LaneletMap& map) {
  for (const auto& l : map.lanelets()) {
    const std::string name = "lanelet " + std::to_string(l.id);
    if (l.left.size() < 2 || l.right.size() < 2) throw HarnessFailure(name + " has a bound of fewer than 2 points");
    for (const auto& p : l.left.points()) expectFinite(p, name + " left bound");
    for (const auto& p : l.right.points()) expectFinite(p, name + " right bound");
    for (const auto& p : l.centre.points()) expectFinite(p, name + " centre line");
    if (!std::isfinite(l.speedLimit) || l.speedLimit < 0.0) throw HarnessFailure(name + " has speed limit " + std::to_string(l.speedLimit));
  }
  (void)map.bounds();
  (void)map.directedLanelets();
}

void checkIssues(const std::vector<geo::LoadIssue>& issues) {
  for (const auto& issue : issues) {
    if (issue.message.empty()) throw HarnessFailure("a load issue without a message: " + issue.describe());
  }
}

// The CommonRoad loader reads files only: one scratch file per process.
std::filesystem::path scratchFile(const char* suffix) {
  const auto dir = std::filesystem::exists("/dev/shm") ? std::filesystem::path("/dev/shm") : std::filesystem::temp_directory_path();
  return dir / ("arbiter-fuzz-" + std::to_string(::getpid()) + suffix);
}

}  // namespace

void osmReader(std::string_view input) {
  std::vector<geo::LoadIssue> issues;
  const geo::osm::File file = geo::osm::parseString(std::string(input), "fuzz.osm", issues);
  checkIssues(issues);
  for (const auto& [id, way] : file.ways) {
    if (way.id != id) throw HarnessFailure("way stored under another id");
  }
  (void)geo::suggestedOrigin(file);
}

void lanelet2Loader(std::string_view input) {
  std::vector<geo::LoadIssue> issues;
  const geo::osm::File file = geo::osm::parseString(std::string(input), "fuzz.osm", issues);
  for (const bool strict : {true, false}) {
    geo::LoadOptions options;
    options.strict = strict;
    try {
      const auto result = geo::buildLanelet2Map(file, options, issues);
      if (strict && geo::hasErrors(result.issues)) throw HarnessFailure("strict loading returned a map with errors");
      checkIssues(result.issues);
      checkMap(result.map);
    } catch (const geo::MapLoadError& e) {
      if (!geo::hasErrors(e.issues())) throw HarnessFailure(std::string("MapLoadError without an error: ") + e.what());
    }
  }
}

void commonroadLoader(std::string_view input) {
  static const std::filesystem::path path = scratchFile(".xml");
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(input.data(), static_cast<std::streamsize>(input.size()));
  }
  for (const bool strict : {true, false}) {
    geo::LoadOptions options;
    options.strict = strict;
    try {
      const geo::Scenario scenario = geo::loadCommonRoad(path, options);
      if (strict && geo::hasErrors(scenario.issues)) throw HarnessFailure("strict loading returned a scenario with errors");
      checkIssues(scenario.issues);
      checkMap(scenario.map);
      for (const auto& o : scenario.obstacles) {
        expectFinite(o.initial.position, "obstacle " + std::to_string(o.id));
        for (const auto& s : o.trajectory) expectFinite(s.position, "obstacle " + std::to_string(o.id) + " trajectory");
        (void)geo::area(o.shape);
        (void)geo::centroid(o.shape);
      }
    } catch (const geo::MapLoadError& e) {
      if (!geo::hasErrors(e.issues())) throw HarnessFailure(std::string("MapLoadError without an error: ") + e.what());
    }
  }
}

}  // namespace arbiter::fuzz
