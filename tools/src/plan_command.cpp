// `arbiter plan`: plans a trajectory through a corridor with the optimizing corridor planner
// (planners/) and draws corridor, trajectory and speed profile as SVG. The scenario is the
// issue's example (curved two-lane road, leader ahead) or one given by options.

#if defined(ARBITER_HAVE_PLANNERS)

#include <algorithm>
#include <array>
#include <charconv>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "arbiter/planners/corridor_planner.hpp"
#include "arbiter/planners/scenarios.hpp"
#include "arbiter/planners/trajectory_check.hpp"
#include "arbiter/tools/subcommand.hpp"

namespace {

namespace pl = arbiter::planners;
using arbiter::tools::kExitBadInput;
using arbiter::tools::kExitCheckFailed;
using arbiter::tools::kExitOk;

constexpr const char* kUsage =
    "usage: arbiter plan [options]\n\n"
    "Plans a 5 s trajectory (50 steps of 0.1 s) through a corridor with the Ipopt corridor\n"
    "planner, checks it with the independent constraint checker and writes an SVG of the\n"
    "corridor, the trajectory (footprints every 0.5 s) and the speed profile.\n"
    "Default scenario: curved two-lane road (radius 120 m, 50 km/h), leader 35 m ahead at\n"
    "30 km/h. Units throughout: m, km/h for speeds, m/s^2 for accelerations.\n\n"
    "options (range in brackets):\n"
    "  --out FILE, -o FILE SVG to write (default plan.svg)\n"
    "  --json              print the result as JSON on standard output\n"
    "  --radius M          radius of the left curve, 0 = straight (default 120) [0, or 55 to 100000]\n"
    "  --speed KMH         ego speed (default 50) [0 to 144]\n"
    "  --limit KMH         speed limit (default 50) [1 to 144]\n"
    "  --leader-gap M      centre distance to the leader (default 35) [5 to 250]\n"
    "  --leader-speed KMH  leader speed (default 30) [0 to 144]\n"
    "  --no-leader         no leader\n"
    "  --stop-at M         virtual stop object this far ahead of the ego's centre\n"
    "                      [2.4 to 250: ahead of the ego's front]\n"
    "  --offset M          ego's lateral offset from its lane centre, left > 0 [-1.75 to 1.75]\n"
    "  --all-lanes         corridor over both lanes (else only the ego lane)\n"
    "  --width M           corridor width override, e.g. 1.7 to see an infeasible corridor\n"
    "                      [0.5 to 20]\n"
    "Numbers are decimal (1.5, 2e1); hexadecimal, inf and nan are refused.\n"
    "exit codes: 0 planned and checked, 1 no feasible trajectory or a check failed, 2 bad usage\n";

struct Frame {
  double minX, maxY, scale, left, top;
  std::string p(const Eigen::Vector2d& q) const {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << left + (q.x() - minX) * scale << ','
      << top + (maxY - q.y()) * scale;
    return s.str();
  }
};

std::string polyline(const Frame& f, const std::vector<Eigen::Vector2d>& pts, const std::string& style) {
  std::string out = "<polyline fill=\"none\" " + style + " points=\"";
  for (const auto& q : pts) out += f.p(q) + ' ';
  return out + "\"/>\n";
}

std::string box(const Frame& f, const Eigen::Vector2d& c, double heading, double length, double width,
                const std::string& style) {
  const Eigen::Vector2d d(std::cos(heading), std::sin(heading)), n(-d.y(), d.x());
  const double hl = 0.5 * length, hw = 0.5 * width;
  std::string out = "<polygon " + style + " points=\"";
  const std::array<Eigen::Vector2d, 4> corners{Eigen::Vector2d(c + hl * d + hw * n), Eigen::Vector2d(c - hl * d + hw * n),
                                               Eigen::Vector2d(c - hl * d - hw * n), Eigen::Vector2d(c + hl * d - hw * n)};
  for (const auto& q : corners) {
    out += f.p(q) + ' ';
  }
  return out + "\"/>\n";
}

void writeSvg(std::ostream& svg, const pl::RoadScenario& scenario, const pl::PlanResult& result,
              const pl::VehicleParameters& vehicle, const std::string& title) {
  const auto& problem = scenario.problem;
  // Map view over the part of the road the horizon reaches.
  std::vector<Eigen::Vector2d> view{problem.ego.position};
  if (result.trajectory) {
    for (const auto& q : result.trajectory->points) view.push_back(q.position);
  }
  for (const auto& l : problem.leaders) view.push_back(l.poses.front().position);
  for (const auto& s : problem.stops) view.push_back(s.position);
  double minX = 1e9, maxX = -1e9, minY = 1e9, maxY = -1e9;
  for (const auto& q : view) {
    minX = std::min(minX, q.x() - 15.0);
    maxX = std::max(maxX, q.x() + 25.0);
    minY = std::min(minY, q.y() - 10.0);
    maxY = std::max(maxY, q.y() + 12.0);
  }
  const double width = 1100.0;
  const double scale = (width - 40.0) / std::max(maxX - minX, maxY - minY);
  const double mapHeight = (maxY - minY) * scale + 40.0;
  const Frame f{minX, maxY, scale, 20.0, 50.0};
  const double plotTop = 50.0 + mapHeight + 30.0, plotHeight = 220.0;
  const double height = plotTop + plotHeight + 60.0;
  svg << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << width << "\" height=\"" << height
      << "\" font-family=\"sans-serif\" font-size=\"13\">\n"
      << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
      << "<text x=\"20\" y=\"28\" font-size=\"16\">" << title << "</text>\n";
  // Corridor as a filled polygon, lane markings, reference line.
  std::string corridor = "<polygon fill=\"#cfe8ff\" stroke=\"#3a7bd5\" stroke-width=\"1.5\" points=\"";
  for (const auto& q : problem.leftBound) corridor += f.p(q) + ' ';
  for (auto it = problem.rightBound.rbegin(); it != problem.rightBound.rend(); ++it) corridor += f.p(*it) + ' ';
  svg << corridor << "\"/>\n";
  for (const auto& m : scenario.laneMarkings) {
    svg << polyline(f, m, "stroke=\"#888\" stroke-width=\"1\" stroke-dasharray=\"6,4\"");
  }
  svg << polyline(f, problem.reference, "stroke=\"#3a7bd5\" stroke-width=\"1\" stroke-dasharray=\"2,3\"");
  for (const auto& s : problem.stops) {
    const Eigen::Vector2d n(-std::sin(s.heading), std::cos(s.heading));
    svg << polyline(f, {s.position - 1.75 * n, s.position + 1.75 * n}, "stroke=\"#d00\" stroke-width=\"4\"");
  }
  // Labels stay inside the picture: a label near an edge is anchored at that edge.
  const auto label = [&](const Eigen::Vector2d& at, const std::string& text) {
    const double x = f.left + (at.x() - minX) * scale, y = f.top + (maxY - at.y()) * scale;
    const double halfText = 3.2 * static_cast<double>(text.size());  // font-size 11: about 6.4 px a character
    const char* anchor = x - halfText < 2.0 ? "start" : x + halfText > width - 2.0 ? "end" : "middle";
    const double ax = anchor[0] == 's' ? std::max(x, 2.0) : anchor[0] == 'e' ? std::min(x, width - 2.0) : x;
    std::ostringstream xy;  // a stream of its own: the SVG stream's number format stays as it is
    xy << std::fixed << std::setprecision(1) << "x=\"" << ax << "\" y=\"" << y << '"';
    svg << "<text " << xy.str() << " font-size=\"11\" text-anchor=\"" << anchor << "\">" << text << "</text>\n";
  };
  if (result.trajectory) {
    const auto& pts = result.trajectory->points;
    for (std::size_t k = 0; k < pts.size(); k += 5) {
      svg << box(f, pts[k].position, pts[k].heading, vehicle.length, vehicle.width,
                 k == 0 ? "fill=\"#2a9d8f\" stroke=\"#1d6f65\"" : "fill=\"#2a9d8f\" fill-opacity=\"0.25\" stroke=\"#1d6f65\"");
    }
    std::vector<Eigen::Vector2d> line;
    for (const auto& q : pts) line.push_back(q.position);
    svg << polyline(f, line, "stroke=\"#e63946\" stroke-width=\"2\"");
    label(pts.front().position + Eigen::Vector2d(0.0, -3.2), "ego t=0");
    label(pts.back().position + Eigen::Vector2d(0.0, -3.2), "ego t=5 s");
  } else {
    svg << box(f, problem.ego.position, problem.ego.heading, vehicle.length, vehicle.width,
               "fill=\"#999\" stroke=\"#333\"");
    label(problem.ego.position + Eigen::Vector2d(0.0, -3.2), "ego (no trajectory)");
  }
  // Leaders: now (solid) and at the horizon's end (dashed), drawn over the ego's footprints.
  for (const auto& l : problem.leaders) {
    const auto& now = l.poses.front();
    svg << box(f, now.position, now.heading, l.length, l.width, "fill=\"#f4a261\" fill-opacity=\"0.8\" stroke=\"#a0522d\"");
    label(now.position + Eigen::Vector2d(0.0, 2.6), "leader t=0");
    const auto& later = l.poses[std::min<std::size_t>(l.poses.size() - 1, 50)];
    svg << box(f, later.position, later.heading, l.length, l.width,
               "fill=\"none\" stroke=\"#a0522d\" stroke-dasharray=\"4,3\"");
    label(later.position + Eigen::Vector2d(0.0, 2.6), "leader t=5 s");
  }
  // Scale bar.
  svg << polyline(f, {{minX + 2.0, minY + 2.0}, {minX + 12.0, minY + 2.0}}, "stroke=\"black\" stroke-width=\"3\"")
      << "<text x=\"" << f.left + 2.0 * scale << "\" y=\"" << f.top + (maxY - minY - 3.0) * scale << "\">10 m</text>\n";

  // Speed profile.
  const double plotLeft = 70.0, plotWidth = width - 110.0;
  const double tMax = 5.0;
  constexpr double kKmh = 3.6;  // the plot shows speeds in km/h, as the command line does
  double vMax = problem.ego.speed * kKmh;
  for (double v : problem.speedObjective) vMax = std::max(vMax, v * kKmh);
  for (const auto& l : problem.leaders) vMax = std::max(vMax, l.poses.front().speed * kKmh);
  const double vStep = vMax > 60.0 ? 20.0 : 10.0;
  vMax = std::ceil((vMax + 1.0) / vStep) * vStep;
  // The acceleration axis spans the planner's hard bounds, in steps of 2 m/s^2.
  const double aLow = std::floor(vehicle.minAcceleration / 2.0) * 2.0, aHigh = std::ceil(vehicle.maxAcceleration / 2.0) * 2.0;
  const auto accelToPlot = [&](double a) { return (std::clamp(a, aLow, aHigh) - aLow) / (aHigh - aLow) * vMax; };
  const auto px = [&](double t, double v) {
    std::ostringstream s;
    s << std::fixed << std::setprecision(1) << plotLeft + t / tMax * plotWidth << ','
      << plotTop + plotHeight - v / vMax * plotHeight;
    return s.str();
  };
  svg << "<rect x=\"" << plotLeft << "\" y=\"" << plotTop << "\" width=\"" << plotWidth << "\" height=\""
      << plotHeight << "\" fill=\"none\" stroke=\"black\"/>\n";
  for (int t = 0; t <= 5; ++t) {
    svg << "<text x=\"" << plotLeft + t / tMax * plotWidth - 4 << "\" y=\"" << plotTop + plotHeight + 18 << "\">" << t
        << "</text>\n";
  }
  for (double v = 0.0; v <= vMax + 1e-9; v += vStep) {
    svg << "<text x=\"" << plotLeft - 30 << "\" y=\"" << plotTop + plotHeight - v / vMax * plotHeight + 4 << "\">"
        << v << "</text>\n"
        << "<line x1=\"" << plotLeft << "\" x2=\"" << plotLeft + plotWidth << "\" y1=\""
        << plotTop + plotHeight - v / vMax * plotHeight << "\" y2=\"" << plotTop + plotHeight - v / vMax * plotHeight
        << "\" stroke=\"#eee\"/>\n";
  }
  svg << "<text x=\"" << plotLeft + plotWidth / 2 - 20 << "\" y=\"" << plotTop + plotHeight + 38 << "\">time [s]</text>\n"
      << "<text x=\"15\" y=\"" << plotTop - 10 << "\">speed [km/h]: ego (red), speed limit (blue dashed), leader (orange dashed); "
         "acceleration [m/s^2] (green, right axis)</text>\n";
  for (double a = aLow; a <= aHigh + 1e-9; a += 2.0) {
    svg << "<text x=\"" << plotLeft + plotWidth + 6 << "\" y=\"" << plotTop + plotHeight - accelToPlot(a) / vMax * plotHeight + 4
        << "\" fill=\"#2a9d8f\">" << a << "</text>\n";
  }
  if (!problem.speedObjective.empty()) {
    const double limit = problem.speedObjective.front() * kKmh;
    svg << "<polyline fill=\"none\" stroke=\"#3a7bd5\" stroke-dasharray=\"6,4\" points=\"" << px(0, limit) << ' '
        << px(tMax, limit) << "\"/>\n";
  }
  for (const auto& l : problem.leaders) {
    const double v = l.poses.front().speed * kKmh;
    svg << "<polyline fill=\"none\" stroke=\"#f4a261\" stroke-dasharray=\"6,4\" points=\"" << px(0, v) << ' '
        << px(tMax, v) << "\"/>\n";
  }
  if (result.trajectory) {
    std::string speed, accel;
    for (const auto& q : result.trajectory->points) {
      const double t = q.time - problem.ego.time;
      speed += px(t, q.speed * kKmh) + ' ';
      accel += px(t, accelToPlot(q.acceleration)) + ' ';
    }
    svg << "<polyline fill=\"none\" stroke=\"#e63946\" stroke-width=\"2\" points=\"" << speed << "\"/>\n"
        << "<polyline fill=\"none\" stroke=\"#2a9d8f\" stroke-width=\"1.5\" points=\"" << accel << "\"/>\n";
  }
  svg << "</svg>\n";
}

// Decimal numbers only: std::stod also reads hexadecimal ("0x10" is 16), which no user means.
bool parseNumber(std::string_view text, double& out) {
  if (text.empty() || text.front() == '+') return false;
  const char* end = text.data() + text.size();
  const auto [ptr, ec] = std::from_chars(text.data(), end, out, std::chars_format::general);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

/// A numeric option: its unit and range as --help states them.
struct NumericOption {
  std::string_view name;
  std::string_view unit;
  double min, max;
  bool zeroToo;  ///< 0 is allowed besides [min, max] (a straight road)
  std::string_view why;
};

constexpr double kMinRadius = 55.0;  // the road's 160 m arc turns at most 167 degrees: it never crosses itself

constexpr NumericOption kNumeric[] = {
    {"--radius", "m", kMinRadius, 100000.0, true, " (a smaller radius makes the road cross itself)"},
    {"--speed", "km/h", 0.0, 144.0, false, " (the vehicle's top speed is 144 km/h)"},
    {"--limit", "km/h", 1.0, 144.0, false, ""},
    {"--leader-gap", "m", 5.0, 250.0, false, " (closer, the vehicles overlap)"},
    {"--leader-speed", "km/h", 0.0, 144.0, false, ""},
    {"--stop-at", "m", 2.4, 250.0, false, " (the ego's front is 2.4 m ahead of its centre)"},
    {"--offset", "m", -1.75, 1.75, false, " (inside the ego's lane)"},
    {"--width", "m", 0.5, 20.0, false, ""},
};

std::string number(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

std::string rangeText(const NumericOption& n) {
  return (n.zeroToo ? "0 or from " : "from ") + number(n.min) + " to " + number(n.max) + " " + std::string(n.unit);
}

nlohmann::json resultJson(const pl::RoadScenarioOptions& o, const pl::PlanResult& result, double ms,
                          const std::optional<pl::CheckReport>& report, const std::string& svg) {
  nlohmann::json scenario = {{"radius_m", o.radius},
                             {"ego_speed_kmh", o.egoSpeed * 3.6},
                             {"speed_limit_kmh", o.speedLimit * 3.6},
                             {"ego_offset_m", o.egoOffset},
                             {"corridor", o.corridorAllLanes ? "all lanes" : "ego lane"}};
  if (o.corridorWidth > 0) scenario["corridor_width_m"] = o.corridorWidth;
  if (o.leader) scenario["leader"] = {{"gap_m", o.leaderGap}, {"speed_kmh", o.leaderSpeed * 3.6}};
  if (o.stopAt >= 0) scenario["stop_at_m"] = o.stopAt;
  nlohmann::json out = {{"scenario", scenario},
                        {"planner",
                         {{"status", pl::toString(result.status)},
                          {"ipopt_status", result.ipoptStatusName},
                          {"iterations", result.iterations},
                          {"time_ms", ms},
                          {"cost", result.cost},
                          {"message", result.message}}},
                        {"svg", svg}};
  if (report) {
    const auto& last = result.trajectory->points.back();
    out["check"] = {{"ok", report->ok()},
                    {"violations", report->violations},
                    {"min_bound_clearance_m", report->minBoundClearance},
                    {"max_lateral_acceleration_mps2", report->maxLateralAcceleration}};
    if (std::isfinite(report->minLeaderDistance)) out["check"]["min_leader_distance_m"] = report->minLeaderDistance;
    out["at_horizon_end"] = {{"time_s", last.time - result.trajectory->points.front().time},
                             {"speed_kmh", last.speed * 3.6},
                             {"acceleration_mps2", last.acceleration}};
  } else {
    out["check"] = nullptr;
  }
  return out;
}

int runPlan(arbiter::tools::Args args) {
  pl::RoadScenarioOptions o = pl::curvedTwoLaneWithLeader();
  std::string out = "plan.svg";
  bool json = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return kExitOk;
    }
    if (arg == "--no-leader") { o.leader = false; continue; }
    if (arg == "--all-lanes") { o.corridorAllLanes = true; continue; }
    if (arg == "--json") { json = true; continue; }
    const bool takesValue = arg == "--out" || arg == "-o" ||
                            std::any_of(std::begin(kNumeric), std::end(kNumeric), [&](const auto& n) { return n.name == arg; });
    if (!takesValue) {
      std::cerr << "arbiter plan: unknown option '" << arg << "' (see --help)\n";
      return kExitBadInput;
    }
    if (i + 1 >= args.size()) {
      std::cerr << "arbiter plan: " << arg << " needs a value (see --help)\n";
      return kExitBadInput;
    }
    const std::string_view value = args[++i];
    if (arg == "--out" || arg == "-o") { out = std::string(value); continue; }
    const auto& option = *std::find_if(std::begin(kNumeric), std::end(kNumeric), [&](const auto& n) { return n.name == arg; });
    double x = 0.0;
    if (!parseNumber(value, x)) {
      std::cerr << "arbiter plan: " << arg << " needs a decimal number (" << rangeText(option) << "), got '" << value
                << "'\n";
      return kExitBadInput;
    }
    if (!((option.zeroToo && x == 0.0) || (x >= option.min && x <= option.max))) {
      std::cerr << "arbiter plan: " << arg << " must be " << rangeText(option) << option.why << ", got " << value
                << '\n';
      return kExitBadInput;
    }
    if (arg == "--radius") o.radius = x;
    else if (arg == "--speed") o.egoSpeed = x / 3.6;
    else if (arg == "--limit") o.speedLimit = x / 3.6;
    else if (arg == "--leader-gap") { o.leaderGap = x; o.leader = true; }
    else if (arg == "--leader-speed") { o.leaderSpeed = x / 3.6; o.leader = true; }
    else if (arg == "--stop-at") o.stopAt = x;
    else if (arg == "--offset") o.egoOffset = x;
    else o.corridorWidth = x;
  }

  const pl::RoadScenario scenario = pl::makeRoadScenario(o);
  pl::CorridorPlanner planner;
  const auto t0 = std::chrono::steady_clock::now();
  const pl::PlanResult result = planner.plan(scenario.problem);
  const auto t1 = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

  std::ostringstream text;
  text << std::fixed << std::setprecision(2);
  text << "scenario: " << (o.radius > 0 ? "left curve R=" + number(o.radius) + " m" : std::string("straight road"))
       << ", ego " << o.egoSpeed * 3.6 << " km/h, limit " << o.speedLimit * 3.6 << " km/h";
  if (o.leader) text << ", leader " << o.leaderGap << " m ahead at " << o.leaderSpeed * 3.6 << " km/h";
  if (o.stopAt > 0) text << ", stop object " << o.stopAt << " m ahead";
  text << "\nplanner:  " << pl::toString(result.status) << " (Ipopt " << result.ipoptStatusName << ", "
       << result.iterations << " iterations, " << ms << " ms, cost " << result.cost << ")\n";
  std::string title = "arbiter plan: ";
  int code = kExitOk;
  std::optional<pl::CheckReport> report;
  if (result.ok()) {
    report = pl::checkTrajectory(scenario.problem, planner.vehicle(), planner.options(), *result.trajectory);
    const auto& last = result.trajectory->points.back();
    text << "check:    " << (report->ok() ? "all constraints hold" : "VIOLATED") << " (bound clearance "
         << report->minBoundClearance << " m, max lateral acceleration " << report->maxLateralAcceleration << " m/s^2";
    if (std::isfinite(report->minLeaderDistance)) text << ", min leader distance " << report->minLeaderDistance << " m";
    text << ")\n";
    for (const auto& v : report->violations) text << "  " << v << '\n';
    text << "at 5 s:   speed " << last.speed * 3.6 << " km/h, acceleration " << last.acceleration << " m/s^2\n";
    title += "trajectory planned (" + std::to_string(result.iterations) + " Ipopt iterations)";
    if (!report->ok()) code = kExitCheckFailed;
  } else {
    text << "no trajectory: " << result.message << '\n';
    title += "no feasible trajectory (" + result.ipoptStatusName + ")";
    code = kExitCheckFailed;
  }
  std::ofstream file(out);
  if (!file) {
    std::cerr << "arbiter plan: cannot write '" << out << "'\n";
    return kExitBadInput;
  }
  writeSvg(file, scenario, result, planner.vehicle(), title);
  if (json) {
    std::cout << resultJson(o, result, ms, report, out).dump(2) << '\n';
  } else {
    std::cout << text.str() << "wrote " << out << '\n';
  }
  return code;
}

}  // namespace

ARBITER_SUBCOMMAND(plan, "plan a corridor trajectory (Ipopt) and draw it as SVG", runPlan);

#endif  // ARBITER_HAVE_PLANNERS
