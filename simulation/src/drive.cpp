#include "arbiter/simulation/drive.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <iomanip>
#include <limits>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "arbiter/geometry/errors.hpp"
#include "arbiter/geometry/load.hpp"
#include "arbiter/geometry/svg.hpp"
#include "arbiter/simulation/random.hpp"

namespace arbiter::simulation {

namespace {

/// The setup of one of the town's default routes: start, route and the parking goal.
DriveSetup townSetup(const TownRoute& r) {
  const Town town = generateTown();
  DriveSetup s;
  s.map = behaviors::DrivingMap::create(loadTown(town));
  s.mapName = "town";
  s.origin = town.info.origin;
  auto route = townRoute(s.map->routing(), r);
  if (!route) throw std::logic_error("town: the default route '" + r.name + "' does not exist");
  s.route = std::make_shared<const geometry::Route>(std::move(*route));
  for (const Id id : r.via) s.via.push_back({id, false});
  s.start = r.start;
  s.parkingGoal = behaviors::ParkingGoal{r.parking.pose, r.parking.area};
  return s;
}

/// The driving direction of a lanelet cars may use (its own first), or nullopt.
std::optional<geometry::LaneletRef> drivable(const geometry::RoutingGraph& routing, Id id) {
  for (const bool inverted : {false, true}) {
    const geometry::LaneletRef ref{id, inverted};
    if (routing.routable(ref)) return ref;
  }
  return std::nullopt;
}

/// The start pose: 2 m into the route's first lanelet (or its middle when shorter than 4 m).
Pose2 startOf(const geometry::LaneletMap& map, const geometry::Route& route) {
  const auto& centre = map.directedAt(route.start()).centre;
  const double s = std::min(2.0, 0.5 * centre.length());
  return {centre.pointAt(s), centre.headingAt(s)};
}

std::string number(double v, int digits = 1) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << v;
  return s.str();
}

/// Colours of the behaviors, by their first appearance in the drive (a qualitative palette).
constexpr std::array<const char*, 12> kPalette{"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b",
                                               "#e377c2", "#7f7f7f", "#bcbd22", "#17becf", "#393b79", "#637939"};

/// The behaviors in the order of the graph's nodes, those that were active only.
std::vector<std::string> activeBehaviors(const Simulation& sim) {
  std::vector<std::string> names;
  for (const auto& n : sim.structure()) {
    if (std::any_of(sim.records().begin(), sim.records().end(), [&](const TickRecord& r) { return r.behavior == n.name; })) {
      names.push_back(n.name);
    }
  }
  return names;
}

std::string colourOf(const std::vector<std::string>& names, const std::string& name) {
  const auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) return "#000000";
  return kPalette[static_cast<std::size_t>(it - names.begin()) % kPalette.size()];
}

std::string escape(const std::string& text) {
  std::string out;
  for (const char c : text) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

}  // namespace

DriveSetup scenarioSetup(const DriveRequest& request) {
  if (!request.mapFile.empty() || request.from || request.randomRoute) {
    throw DriveInputError("--scenario drives on the town (no --map, --from or --random-route)");
  }
  const Town town = generateTown();
  DriveSetup s;
  s.map = behaviors::DrivingMap::create(loadTown(town));
  s.mapName = "town";
  s.origin = town.info.origin;
  const auto drive = townScenarioDrive(request.scenario, town.info, s.map->map());
  if (!drive) {
    throw DriveInputError("unknown scenario '" + request.scenario + "' (valid: " + townScenarioList() + ")");
  }
  auto route = s.map->routing().routeThrough(drive->via);
  if (!route) throw std::logic_error("town: the route of scenario '" + request.scenario + "' does not exist");
  s.route = std::make_shared<const geometry::Route>(std::move(*route));
  s.via = drive->via;
  s.start = drive->start;
  s.startSpeed = drive->startSpeed;
  return s;
}

SimulationConfig scenarioConfig(const std::string& scenario) {
  const auto* info = findTownScenario(scenario);
  if (info == nullptr) throw DriveInputError("unknown scenario '" + scenario + "' (valid: " + townScenarioList() + ")");
  SimulationConfig c;
  c.graph = behaviors::GraphKind::Full;
  c.scenario = scenario;
  c.traffic.vehicles = 0;
  c.traffic.pedestrians = 0;
  c.timeLimit = info->duration;
  return c;
}

