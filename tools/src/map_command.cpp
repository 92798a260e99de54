// `arbiter map`: inspect, route on and draw lanelet maps (Lanelet2 OSM or CommonRoad XML).
//   arbiter map info FILE                 JSON counts, bounding box
//   arbiter map route FILE --from X,Y[,YAW] --to X,Y
//   arbiter map svg FILE -o OUT.svg [--from X,Y[,YAW] --to X,Y] [--corridors] [--width PX]
// Lanelet2 files are projected with a UTM projector (--origin LAT,LON, default 49,8.4 as in
// Lanelet2's examples). A bad file or argument exits 2 with the loader's message.

#if defined(ARBITER_HAVE_GEOMETRY)

#include <nlohmann/json.hpp>

#include <charconv>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/svg.hpp"
#include "arbiter/tools/subcommand.hpp"

namespace {

namespace geo = arbiter::geometry;
using arbiter::tools::kExitBadInput;
using arbiter::tools::kExitCheckFailed;
using arbiter::tools::kExitOk;

constexpr const char* kUsage =
    "usage: arbiter map info FILE [--origin LAT,LON]\n"
    "       arbiter map route FILE [--from X,Y[,YAW] --to X,Y] [--origin LAT,LON]\n"
    "       arbiter map svg FILE -o OUT.svg [--from X,Y[,YAW] --to X,Y] [--corridors]\n"
    "                       [--whole-map] [--width PIXELS] [--origin LAT,LON]\n\n"
    "FILE is a Lanelet2 OSM map or a CommonRoad 2018b/2020a scenario. Coordinates are metres in\n"
    "the map frame (Lanelet2: UTM around --origin, default 49,8.4); YAW in radians.\n"
    "info prints counts as JSON; route prints the shortest route (lanelet ids, length, lane\n"
    "changes) as JSON (for a CommonRoad scenario without --from/--to: from the first planning\n"
    "problem's initial state to its goal); svg draws lanelets, areas, and the route with its corridors (follow-lane,\n"
    "and lane-change ones where allowed) when --from/--to are given; the drawing then shows the\n"
    "route's surroundings unless --whole-map.\n";

struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

std::vector<double> numbers(std::string_view text, std::string_view option) {
  std::vector<double> out;
  while (!text.empty()) {
    const auto comma = text.find(',');
    const std::string_view part = text.substr(0, comma);
    double v = 0.0;
    const auto [end, ec] = std::from_chars(part.data(), part.data() + part.size(), v);
    if (ec != std::errc{} || end != part.data() + part.size()) {
      throw UsageError(std::string(option) + ": '" + std::string(part) + "' is not a number");
    }
    out.push_back(v);
    if (comma == std::string_view::npos) break;
    text.remove_prefix(comma + 1);
  }
  return out;
}

struct Options {
  std::string command;
  std::string file;
  std::optional<std::string> output;
  geo::GeoPoint origin = geo::kLanelet2ExampleOrigin;
  std::optional<geo::Point2> from;
  std::optional<double> yaw;
  std::optional<geo::Point2> to;
  bool corridors = false;
  bool wholeMap = false;
  double width = 2000.0;
};

Options parse(arbiter::tools::Args args) {
  Options o;
  std::vector<std::string_view> positional;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    auto value = [&]() -> std::string_view {
      if (i + 1 >= args.size()) throw UsageError(std::string(a) + " needs a value");
      return args[++i];
    };
    if (a == "--origin") {
      const auto v = numbers(value(), a);
      if (v.size() != 2) throw UsageError("--origin needs LAT,LON");
      o.origin = {v[0], v[1]};
    } else if (a == "--from") {
      const auto v = numbers(value(), a);
      if (v.size() != 2 && v.size() != 3) throw UsageError("--from needs X,Y or X,Y,YAW");
      o.from = geo::Point2{v[0], v[1]};
      if (v.size() == 3) o.yaw = v[2];
    } else if (a == "--to") {
      const auto v = numbers(value(), a);
      if (v.size() != 2) throw UsageError("--to needs X,Y");
      o.to = geo::Point2{v[0], v[1]};
    } else if (a == "-o" || a == "--output") {
      o.output = std::string(value());
    } else if (a == "--width") {
      const auto v = numbers(value(), a);
      if (v.size() != 1 || v[0] < 100.0 || v[0] > 20000.0) throw UsageError("--width needs 100..20000 pixels");
      o.width = v[0];
    } else if (a == "--corridors") {
      o.corridors = true;
    } else if (a == "--whole-map") {
      o.wholeMap = true;
    } else if (!a.empty() && a.front() == '-') {
      throw UsageError("unknown option '" + std::string(a) + "'");
    } else {
      positional.push_back(a);
    }
  }
  if (positional.size() != 2) throw UsageError("expected a command (info, route, svg) and a FILE");
  o.command = positional[0];
  o.file = positional[1];
  if (o.command != "info" && o.command != "route" && o.command != "svg") {
    throw UsageError("unknown map command '" + o.command + "'");
  }

