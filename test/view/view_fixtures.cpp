// Writes the traces the viewer's tests load, in the formats `arbiter view` reads:
//   OUT/drive/trace.jsonl + summary.json   a short drive on the embedded town: the real
//       experiment graph (behaviors::makeStack) ticked every 0.25 s from PAPER.md's point E,
//       the ego moved along the trajectory of each tick's decision (a kinematic playback, not
//       the simulator), one car ahead with a constant-velocity prediction;
//   OUT/full/trace.jsonl + summary.json    the same with the full graph behind a slow car;
//   OUT/batch/{east,west}/trace.jsonl      two shorter drives, as a CommonRoad batch lays them out;
//   OUT/large/graph.json + trace.jsonl     a 2,002-node abstract graph over 40 ticks of seeded
//       random inputs, with a noThrow contract breached at tick 20.
// The drive trace lines follow simulation/recording.hpp's format (header, then per tick time,
// ego, objects, lights and the decision trace) plus the fields the viewer draws when present:
// "trajectory" ([t, x, y, yaw, v, a] rows), "corridor" ({"left", "right"} polylines, written
// when it changed) and "damage" ({behavior: expected damage}).
// Usage: view_fixtures OUT_DIR

#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <random>
#include <string>

#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/simulation/town.hpp"
#include "arbiter/verification/format.hpp"

