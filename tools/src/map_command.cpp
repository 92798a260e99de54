// `arbiter map`: inspect, route on and draw lanelet maps (Lanelet2 OSM or CommonRoad XML).
//   arbiter map info FILE                 JSON counts, bounding box
//   arbiter map route FILE --from X,Y[,YAW] --to X,Y
//   arbiter map svg FILE -o OUT.svg [--from X,Y[,YAW] --to X,Y] [--corridors] [--width PX]
// Lanelet2 files are projected around an origin taken from the map itself (or --origin
// LAT,LON), in the origin's UTM zone where that fits the map, else with a transverse Mercator
// around the origin (--projection utm|tm forces one). A bad file or argument exits 2 with the
// loader's message.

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
#include "arbiter/geometry/traffic_rules.hpp"
#include "arbiter/tools/subcommand.hpp"

#if defined(ARBITER_HAVE_SIMULATION)
namespace arbiter::tools {
int runMapGenerate(Args args);  // map_generate.cpp
}
#endif

namespace {

namespace geo = arbiter::geometry;
using arbiter::tools::kExitBadInput;
using arbiter::tools::kExitCheckFailed;
using arbiter::tools::kExitOk;

constexpr const char* kUsage =
    "usage: arbiter map info FILE\n"
    "       arbiter map rules FILE [--lanelet ID]\n"
    "       arbiter map route FILE [--from X,Y[,YAW] --to X,Y]\n"
    "       arbiter map svg FILE -o OUT.svg [--from X,Y[,YAW] --to X,Y] [--corridors]\n"
    "                       [--rules] [--view MINX,MINY,MAXX,MAXY] [--whole-map]\n"
    "                       [--width PIXELS]\n"
    "       arbiter map generate --out FILE   (the embedded town as a Lanelet2 file)\n"
    "Every command but generate also takes [--origin LAT,LON] [--projection auto|utm|tm]\n"
    "[--lenient].\n\n"
    "FILE is a Lanelet2 OSM map or a CommonRoad 2018b/2020a scenario. Coordinates are\n"
    "metres in the map frame; YAW in radians. Lanelet2 files are projected around\n"
    "--origin, by default the south-west corner of the map's nodes rounded down to 0.1\n"
    "degrees (49,8.4 for Lanelet2's example map), in that origin's UTM zone where the map\n"
    "fits it (auto, utm), else (or with tm) with a transverse Mercator around the origin.\n\n"
    "  info      prints counts as JSON\n"
    "  rules     prints the traffic rules as JSON: lights, intersections, and per directed\n"
    "            lanelet its stop lines, conflicts with priority and crosswalks\n"
    "  route     prints the shortest route (lanelet ids, length, lane changes) as JSON; for\n"
    "            a CommonRoad scenario without --from/--to, from the first planning\n"
    "            problem's initial state to its goal\n"
    "  svg       draws lanelets, areas, a legend and a scale bar, and with --from/--to the\n"
    "            route with its corridors (follow-lane, and lane-change ones where allowed);\n"
    "            the drawing then shows the route's surroundings unless --whole-map;\n"
    "            --rules adds conflicts, stop lines, crosswalks and lights; --view draws\n"
    "            only that box\n"
    "  generate  writes the embedded town\n\n"
    "A file with errors is refused (exit 2) unless --lenient: then what can be used is\n"
    "loaded and every element left out is named in a warning.\n";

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
  std::optional<geo::GeoPoint> origin;
  geo::ProjectionKind projection = geo::ProjectionKind::Auto;
  std::optional<geo::Point2> from;
  std::optional<double> yaw;
  std::optional<geo::Point2> to;
  std::optional<geo::Id> lanelet;
  bool corridors = false;
  bool lenient = false;
  bool drawRules = false;
  std::optional<geo::BoundingBox> view;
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
      if (v.size() != 2 || std::abs(v[0]) > 90.0 || std::abs(v[1]) > 180.0) {
        throw UsageError("--origin needs LAT,LON in degrees");
      }
      o.origin = geo::GeoPoint{v[0], v[1]};
    } else if (a == "--projection") {
      const std::string_view v = value();
      if (v == "auto") o.projection = geo::ProjectionKind::Auto;
      else if (v == "utm") o.projection = geo::ProjectionKind::Utm;
      else if (v == "tm") o.projection = geo::ProjectionKind::TransverseMercator;
      else throw UsageError("--projection needs auto, utm or tm");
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
    } else if (a == "--lanelet") {
      const std::string_view v = value();
      geo::Id id = 0;
      const auto [end, ec] = std::from_chars(v.data(), v.data() + v.size(), id);
      if (ec != std::errc{} || end != v.data() + v.size()) throw UsageError("--lanelet needs a lanelet id");
      o.lanelet = id;
    } else if (a == "--corridors") {
      o.corridors = true;
    } else if (a == "--lenient") {
      o.lenient = true;
    } else if (a == "--rules") {
      o.drawRules = true;
    } else if (a == "--view") {
      const auto v = numbers(value(), a);
      if (v.size() != 4 || v[0] >= v[2] || v[1] >= v[3]) throw UsageError("--view needs MINX,MINY,MAXX,MAXY");
      o.view = geo::BoundingBox{{v[0], v[1]}, {v[2], v[3]}};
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
  if (o.command != "info" && o.command != "route" && o.command != "svg" && o.command != "rules") {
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
  j["intersections"] = s.intersections;
  j["stop_lines"] = s.stopLines;
  j["two_way_lanelets"] = s.twoWayLanelets;
  j["degenerate_lanelets"] = s.degenerateLanelets;
  if (s.dynamicObstacles) {
    j["obstacles"] = {{"dynamic", *s.dynamicObstacles}, {"static", *s.staticObstacles}};
    j["set_based_states"] = *s.setBasedStates;
    j["planning_problems"] = *s.planningProblems;
    j["time_step"] = *s.timeStep;
  }
  auto round = [](double v) { return std::round(v * 100.0) / 100.0; };
  j["bounding_box_m"] = {{"min_x", round(s.bounds.min.x)}, {"min_y", round(s.bounds.min.y)},
                         {"max_x", round(s.bounds.max.x)}, {"max_y", round(s.bounds.max.y)}};
  if (loaded.projection) {
    const geo::ProjectionInfo& p = *loaded.projection;
    j["projection"] = {{"kind", p.kind == geo::ProjectionKind::Utm ? "utm" : "transverse_mercator"},
                       {"origin", {p.origin.lat, p.origin.lon}}};
    if (p.kind == geo::ProjectionKind::Utm) j["projection"]["zone"] = std::to_string(p.utmZone) + (p.north ? "N" : "S");
  }
  j["warnings"] = loaded.issues.size();
  return j;
}

nlohmann::ordered_json refJson(const geo::LaneletRef& r) {
  if (!r.inverted) return r.id;
  return {{"id", r.id}, {"inverted", true}};
}

nlohmann::ordered_json priorityJson(const geo::Priority& p) {
  nlohmann::ordered_json j{{"who", geo::toString(p.who)}, {"basis", geo::toString(p.basis)}};
  if (p.source) j["source"] = *p.source;
  return j;
}

double round2(double v) { return std::round(v * 100.0) / 100.0; }

nlohmann::ordered_json laneletRulesJson(const geo::LaneletRules& r) {
  nlohmann::ordered_json j;
  j["lanelet"] = refJson(r.lanelet);
  j["speed_limit_kmh"] = round2(r.speedLimit * 3.6);
  if (r.intersection) j["intersection"] = *r.intersection;
  if (r.approaches) j["approaches"] = *r.approaches;
  if (r.turn != geo::Turn::Unknown) j["turn"] = geo::toString(r.turn);
  if (!r.trafficLights.empty()) j["traffic_lights"] = r.trafficLights;
  if (!r.stopLines.empty()) {
    auto& stops = j["stop_lines"] = nlohmann::ordered_json::array();
    for (const auto& s : r.stopLines) {
      nlohmann::ordered_json x{{"s", round2(s.s)}, {"reason", geo::toString(s.reason)}, {"source", s.source}};
      if (s.trafficLight) x["traffic_light"] = *s.trafficLight;
      if (s.atLaneletEnd) x["at_lanelet_end"] = true;
      if (s.atLaneletStart) x["at_lanelet_start"] = true;
      if (s.fallback) x["fallback"] = true;
      stops.push_back(x);
    }
  }
  if (!r.conflicts.empty()) {
    auto& conflicts = j["conflicts"] = nlohmann::ordered_json::array();
    for (const auto& c : r.conflicts) {
      nlohmann::ordered_json x{{"other", refJson(c.other)},
                               {"kind", c.kind == geo::Conflict::Kind::Merging ? "merging" : "crossing"},
                               {"ours", {round2(c.ours.min), round2(c.ours.max)}},
                               {"theirs", {round2(c.theirs.min), round2(c.theirs.max)}},
                               {"priority", priorityJson(c.priority)}};
      if (c.priority.who == geo::RightOfWay::BySignal) {
        x["both_green"] = priorityJson(c.bothGreen);
        x["lights_off"] = priorityJson(c.lightsOff);
      }
      if (!c.ourLights.empty()) x["our_lights"] = c.ourLights;
      if (!c.theirLights.empty()) x["their_lights"] = c.theirLights;
      conflicts.push_back(x);
    }
  }
  if (!r.crosswalks.empty()) {
    auto& crosswalks = j["crosswalks"] = nlohmann::ordered_json::array();
    for (const auto& c : r.crosswalks) {
      crosswalks.push_back({{"crosswalk", c.crosswalk}, {"s", {round2(c.s.min), round2(c.s.max)}}});
    }
  }
  return j;
}

nlohmann::ordered_json rulesJson(const geo::LoadedMap& loaded, const geo::TrafficRuleIndex& index,
                                 std::optional<geo::Id> only) {
  const geo::LaneletMap& map = loaded.map();
  nlohmann::ordered_json j;
  j["file"] = map.source();
  if (!only) {
    auto& lights = j["traffic_lights"] = nlohmann::ordered_json::array();
    for (const auto& l : index.trafficLights()) {
      nlohmann::ordered_json x{{"id", l.id}, {"active", l.active}};
      if (l.position) x["position"] = {round2(l.position->x), round2(l.position->y)};
      if (!l.direction.empty()) x["direction"] = l.direction;
      if (l.program) {
        auto& phases = x["program"]["phases"] = nlohmann::ordered_json::array();
        for (const auto& p : l.program->phases) phases.push_back({{"color", geo::toString(p.color)}, {"duration_s", round2(p.duration)}});
        x["program"]["time_offset_s"] = round2(l.program->timeOffset);
      }
      auto& controls = x["controls"] = nlohmann::ordered_json::array();
      for (const auto& r : l.controls) controls.push_back(refJson(r));
      auto& conflicting = x["conflicting"] = nlohmann::ordered_json::array();
      for (const auto& c : l.conflicting) conflicting.push_back({{"light", c.light}, {"permissive", c.permissive}});
      lights.push_back(x);
    }
    auto& intersections = j["intersections"] = nlohmann::ordered_json::array();
    for (const auto& x : index.intersections()) {
      nlohmann::ordered_json y{{"id", x.id}, {"declared", x.declared}};
      auto& inside = y["lanelets"] = nlohmann::ordered_json::array();
      for (const auto& r : x.lanelets) inside.push_back(refJson(r));
      auto& incoming = y["incoming"] = nlohmann::ordered_json::array();
      for (const auto& r : x.incoming) incoming.push_back(refJson(r));
      y["traffic_lights"] = x.trafficLights;
      y["crosswalks"] = x.crosswalks;
      intersections.push_back(y);
    }
  }
  auto& lanelets = j["lanelets"] = nlohmann::ordered_json::array();
  for (const auto& r : index.lanelets()) {
    if (only && r.lanelet.id != *only) continue;
    const bool plain = r.stopLines.empty() && r.conflicts.empty() && r.crosswalks.empty() &&
                       r.trafficLights.empty() && !r.intersection && !r.approaches;
    if (plain && !only) continue;  // the speed limit alone is in every lanelet of `map info`
    nlohmann::ordered_json x = laneletRulesJson(r);
    if (only) {
      // Asked for one lanelet: its neighbourhood too, to read the rules against.
      const geo::DirectedLanelet& d = map.directedAt(r.lanelet);
      for (const auto& [key, list] : {std::pair{"predecessors", &d.predecessors}, std::pair{"successors", &d.successors}}) {
        auto& refs = x[key] = nlohmann::ordered_json::array();
        for (const auto& ref : *list) refs.push_back(refJson(ref));
      }
    }
    lanelets.push_back(x);
  }
  // The loader's warnings and the rules that could not be read as written.
  auto& issues = j["issues"] = nlohmann::ordered_json::array();
  for (const auto& i : loaded.issues) issues.push_back(i.describe());
  for (const auto& i : index.issues()) issues.push_back(i.describe());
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
#if defined(ARBITER_HAVE_SIMULATION)
  if (!args.empty() && args[0] == "generate") return arbiter::tools::runMapGenerate(args.subspan(1));
#endif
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
    geo::LoadOptions options;
    options.origin = o.origin;
    options.projection = o.projection;
    options.strict = !o.lenient;
    loaded = geo::loadMap(o.file, options);
  } catch (const geo::MapLoadError& e) {
    std::cerr << "arbiter map: " << e.what() << '\n';
    if (e.issues().size() > 1) geo::writeIssues(std::cerr, e.issues(), 20);
    return kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "arbiter map: " << e.what() << '\n';
    return kExitBadInput;
  }
  const geo::LaneletMap& map = loaded->map();
  // What could not be used is named, never dropped silently.
  const std::size_t leftOut = geo::reportLoadIssues(std::cerr, "arbiter map", o.file, loaded->issues);

  if (o.command == "info") {
    nlohmann::ordered_json j = info(*loaded);
    if (o.lenient) j["left_out"] = leftOut;
    std::cout << j.dump(2) << '\n';
    return kExitOk;
  }
  if (o.command == "rules") {
    const geo::TrafficRuleIndex index(map);
    if (o.lanelet && map.lanelet(*o.lanelet) == nullptr) {
      std::cerr << "arbiter map: " << o.file << ": no lanelet " << *o.lanelet << '\n';
      return kExitBadInput;
    }
    std::cout << rulesJson(*loaded, index, o.lanelet).dump(2) << '\n';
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
    // A point on a degenerate lanelet: say so, since its warning is why nothing routes there.
    auto degenerateAt = [&](geo::Point2 p) {
      std::string text;
      for (const geo::Id id : locator.containing(p)) {
        const geo::Lanelet* l = map.lanelet(id);
        if (l != nullptr && l->degenerate && l->vehicleAccess) {
          text += (text.empty() ? " (it lies on lanelet " : ", ") + std::to_string(id);
        }
      }
      return text.empty() ? text : text + ", left out of routing: its bounds could not be cleaned)";
    };
    if (!q.startFound) {
      std::cerr << "arbiter map: " << o.file << ": start " << where(*o.from)
                << (o.yaw ? " (with that heading)" : "") << " is not on a lanelet cars may drive"
                << degenerateAt(*o.from) << '\n';
      return kExitBadInput;
    }
    if (!q.goalFound) {
      std::cerr << "arbiter map: " << o.file << ": goal " << where(*o.to) << " is not on a lanelet cars may drive"
                << degenerateAt(*o.to) << '\n';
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
  std::optional<geo::TrafficRuleIndex> rules;
  if (o.drawRules) {
    rules.emplace(map);
    svg.rules = &*rules;
  }
  if (o.view) svg.viewport = o.view;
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