DriveSetup makeDriveSetup(const DriveRequest& request) {
  const bool custom = request.from || request.to || request.randomRoute;
  if (request.from.has_value() != request.to.has_value()) throw DriveInputError("--from and --to go together");
  if (request.from && request.randomRoute) throw DriveInputError("--from/--to and --random-route exclude each other");
  if (!request.scenario.empty()) return scenarioSetup(request);
  if (request.mapFile.empty() && !custom) {
    const TownInfo info = generateTown().info;
    return townSetup(request.graph == behaviors::GraphKind::Full ? info.full : info.experiment);
  }
  DriveSetup s;
  if (request.mapFile.empty()) {
    const Town town = generateTown();
    s.map = behaviors::DrivingMap::create(loadTown(town));
    s.origin = town.info.origin;
  } else {
    geometry::LoadOptions options;
    options.strict = !request.lenient;
    options.origin = request.origin;
    geometry::LoadedMap loaded;
    try {
      loaded = geometry::loadMap(request.mapFile, options);
    } catch (const geometry::MapLoadError& e) {
      throw DriveInputError(e.what());
    } catch (const std::exception& e) {
      throw DriveInputError(request.mapFile + ": " + e.what());
    }
    if (loaded.projection) s.origin = loaded.projection->origin;
    s.mapName = request.mapFile;
    s.lenient = request.lenient;
    s.loadIssues = std::move(loaded.issues);
    s.map = behaviors::DrivingMap::create(loaded.scenario ? std::move(loaded.scenario->map) : std::move(*loaded.lanelet2));
  }
  const auto& map = s.map->map();
  const auto& routing = s.map->routing();
  const std::string where = request.mapFile.empty() ? std::string("the town") : request.mapFile;
  if (map.lanelets().empty()) throw DriveInputError(where + ": the map has no lanelets");
  std::optional<geometry::Route> route;
  if (request.from) {
    const auto from = drivable(routing, *request.from);
    const auto to = drivable(routing, *request.to);
    if (map.lanelet(*request.from) == nullptr) throw DriveInputError(where + ": no lanelet " + std::to_string(*request.from) + " (--from)");
    if (map.lanelet(*request.to) == nullptr) throw DriveInputError(where + ": no lanelet " + std::to_string(*request.to) + " (--to)");
    if (!from) throw DriveInputError(where + ": lanelet " + std::to_string(*request.from) + " (--from) is not drivable by cars");
    if (!to) throw DriveInputError(where + ": lanelet " + std::to_string(*request.to) + " (--to) is not drivable by cars");
    s.via = {*from, *to};
    route = routing.routeThrough(s.via);
    if (!route) {
      throw DriveInputError(where + ": no route from lanelet " + std::to_string(*request.from) + " to lanelet " +
                            std::to_string(*request.to));
    }
  } else {
    // A random route: of 64 seeded draws of start and goal, the longest route that exists.
    std::vector<geometry::LaneletRef> refs;
    for (const auto& l : map.lanelets()) {
      if (const auto r = drivable(routing, l.id)) refs.push_back(*r);
    }
    if (refs.empty()) throw DriveInputError(where + ": no lanelet of the map is drivable by cars");
    Random random(request.randomRoute.value_or(1));
    for (int i = 0; i < 64; ++i) {
      const std::vector<geometry::LaneletRef> via{refs[random.index(refs.size())], refs[random.index(refs.size())]};
      if (via[0] == via[1]) continue;
      auto r = routing.routeThrough(via);
      if (r && (!route || r->length() > route->length())) {
        route = std::move(r);
        s.via = via;
      }
    }
    if (!route) throw DriveInputError(where + ": no two lanelets of the map are connected by a route");
  }
  s.route = std::make_shared<const geometry::Route>(std::move(*route));
  s.start = startOf(map, *s.route);
  return s;
}