namespace {

namespace fs = std::filesystem;
namespace arb = arbiter::arbitration;
namespace beh = arbiter::behaviors;
namespace geo = arbiter::geometry;
namespace sim = arbiter::simulation;
namespace ver = arbiter::verification;
using Json = nlohmann::json;

Json polyline(const geo::Polyline& line) {
  Json out = Json::array();
  for (const auto& p : line.points()) out.push_back({p.x, p.y});
  return out;
}

/// The trajectory's state at absolute time t (linear between points; the last point after it).
arbiter::planners::TrajectoryPoint stateAt(const arbiter::planners::Trajectory& trajectory, double t) {
  const auto& pts = trajectory.points;
  if (t <= pts.front().time) return pts.front();
  for (std::size_t k = 1; k < pts.size(); ++k) {
    if (pts[k].time >= t) {
      const auto& a = pts[k - 1];
      const auto& b = pts[k];
      const double u = (t - a.time) / std::max(b.time - a.time, 1e-9);
      auto p = a;
      p.time = t;
      p.position = a.position + u * (b.position - a.position);
      p.heading = a.heading + u * std::remainder(b.heading - a.heading, 2.0 * M_PI);
      p.speed = a.speed + u * (b.speed - a.speed);
      p.acceleration = a.acceleration + u * (b.acceleration - a.acceleration);
      p.curvature = a.curvature + u * (b.curvature - a.curvature);
      return p;
    }
  }
  return pts.back();
}

struct DriveSpec {
  geo::Pose2 start;
  double speed = 0.0;
  int ticks = 0;
  double carAhead = 60.0;    ///< m along the start heading
  double carLateral = -3.5;  ///< m to the left (negative: right)
  beh::GraphKind graph = beh::GraphKind::Experiment;
};

void writeDrive(const fs::path& dir, const sim::Town& town, const std::shared_ptr<const beh::DrivingMap>& map,
                const DriveSpec& spec) {
  fs::create_directories(dir);
  const auto route = sim::townRoute(map->routing(), town.info.experiment);
  if (!route) throw std::runtime_error("the town's experiment route has no route");
  auto stack = beh::makeStack(spec.graph);
  auto graph = stack.graph();

  Json header;
  header["format"] = "arbiter-drive-trace";
  header["version"] = 1;
  header["map"] = "town";
  header["origin"] = {town.info.origin.lat, town.info.origin.lon};
  header["graph"] = spec.graph == beh::GraphKind::Full ? "full" : "experiment";
  Json via = Json::array();
  for (const auto id : town.info.experiment.via) via.push_back({id, false});
  header["via"] = via;
  header["replanPeriod"] = 0.25;
  header["seed"] = 1;
  header["scenario"] = "view fixture: kinematic playback from point E";
  header["prediction"] = "constant velocity";
  Json names = Json::array();
  for (const auto& n : graph->structure()) names.push_back(n.name);
  header["nodes"] = names;

  std::ofstream out(dir / "trace.jsonl");
  out << header.dump() << '\n';

  constexpr double dt = 0.25;
  beh::EgoState ego;
  ego.pose = spec.start;
  ego.speed = spec.speed;
  // One car ahead in the ego's direction.
  const double c = std::cos(spec.start.yaw), s = std::sin(spec.start.yaw);
  const geo::Point2 carStart{spec.start.position.x + spec.carAhead * c - spec.carLateral * s,
                             spec.start.position.y + spec.carAhead * s + spec.carLateral * c};
  const double carSpeed = 3.0;
  arbiter::planners::Trajectory driving;
  std::map<std::string, int> ticksBy;
  std::string lastCorridor;
  for (int k = 0; k < spec.ticks; ++k) {
    const double t = k * dt;
    beh::Environment env;
    env.map = map;
    env.route = std::make_shared<const geo::Route>(*route);
    env.time = t;
    env.ego = ego;
    env.driving = driving;
    beh::Object car;
    car.id = 1001;
    car.pose = {{carStart.x + carSpeed * t * c, carStart.y + carSpeed * t * s}, spec.start.yaw};
    car.speed = carSpeed;
    for (int j = 0; j <= 50; ++j) {
      const double tj = t + 0.1 * j;
      car.prediction.push_back({tj, {{car.pose.position.x + carSpeed * 0.1 * j * c, car.pose.position.y + carSpeed * 0.1 * j * s}, car.pose.yaw}, carSpeed});
    }
    env.objects.push_back(car);
    env.prepare();
    const auto decision = graph->tick(env, arb::Time{t});

    Json line;
    line["tick"] = k + 1;
    line["time"] = t;
    line["ego"] = {{"x", ego.pose.position.x}, {"y", ego.pose.position.y}, {"yaw", ego.pose.yaw}, {"speed", ego.speed},
                   {"acceleration", ego.acceleration}, {"curvature", ego.curvature}, {"steering", ego.steeringAngle}};
    Json prediction = Json::array();
    for (const auto& p : car.prediction) prediction.push_back({p.t, p.pose.position.x, p.pose.position.y, p.pose.yaw, p.speed});
    line["objects"] = Json::array({{{"id", car.id}, {"type", "car"}, {"length", car.length}, {"width", car.width},
                                    {"x", car.pose.position.x}, {"y", car.pose.position.y}, {"yaw", car.pose.yaw},
                                    {"speed", car.speed}, {"acceleration", 0.0}, {"prediction", prediction}}});
    line["lights"] = Json::array();
    line["decision"] = Json::parse(ver::writeTraceLine(graph->trace()));
    const std::string leafName = decision.leaf >= 0 ? graph->structure()[static_cast<std::size_t>(decision.leaf)].name : "";
    ++ticksBy[leafName.empty() ? "(none)" : leafName];
    if (decision.command && decision.command->hasTrajectory()) {
      Json rows = Json::array();
      for (const auto& p : decision.command->trajectory.points) {
        rows.push_back({p.time, p.position.x(), p.position.y(), p.heading, p.speed, p.acceleration});
      }
      line["trajectory"] = rows;
      if (decision.command->corridor) {
        const auto& corridor = decision.command->corridor->corridor;
        Json bounds = {{"left", polyline(corridor.left)}, {"right", polyline(corridor.right)}};
        const std::string text = bounds.dump();
        if (text != lastCorridor) line["corridor"] = bounds;
        lastCorridor = text;
      }
      if (decision.command->damage) line["damage"] = {{leafName, decision.command->damage->total}};
      // Kinematic playback: the ego is where its trajectory says at the next tick.
      driving = decision.command->trajectory;
      const auto next = stateAt(driving, t + dt);
      ego.pose = {{next.position.x(), next.position.y()}, next.heading};
      ego.speed = next.speed;
      ego.acceleration = next.acceleration;
      ego.curvature = next.curvature;
    } else {
      ego.acceleration = ego.speed > 0.0 ? -3.0 : 0.0;
      ego.speed = std::max(0.0, ego.speed - 3.0 * dt);
      driving = {};
    }
    out << line.dump() << '\n';
  }
  Json summary;
  summary["ticks"] = spec.ticks;
  summary["duration"] = (spec.ticks - 1) * dt;
  summary["ticksByBehavior"] = ticksBy;
  std::ofstream(dir / "summary.json") << summary.dump(2) << '\n';
}

/// Root priority over 20 groups of 9 arbitrators of 10 behaviors each (1,800 behaviors), then
/// SafeStop: 2,002 nodes.
arb::GraphStructure largeStructure() {
  std::mt19937 rng(7);
  arb::GraphStructure s;
  const auto add = [&](std::string name, arb::NodeKind kind, std::int32_t parent) {
    arb::NodeInfo n;
    n.name = std::move(name);
    n.kind = kind;
    n.parent = parent;
    if (parent >= 0) {
      auto& p = s[static_cast<std::size_t>(parent)];
      n.depth = p.depth + 1;
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      p.children.push_back(static_cast<std::int32_t>(s.size()));
      if (p.kind != arb::NodeKind::Sequence && rng() % 2 == 0) n.flags = arb::OptionFlag::Interruptable;
    }
    if (kind == arb::NodeKind::Cost) n.hysteresis = 0.5;
    s.push_back(std::move(n));
    return static_cast<std::int32_t>(s.size() - 1);
  };
  constexpr arb::NodeKind kinds[] = {arb::NodeKind::Priority, arb::NodeKind::Cost, arb::NodeKind::Sequence};
  const auto root = add("Root", arb::NodeKind::Priority, -1);
  int leaf = 0;
  for (int g = 0; g < 20; ++g) {
    const auto group = add("Group" + std::to_string(g), kinds[g % 3], root);
    for (int m = 0; m < 9; ++m) {
      const auto mid = add("Group" + std::to_string(g) + "Mode" + std::to_string(m), kinds[(g + m + 1) % 3], group);
      for (int b = 0; b < 10; ++b) add("Behavior" + std::to_string(leaf++), arb::NodeKind::Behavior, mid);
    }
  }
  const auto fallback = add("SafeStop", arb::NodeKind::Behavior, root);
  s[static_cast<std::size_t>(fallback)].contracts = arb::Contracts::lastResort();
  s[5].contracts.noThrow = true;  // Behavior2 of Group0Mode0: its scripted fault breaches C4
  return s;
}

void writeLarge(const fs::path& dir) {
  fs::create_directories(dir);
  const auto structure = largeStructure();
  arb::validateStructure(structure);
  std::ofstream(dir / "graph.json") << ver::writeGraph(structure);
  arb::AbstractGraph graph(arb::buildAbstract(structure), arb::abstractVerifier());
  std::mt19937 rng(11);
  std::ofstream out(dir / "trace.jsonl");
  for (int k = 0; k < 40; ++k) {
    arb::AbstractInputs inputs;
    inputs.nodes.resize(structure.size());
    for (auto& v : inputs.nodes) {
      v.invocation = rng() % 4 == 0;
      v.commitment = rng() % 2 == 0;
      v.accepted = rng() % 6 != 0;
      v.cost = static_cast<double>(rng() % 100) / 10.0;
    }
    auto& fallback = inputs.nodes.back();
    fallback.invocation = true;
    fallback.accepted = true;
    // Tick 21 (time 10 s): Behavior2 throws in its invocation though it declared noThrow.
    if (k == 20) inputs.nodes[5].fault = arb::Fault::InvocationThrows;
    graph.tick(inputs, arb::Time{0.5 * k});
    out << ver::writeTraceLine(graph.trace()) << '\n';
  }
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: view_fixtures OUT_DIR\n";
    return 2;
  }
  const fs::path outDir = argv[1];
  const sim::Town town = sim::generateTown();
  const auto map = beh::DrivingMap::create(sim::loadTown(town));
  const auto& e = town.info.pointE.pose;
  // From 40 m before point E (northwards, B runs south): FollowEgoLane, then the change right.
  const geo::Pose2 beforeE{{e.position.x - 40.0 * std::cos(e.yaw), e.position.y - 40.0 * std::sin(e.yaw)}, e.yaw};
  writeDrive(outDir / "drive", town, map, {beforeE, 6.0, 48, 400.0, -3.5});
  writeDrive(outDir / "batch" / "east", town, map, {e, 4.67, 8});
  writeDrive(outDir / "batch" / "west", town, map, {beforeE, 6.0, 8});
  writeDrive(outDir / "full", town, map, {beforeE, 6.0, 48, 45.0, 0.0, beh::GraphKind::Full});
  writeLarge(outDir / "large");
  std::cout << "wrote " << outDir.string() << '\n';
  return 0;
}