  if (o.command == "svg" && !o.output) throw UsageError("svg needs -o OUT.svg");
  if (o.from.has_value() != o.to.has_value()) throw UsageError("--from and --to go together");
  return o;
}

nlohmann::ordered_json counts(const std::map<std::string, std::size_t>& m) {
  nlohmann::ordered_json j = nlohmann::ordered_json::object();
  for (const auto& [k, v] : m) j[k] = v;
  return j;
}

nlohmann::ordered_json info(const geo::LoadedMap& loaded) {
  const geo::MapSummary s = geo::summarize(loaded);
  nlohmann::ordered_json j;
  j["file"] = loaded.map().source();
  j["format"] = s.format;
  j["points"] = s.points;
  j["line_strings"] = s.lineStrings;
  j["lanelets"] = {{"total", s.lanelets}, {"by_subtype", counts(s.laneletsBySubtype)}};
  j["areas"] = {{"total", s.areas}, {"by_subtype", counts(s.areasBySubtype)}};
  j["regulatory_elements"] = {{"total", s.regulatoryElements},
                              {"by_kind", counts(s.regulatoryElementsByKind)}};
  if (s.dynamicObstacles) {
    j["obstacles"] = {{"dynamic", *s.dynamicObstacles}, {"static", *s.staticObstacles}};
    j["planning_problems"] = *s.planningProblems;
    j["time_step"] = *s.timeStep;
  }
  auto round = [](double v) { return std::round(v * 100.0) / 100.0; };
  j["bounding_box_m"] = {{"min_x", round(s.bounds.min.x)}, {"min_y", round(s.bounds.min.y)},
                         {"max_x", round(s.bounds.max.x)}, {"max_y", round(s.bounds.max.y)}};
  j["warnings"] = loaded.issues.size();
  return j;
}

const char* maneuverName(geo::Maneuver m) {
  switch (m) {
    case geo::Maneuver::Follow: return "follow";
    case geo::Maneuver::LaneChangeLeft: return "lane_change_left";
    case geo::Maneuver::LaneChangeRight: return "lane_change_right";
  }
  return "follow";
}

nlohmann::ordered_json routeJson(const geo::Route& route) {
  nlohmann::ordered_json j;
  j["lanelets"] = nlohmann::ordered_json::array();
  for (const auto& step : route.path()) j["lanelets"].push_back(step.lanelet.id);
  nlohmann::ordered_json steps = nlohmann::ordered_json::array();
  for (const auto& step : route.path()) {
    nlohmann::ordered_json s{{"lanelet", step.lanelet.id}, {"via", maneuverName(step.via)},
                             {"lane_changes_needed", route.laneChangesNeeded(step.lanelet).value_or(-1)}};
    if (step.lanelet.inverted) s["inverted"] = true;
    steps.push_back(s);
  }
  j["length_m"] = std::round(route.length() * 10.0) / 10.0;
  j["lane_changes"] = route.laneChanges();
  j["steps"] = steps;
  j["route_lanelets"] = route.lanelets().size();
  return j;
}