std::string summaryJson(const Summary& s) {
  using nlohmann::json;
  const auto finite = [](double v) -> json { return std::isfinite(v) ? json(v) : json(nullptr); };
  json j;
  j["map"] = s.map;
  j["graph"] = s.graph;
  j["scenario"] = s.scenario;
  j["scenario_status"] = s.scenarioStatus;
  j["seed"] = s.seed;
  j["traffic_vehicles"] = s.trafficVehicles;
  j["pedestrians"] = s.pedestrians;
  j["route_length_m"] = s.routeLength;
  j["distance_m"] = s.distance;
  j["sim_time_s"] = s.simTime;
  j["wall_time_s"] = s.wallTime;
  j["realtime_factor"] = s.realtimeFactor;
  j["ticks"] = s.ticks;
  j["ticks_without_decision"] = s.ticksWithoutDecision;
  j["goal_reached"] = s.goalReached;
  j["end"] = s.end;
  j["collisions"] = s.collisions;
  j["collision_details"] = s.collisionDetails;
  j["offroad_ticks"] = s.offroadTicks;
  j["red_light_violations"] = s.redLightViolations;
  j["contract_breaches"] = s.contractBreaches;
  j["invariant_violations"] = s.invariantViolations;
  j["violation_details"] = s.violationDetails;
  j["min_ttc_s"] = finite(s.minTtc);  // null: nothing ever closed in on the ego
  j["max_abs_jerk"] = s.maxAbsJerk;
  j["lane_changes"] = s.laneChanges;
  j["behaviors"] = s.behaviors;
  return j.dump(2) + "\n";
}

int exitCode(const Summary& s) {
  const bool failed = s.collisions > 0 || s.offroadTicks > 0 || s.ticksWithoutDecision > 0 || s.invariantViolations > 0 ||
                      s.contractBreaches > 0;
  return failed ? 1 : 0;
}

void writeTimelineSvg(std::ostream& out, const Simulation& sim) {
  const auto& recs = sim.records();
  const auto names = activeBehaviors(sim);
  const double tEnd = recs.empty() ? 1.0 : std::max(1.0, recs.back().time + sim.config().decisionPeriod);
  double vMax = 1.0;
  for (const auto& r : recs) vMax = std::max(vMax, std::abs(r.ego.speed) * 3.6);
  vMax = 10.0 * std::ceil(vMax / 10.0);
  const double left = 190.0, width = 1000.0, row = 22.0, top = 40.0;
  const double bandsHeight = row * static_cast<double>(std::max<std::size_t>(1, names.size()));
  const double speedTop = top + bandsHeight + 30.0, speedHeight = 160.0;
  const double height = speedTop + speedHeight + 50.0;
  const auto x = [&](double t) { return left + width * t / tEnd; };
  const auto ySpeed = [&](double v) { return speedTop + speedHeight * (1.0 - v / vMax); };
  out << "<?xml version='1.0' encoding='UTF-8'?>\n<svg xmlns='http://www.w3.org/2000/svg' width='" << left + width + 30
      << "' height='" << height << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='#ffffff'/>\n";
  out << "<text x='" << left << "' y='22' font-size='15'>Active behavior over time (" << escape(sim.summary().graph)
      << " graph, " << escape(sim.summary().map) << ")</text>\n";
  // One row per behavior, a bar where it was active.
  for (std::size_t i = 0; i < names.size(); ++i) {
    const double y = top + row * static_cast<double>(i);
    out << "<text x='" << left - 6 << "' y='" << y + row * 0.7 << "' text-anchor='end'>" << escape(names[i]) << "</text>\n";
    out << "<line x1='" << left << "' x2='" << left + width << "' y1='" << y + row << "' y2='" << y + row
        << "' stroke='#eeeeee'/>\n";
  }
  std::size_t i = 0;
  while (i < recs.size()) {
    std::size_t j = i;
    while (j + 1 < recs.size() && recs[j + 1].behavior == recs[i].behavior) ++j;
    const auto it = std::find(names.begin(), names.end(), recs[i].behavior);
    const double t0 = recs[i].time, t1 = recs[j].time + sim.config().decisionPeriod;
    if (it != names.end()) {
      const double y = top + row * static_cast<double>(it - names.begin());
      out << "<rect x='" << number(x(t0), 2) << "' y='" << y + 3 << "' width='" << number(std::max(0.5, x(t1) - x(t0)), 2)
          << "' height='" << row - 6 << "' fill='" << colourOf(names, recs[i].behavior) << "'><title>" << escape(recs[i].behavior)
          << " " << number(t0) << "-" << number(t1) << " s</title></rect>\n";
    } else {
      // No decision: a red mark across all rows.
      out << "<rect x='" << number(x(t0), 2) << "' y='" << top << "' width='" << number(std::max(0.5, x(t1) - x(t0)), 2)
          << "' height='" << bandsHeight << "' fill='#ff0000' opacity='0.4'><title>no decision</title></rect>\n";
    }
    i = j + 1;
  }
  // Decision points: where the active behavior changed.
  for (const auto& r : recs) {
    if (!r.decisionPoint || r.tick == 1) continue;
    out << "<line x1='" << number(x(r.time), 2) << "' x2='" << number(x(r.time), 2) << "' y1='" << top << "' y2='"
        << speedTop + speedHeight << "' stroke='#000000' stroke-opacity='0.25' stroke-width='0.7'/>\n";
    out << "<circle cx='" << number(x(r.time), 2) << "' cy='" << ySpeed(std::abs(r.ego.speed) * 3.6)
        << "' r='2.5' fill='#000000'><title>" << number(r.time) << " s: " << escape(r.behavior) << "</title></circle>\n";
  }
  // Speed below.
  out << "<rect x='" << left << "' y='" << speedTop << "' width='" << width << "' height='" << speedHeight
      << "' fill='none' stroke='#999999'/>\n";
  for (double v = 0.0; v <= vMax + 1e-9; v += vMax > 60.0 ? 20.0 : 10.0) {
    out << "<text x='" << left - 6 << "' y='" << ySpeed(v) + 4 << "' text-anchor='end'>" << number(v, 0) << "</text>\n";
    out << "<line x1='" << left << "' x2='" << left + width << "' y1='" << ySpeed(v) << "' y2='" << ySpeed(v)
        << "' stroke='#eeeeee'/>\n";
  }
  out << "<text x='" << 20 << "' y='" << speedTop + speedHeight / 2 << "'>speed (km/h)</text>\n<polyline fill='none' stroke='#000000' stroke-width='1.2' points='";
  const std::size_t stride = std::max<std::size_t>(1, recs.size() / 2000);
  for (std::size_t k = 0; k < recs.size(); k += stride) {
    out << number(x(recs[k].time), 2) << "," << number(ySpeed(std::abs(recs[k].ego.speed) * 3.6), 2) << " ";
  }
  out << "'/>\n";
  const double tickStep = tEnd > 600 ? 120.0 : tEnd > 120 ? 60.0 : 10.0;
  for (double t = 0.0; t <= tEnd + 1e-9; t += tickStep) {
    out << "<text x='" << number(x(t), 1) << "' y='" << speedTop + speedHeight + 16 << "' text-anchor='middle'>" << number(t, 0)
        << "</text>\n";
  }
  out << "<text x='" << left + width / 2 << "' y='" << speedTop + speedHeight + 36 << "' text-anchor='middle'>time (s); "
      << "black lines and dots: decision points</text>\n</svg>\n";
}

