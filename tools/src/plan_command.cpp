// `arbiter plan`: plans a trajectory through a corridor with the optimizing corridor planner
// (planners/) and draws corridor, trajectory and speed profile as SVG. The scenario is the
// issue's example (curved two-lane road, leader ahead) or one given by options.

#if defined(ARBITER_HAVE_PLANNERS)

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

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
    "Default scenario: curved two-lane road (radius 120 m, 50 km/h), leader 35 m ahead at 30 km/h.\n\n"
    "options:\n"
    "  --out FILE, -o FILE SVG to write (default plan.svg)\n"
    "  --radius M          radius of the left curve, 0 = straight (default 120)\n"
    "  --speed KMH         ego speed (default 50)\n"
    "  --limit KMH         speed limit (default 50)\n"
    "  --leader-gap M      centre distance to the leader (default 35)\n"
    "  --leader-speed KMH  leader speed (default 30)\n"
    "  --no-leader         no leader\n"
    "  --stop-at M         virtual stop object this far ahead of the ego\n"
    "  --offset M          ego's lateral offset from its lane centre (left > 0)\n"
    "  --all-lanes         corridor over both lanes (else only the ego lane)\n"
    "  --width M           corridor width override (e.g. 1.7 to see an infeasible corridor)\n"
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
  const auto label = [&](const Eigen::Vector2d& at, const std::string& text) {
    const std::string xy = f.p(at);
    svg << "<text x=\"" << xy.substr(0, xy.find(',')) << "\" y=\"" << xy.substr(xy.find(',') + 1)
        << "\" font-size=\"11\" text-anchor=\"middle\">" << text << "</text>\n";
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
  double vMax = problem.ego.speed;
  for (double v : problem.speedObjective) vMax = std::max(vMax, v);
  vMax = std::ceil((vMax + 1.0) / 5.0) * 5.0;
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
  for (double v = 0.0; v <= vMax + 1e-9; v += 5.0) {
    svg << "<text x=\"" << plotLeft - 30 << "\" y=\"" << plotTop + plotHeight - v / vMax * plotHeight + 4 << "\">"
        << v << "</text>\n"
        << "<line x1=\"" << plotLeft << "\" x2=\"" << plotLeft + plotWidth << "\" y1=\""
        << plotTop + plotHeight - v / vMax * plotHeight << "\" y2=\"" << plotTop + plotHeight - v / vMax * plotHeight
        << "\" stroke=\"#eee\"/>\n";
  }
  svg << "<text x=\"" << plotLeft + plotWidth / 2 - 20 << "\" y=\"" << plotTop + plotHeight + 38 << "\">time [s]</text>\n"
      << "<text x=\"15\" y=\"" << plotTop - 10 << "\">speed [m/s]: ego (red), speed limit (blue dashed), leader (orange dashed); "
         "acceleration [m/s^2] (green, right axis)</text>\n";
  for (int a = -4; a <= 4; a += 2) {
    svg << "<text x=\"" << plotLeft + plotWidth + 6 << "\" y=\"" << plotTop + plotHeight - (a + 4.0) / 8.0 * plotHeight + 4
        << "\" fill=\"#2a9d8f\">" << a << "</text>\n";
  }
  if (!problem.speedObjective.empty()) {
    const double limit = problem.speedObjective.front();
    svg << "<polyline fill=\"none\" stroke=\"#3a7bd5\" stroke-dasharray=\"6,4\" points=\"" << px(0, limit) << ' '
        << px(tMax, limit) << "\"/>\n";
  }
  for (const auto& l : problem.leaders) {
    const double v = l.poses.front().speed;
    svg << "<polyline fill=\"none\" stroke=\"#f4a261\" stroke-dasharray=\"6,4\" points=\"" << px(0, v) << ' '
        << px(tMax, v) << "\"/>\n";
  }
  if (result.trajectory) {
    std::string speed, accel;
    for (const auto& q : result.trajectory->points) {
      const double t = q.time - problem.ego.time;
      speed += px(t, q.speed) + ' ';
      accel += px(t, (q.acceleration + 4.0) / 8.0 * vMax) + ' ';
    }
    svg << "<polyline fill=\"none\" stroke=\"#e63946\" stroke-width=\"2\" points=\"" << speed << "\"/>\n"
        << "<polyline fill=\"none\" stroke=\"#2a9d8f\" stroke-width=\"1.5\" points=\"" << accel << "\"/>\n";
  }
  svg << "</svg>\n";
}

bool parseNumber(std::string_view text, double& out) {
  try {
    std::size_t used = 0;
    out = std::stod(std::string(text), &used);
    return used == text.size() && std::isfinite(out);
  } catch (const std::exception&) {
    return false;
  }
}