int runMap(arbiter::tools::Args args) {
  for (const auto a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return kExitOk;
    }
  }
  Options o;
  try {
    o = parse(args);
  } catch (const UsageError& e) {
    std::cerr << "arbiter map: " << e.what() << "\n\n" << kUsage;
    return kExitBadInput;
  }
  std::optional<geo::LoadedMap> loaded;
  std::error_code ec;
  if (std::filesystem::is_directory(o.file, ec)) {  // the loaders would fail reading it, with no file named
    std::cerr << "arbiter map: " << o.file << ": is a directory, not a map file\n";
    return kExitBadInput;
  }
  try {
    const geo::UtmProjector projector(o.origin);
    loaded = geo::loadMap(o.file, projector);
  } catch (const geo::MapLoadError& e) {
    std::cerr << "arbiter map: " << e.what() << '\n';
    if (e.issues().size() > 1) {
      for (const auto& issue : e.issues()) std::cerr << "  " << issue.describe() << '\n';
    }
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "arbiter map: " << e.what() << '\n';
    return kExitBadInput;
  }
  const geo::LaneletMap& map = loaded->map();

  if (o.command == "info") {
    std::cout << info(*loaded).dump(2) << '\n';
    return kExitOk;
  }

  const geo::RoutingGraph graph(map);
  const geo::LaneletLocator locator(map);
  std::optional<geo::Route> route;
  if (o.from) {
    const geo::RouteQuery q = geo::planRoute(graph, locator, *o.from, o.yaw, *o.to);
    auto where = [](geo::Point2 p) {
      std::ostringstream text;
      text << p.x << ',' << p.y;
      return text.str();
    };
    if (!q.startFound) {
      std::cerr << "arbiter map: " << o.file << ": start " << where(*o.from)
                << (o.yaw ? " (with that heading)" : "") << " is not on a lanelet cars may drive\n";
      return kExitBadInput;
    }
    if (!q.goalFound) {
      std::cerr << "arbiter map: " << o.file << ": goal " << where(*o.to)
                << " is not on a lanelet cars may drive\n";
      return kExitBadInput;
    }
    if (!q.route) {
      std::cerr << "arbiter map: " << o.file << ": no route from " << where(*o.from) << " to "
                << where(*o.to) << '\n';
      return kExitCheckFailed;
    }
    route = q.route;
  } else if (loaded->scenario && !loaded->scenario->planningProblems.empty()) {
    // CommonRoad: route the first planning problem, from its initial state to its goal lanelets
    // (or the lanelets under its goal shapes).
    const geo::PlanningProblem& p = loaded->scenario->planningProblems.front();
    const geo::Pose2 start{p.initial.position, p.initial.orientation};
    std::vector<geo::LaneletRef> goals;
    for (const auto& g : p.goals) {
      for (geo::Id id : g.lanelets) goals.push_back({id, false});
      for (const auto& shape : g.areas) {
        for (geo::Id id : locator.containing(shape.centre)) goals.push_back({id, false});
      }
    }
    const geo::RouteQuery q = geo::planRoute(graph, locator, start.position, start.yaw, goals);
    route = q.route;
    if (!route && o.command == "route") {
      std::cerr << "arbiter map: " << o.file << ": planning problem " << p.id
                << (goals.empty()    ? " has no goal position"
                    : !q.startFound ? " starts off the drivable lanelets"
                                    : " has no route to its goal")
                << "; give --from and --to\n";
      return goals.empty() || !q.startFound ? kExitBadInput : kExitCheckFailed;
    }
    if (route) {
      o.from = start.position;
      o.to = map.directedAt(route->goal()).centre.pointAt(0.5 * map.directedAt(route->goal()).centre.length());
    }
  } else if (o.command == "route") {
    std::cerr << "arbiter map: route needs --from and --to\n\n" << kUsage;
    return kExitBadInput;
  }

  if (o.command == "route") {
    std::cout << routeJson(*route).dump(2) << '\n';
    return kExitOk;
  }

  // svg
  geo::SvgOptions svg;
  svg.widthPixels = o.width;
  svg.title = map.source() + " (" + map.format() + ")";
  std::vector<geo::Corridor> corridors;
  if (route) {
    svg.route = &*route;
    svg.markers = {*o.from, *o.to};
    if (!o.wholeMap) {
      geo::BoundingBox view;
      for (const auto& r : route->lanelets()) {
        view.extend(map.directedAt(r.lanelet).left.bounds());
        view.extend(map.directedAt(r.lanelet).right.bounds());
      }
      svg.viewport = view.inflated(40.0);
    }
    svg.title += ": route of " + std::to_string(route->path().size()) + " lanelets, " +
                 std::to_string(static_cast<int>(route->length())) + " m, " +
                 std::to_string(route->laneChanges()) + " lane change(s)";
    if (o.corridors) {
      const geo::LaneletRef start = route->start();
      if (auto c = geo::followLaneCorridor(map, *route, start)) corridors.push_back(*c);
      for (const geo::Side side : {geo::Side::Left, geo::Side::Right}) {
        if (auto c = geo::laneChangeCorridor(map, *route, start, side, 60.0)) corridors.push_back(*c);
      }
    }
  }
  for (const auto& c : corridors) svg.corridors.push_back(&c);
  if (loaded->scenario) {
    for (const auto& obstacle : loaded->scenario->obstacles) {
      const geo::PredictedObject p = geo::toPredictedObject(obstacle, loaded->scenario->timeStep);
      svg.boxes.push_back({p.prediction.front().pose.position, p.prediction.front().pose.yaw, p.length, p.width});
    }
    // Planning problems carry no ego shape: draw a typical car at the initial state.
    const geo::VehicleShape car;
    for (const auto& problem : loaded->scenario->planningProblems) {
      svg.egoBoxes.push_back({problem.initial.position, problem.initial.orientation, car.length, car.width});
    }
  }
  std::ofstream out(*o.output);
  if (!out) {
    std::cerr << "arbiter map: cannot write " << *o.output << '\n';
    return kExitBadInput;
  }
  geo::writeSvg(out, map, svg);
  std::cout << "wrote " << *o.output << " (" << map.lanelets().size() << " lanelets, "
            << map.areas().size() << " areas" << (route ? ", route" : "") << ", " << corridors.size()
            << " corridor(s))\n";
  return kExitOk;
}

}  // namespace

ARBITER_SUBCOMMAND(map, "inspect, route and draw lanelet maps (Lanelet2, CommonRoad)", runMap);

#endif  // ARBITER_HAVE_GEOMETRY