void writeMapSvg(std::ostream& out, const Simulation& sim) {
  const auto& map = sim.setup().map->map();
  const auto& recs = sim.records();
  const auto names = activeBehaviors(sim);
  geometry::SvgOptions o;
  o.widthPixels = 2400.0;
  o.title = "Drive of the " + sim.summary().graph + " graph on " + sim.summary().map;
  o.route = sim.setup().route.get();
  // The other agents first, thin and grey; then the ego's path, one polyline per behavior stretch.
  for (const auto& track : sim.agentTracks()) {
    if (track.points.size() < 2) continue;
    geometry::SvgPolyline line;
    line.points = track.points;
    line.colour = track.type == behaviors::ObjectType::Pedestrian ? "#c08040" : "#808080";
    line.widthPixels = 1.0;
    line.label = std::string(behaviors::toString(track.type)) + " " + std::to_string(track.id);
    o.polylines.push_back(std::move(line));
  }
  std::size_t i = 0;
  while (i < recs.size()) {
    std::size_t j = i;
    while (j + 1 < recs.size() && recs[j + 1].behavior == recs[i].behavior) ++j;
    geometry::SvgPolyline line;
    for (std::size_t k = i; k <= std::min(j + 1, recs.size() - 1); ++k) line.points.push_back(recs[k].ego.pose.position);
    if (line.points.size() == 1) line.points.push_back(line.points.front());
    line.colour = recs[i].behavior.empty() ? "#ff0000" : colourOf(names, recs[i].behavior);
    line.widthPixels = 4.0;
    line.label = (recs[i].behavior.empty() ? std::string("no decision") : recs[i].behavior) + " from " + number(recs[i].time) + " s";
    o.polylines.push_back(std::move(line));
    i = j + 1;
  }
  if (!recs.empty()) o.markers = {recs.front().ego.pose.position, recs.back().ego.pose.position};
  std::ostringstream svg;
  geometry::writeSvg(svg, map, o);
  std::string text = svg.str();
  // Overlays in the map's frame (writeSvg's: metres from the top left of the bounds plus margin).
  const auto box = map.bounds().inflated(o.marginMetres);
  const double w = box.max.x - box.min.x;
  const double px = w / o.widthPixels;  // metres per pixel
  const auto mx = [&](Point2 p) { return number(p.x - box.min.x, 2); };
  const auto my = [&](Point2 p) { return number(box.max.y - p.y, 2); };
  std::ostringstream extra;
  extra << "<g id='lane_changes'>\n";
  for (const auto& lc : sim.laneChanges()) {
    extra << "<circle cx='" << mx(lc.position) << "' cy='" << my(lc.position) << "' r='" << number(7 * px, 2)
          << "' fill='none' stroke='" << (lc.left ? "#000000" : "#ffffff") << "' stroke-width='" << number(2.5 * px, 2)
          << "'><title>lane change " << (lc.left ? "left" : "right") << " at " << number(lc.time) << " s</title></circle>\n";
  }
  extra << "</g>\n<g id='legend' font-family='sans-serif' font-size='" << number(14 * px, 2) << "'>\n";
  const double lx = 10 * px, ly0 = 10 * px, lh = 20 * px;
  const std::size_t entries = names.size() + 3;
  extra << "<rect x='" << number(lx - 4 * px, 2) << "' y='" << number(ly0 - 4 * px, 2) << "' width='" << number(260 * px, 2)
        << "' height='" << number(lh * static_cast<double>(entries) + 8 * px, 2) << "' fill='#ffffff' opacity='0.85' stroke='#999999' stroke-width='"
        << number(px, 2) << "'/>\n";
  const auto entry = [&](std::size_t k, const std::string& colour, const std::string& label, bool circle) {
    const double y = ly0 + lh * static_cast<double>(k) + lh / 2;
    if (circle) {
      extra << "<circle cx='" << number(lx + 14 * px, 2) << "' cy='" << number(y, 2) << "' r='" << number(6 * px, 2)
            << "' fill='#888888' stroke='" << colour << "' stroke-width='" << number(2.5 * px, 2) << "'/>\n";
    } else {
      extra << "<line x1='" << number(lx, 2) << "' x2='" << number(lx + 28 * px, 2) << "' y1='" << number(y, 2) << "' y2='"
            << number(y, 2) << "' stroke='" << colour << "' stroke-width='" << number(4 * px, 2) << "'/>\n";
    }
    extra << "<text x='" << number(lx + 36 * px, 2) << "' y='" << number(y + 5 * px, 2) << "'>" << escape(label) << "</text>\n";
  };
  for (std::size_t k = 0; k < names.size(); ++k) entry(k, colourOf(names, names[k]), names[k], false);
  entry(names.size(), "#808080", "other vehicles", false);
  entry(names.size() + 1, "#000000", "lane change left", true);
  entry(names.size() + 2, "#ffffff", "lane change right", true);
  // A scale bar of a round length about a tenth of the width.
  double bar = 1.0;
  while (bar * 10.0 < 0.1 * w) bar *= 10.0;
  if (bar * 5.0 < 0.1 * w) bar *= 5.0;
  else if (bar * 2.0 < 0.1 * w) bar *= 2.0;
  const double h = box.max.y - box.min.y;
  const double bx = w - bar - 20 * px, by = h - 20 * px;
  extra << "</g>\n<g id='scale'><rect x='" << number(bx - 6 * px, 2) << "' y='" << number(by - 22 * px, 2) << "' width='"
        << number(bar + 12 * px, 2) << "' height='" << number(30 * px, 2) << "' fill='#ffffff' opacity='0.85'/>\n<line x1='"
        << number(bx, 2) << "' x2='" << number(bx + bar, 2) << "' y1='" << number(by, 2) << "' y2='" << number(by, 2)
        << "' stroke='#000000' stroke-width='" << number(3 * px, 2) << "'/>\n<text x='" << number(bx + bar / 2, 2) << "' y='"
        << number(by - 6 * px, 2) << "' text-anchor='middle' font-family='sans-serif' font-size='" << number(14 * px, 2) << "'>"
        << number(bar, 0) << " m</text></g>\n";
  const auto end = text.rfind("</svg>");
  text.insert(end == std::string::npos ? text.size() : end, extra.str());
  out << text;
}

}  // namespace arbiter::simulation