int runPlan(arbiter::tools::Args args) {
  pl::RoadScenarioOptions o = pl::curvedTwoLaneWithLeader();
  std::string out = "plan.svg";
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view arg = args[i];
    if (arg == "--help" || arg == "-h") {
      std::cout << kUsage;
      return kExitOk;
    }
    if (arg == "--no-leader") { o.leader = false; continue; }
    if (arg == "--all-lanes") { o.corridorAllLanes = true; continue; }
    if (i + 1 >= args.size()) {
      std::cerr << "arbiter plan: unknown option or missing value: '" << arg << "' (see --help)\n";
      return kExitBadInput;
    }
    const std::string_view value = args[++i];
    if (arg == "--out" || arg == "-o") { out = std::string(value); continue; }
    static constexpr std::string_view kNumeric[] = {"--radius", "--speed", "--limit", "--leader-gap",
                                                    "--leader-speed", "--stop-at", "--offset", "--width"};
    if (std::find(std::begin(kNumeric), std::end(kNumeric), arg) == std::end(kNumeric)) {
      std::cerr << "arbiter plan: unknown option '" << arg << "' (see --help)\n";
      return kExitBadInput;
    }
    double x = 0.0;
    if (!parseNumber(value, x)) {
      std::cerr << "arbiter plan: " << arg << " needs a number, got '" << value << "'\n";
      return kExitBadInput;
    }
    if (arg == "--radius" && x >= 0.0) o.radius = x;
    else if (arg == "--speed" && x >= 0.0) o.egoSpeed = x / 3.6;
    else if (arg == "--limit" && x > 0.0) o.speedLimit = x / 3.6;
    else if (arg == "--leader-gap" && x > 0.0) { o.leaderGap = x; o.leader = true; }
    else if (arg == "--leader-speed" && x >= 0.0) { o.leaderSpeed = x / 3.6; o.leader = true; }
    else if (arg == "--stop-at" && x > 0.0) o.stopAt = x;
    else if (arg == "--offset") o.egoOffset = x;
    else if (arg == "--width" && x > 0.0) o.corridorWidth = x;
    else {
      std::cerr << "arbiter plan: unknown option or value out of range: " << arg << ' ' << value << " (see --help)\n";
      return kExitBadInput;
    }
  }
  if (o.radius > 0.0 && o.radius < 10.0) {
    std::cerr << "arbiter plan: --radius must be 0 (straight) or at least 10 m\n";
    return kExitBadInput;
  }

  const pl::RoadScenario scenario = pl::makeRoadScenario(o);
  pl::CorridorPlanner planner;
  const auto t0 = std::chrono::steady_clock::now();
  const pl::PlanResult result = planner.plan(scenario.problem);
  const auto t1 = std::chrono::steady_clock::now();
  const double ms = std::chrono::duration<double, std::milli>(t1 - t0).count();

  std::cout << std::fixed << std::setprecision(2);
  std::cout << "scenario: " << (o.radius > 0 ? "left curve R=" + std::to_string(static_cast<int>(o.radius)) + " m" : std::string("straight road"))
            << ", ego " << o.egoSpeed * 3.6 << " km/h, limit " << o.speedLimit * 3.6 << " km/h";
  if (o.leader) std::cout << ", leader " << o.leaderGap << " m ahead at " << o.leaderSpeed * 3.6 << " km/h";
  if (o.stopAt > 0) std::cout << ", stop object " << o.stopAt << " m ahead";
  std::cout << "\nplanner:  " << pl::toString(result.status) << " (Ipopt " << result.ipoptStatusName << ", "
            << result.iterations << " iterations, " << ms << " ms, cost " << result.cost << ")\n";
  std::string title = "arbiter plan: ";
  int code = kExitOk;
  if (result.ok()) {
    const auto report = pl::checkTrajectory(scenario.problem, planner.vehicle(), planner.options(), *result.trajectory);
    const auto& last = result.trajectory->points.back();
    std::cout << "check:    " << (report.ok() ? "all constraints hold" : "VIOLATED") << " (bound clearance "
              << report.minBoundClearance << " m, max lateral acceleration " << report.maxLateralAcceleration
              << " m/s^2";
    if (std::isfinite(report.minLeaderDistance)) std::cout << ", min leader distance " << report.minLeaderDistance << " m";
    std::cout << ")\n";
    for (const auto& v : report.violations) std::cout << "  " << v << '\n';
    std::cout << "at 5 s:   speed " << last.speed << " m/s, acceleration " << last.acceleration << " m/s^2\n";
    title += "trajectory planned (" + std::to_string(result.iterations) + " Ipopt iterations)";
    if (!report.ok()) code = kExitCheckFailed;
  } else {
    std::cout << "no trajectory: " << result.message << '\n';
    title += "no feasible trajectory (" + result.ipoptStatusName + ")";
    code = kExitCheckFailed;
  }
  std::ofstream file(out);
  if (!file) {
    std::cerr << "arbiter plan: cannot write '" << out << "'\n";
    return kExitBadInput;
  }
  writeSvg(file, scenario, result, planner.vehicle(), title);
  std::cout << "wrote " << out << '\n';
  return code;
}

}  // namespace

ARBITER_SUBCOMMAND(plan, "plan a corridor trajectory (Ipopt) and draw it as SVG", runPlan);

#endif  // ARBITER_HAVE_PLANNERS
