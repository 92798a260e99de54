#pragma once
// SVG drawing of a lanelet map: areas, lanelets (filled by subtype), their bounds styled by line
// type (curbs, solid, dashed, virtual), and optionally a route, corridors, boxes (obstacles,
// ego), markers and the traffic rules of a TrafficRuleIndex. North is up; one SVG user unit is one metre scaled to the requested width.

#include <optional>
#include <ostream>
#include <string>
#include <vector>

#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/map.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/traffic_rules.hpp"

namespace arbiter::geometry {

/// A line drawn over the map (a trajectory, a path, a corridor's reference), in metres.
struct SvgPolyline {
  std::vector<Point2> points;
  std::string colour = "#1060d0";
  double widthPixels = 3.0;
  bool dashed = false;
  std::string label;  ///< written as a <title> (a tooltip)
};

struct SvgOptions {
  double widthPixels = 2000.0;
  double marginMetres = 10.0;
  std::string title;
  const Route* route = nullptr;
  std::vector<const Corridor*> corridors;
  std::vector<OrientedBox> boxes;     ///< e.g. obstacles at their initial state (red)
  std::vector<OrientedBox> egoBoxes;  ///< e.g. the ego of a planning problem (green)
  std::vector<Point2> markers;       ///< e.g. route start and goal
  std::vector<SvgPolyline> polylines;  ///< drawn last, over everything else
  std::optional<BoundingBox> viewport;  ///< part of the map to draw; all of it by default
  /// Traffic rules to draw over the map: conflict zones (orange where we yield or it is
  /// unknown, translucent), stop lines (red: light, blue: yield, black: stop), crosswalk
  /// crossings (yellow) and traffic lights (circles).
  const TrafficRuleIndex* rules = nullptr;
};

void writeSvg(std::ostream& out, const LaneletMap& map, const SvgOptions& options = {});

}  // namespace arbiter::geometry
