// One tick of the full automated-driving graph with the real behaviors on the Lanelet2 example
// map, in urban traffic of 20 predicted vehicles (issue #11, "Speed"): every command is computed,
// the Ipopt solves of the cost arbitrator's options included (no trajectory reuse:
// Parameters::replanPeriod = 0). The ego drives along the example map's longest route with a lane
// change; 60 snapshots, 0.1 s apart, are cycled so that each tick is a receding-horizon step.
// Reports the median and the 99th percentile of the tick time over all timed ticks.

#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <random>
#include <vector>

#include "arbiter/arbitration/trace.hpp"
#include "arbiter/behaviors/damage.hpp"
#include "arbiter/behaviors/graphs.hpp"
#include "arbiter/planners/evasive.hpp"
#include "arbiter/planners/geometry_adapter.hpp"
#include "arbiter/planners/stop_profiles.hpp"
#include "arbiter/geometry/load.hpp"

namespace {

namespace beh = arbiter::behaviors;
namespace geo = arbiter::geometry;

struct World {
  std::shared_ptr<const beh::DrivingMap> map;
  std::shared_ptr<const geo::Route> route;
  std::vector<beh::Environment> snapshots;
};

/// The longest route with a lane change between any two drivable lanelets.
geo::Route longestRoute(const beh::DrivingMap& map) {
  std::vector<geo::LaneletRef> all;
  for (const auto& d : map.map().directedLanelets()) {
    if (d.lanelet->vehicleAccess && map.routing().routable(d.ref)) all.push_back(d.ref);
  }
  std::optional<geo::Route> best;
  for (const auto& a : all) {
    for (const auto& b : all) {
      auto r = map.routing().route(a, b);
      if (r && r->laneChanges() > 0 && (!best || r->length() > best->length())) best = std::move(r);
    }
  }
  return *best;
}

/// The centre line of the route's path up to its first lane change (the ego drives along it).
geo::Polyline pathLine(const beh::DrivingMap& map, const geo::Route& route) {
  geo::Polyline line;
  for (const auto& step : route.path()) {
    if (step.via != geo::Maneuver::Follow) break;
    line.append(map.map().directedAt(step.lanelet).centre);
  }
  return line;
}

beh::Object vehicleOn(const beh::DrivingMap& map, geo::Id id, geo::LaneletRef lanelet, double s, double speed, double t) {
  beh::Object o;
  o.id = id;
  geo::Polyline lane = map.map().directedAt(lanelet).centre;
  for (geo::LaneletRef cur = lanelet; lane.length() < s + speed * 6.0 + 10.0;) {
    const auto& succ = map.map().directedAt(cur).successors;
    if (succ.empty()) break;
    cur = succ.front();
    lane.append(map.map().directedAt(cur).centre);
  }
  o.pose = {lane.pointAt(s), lane.headingAt(s)};
  o.speed = speed;
  for (int k = 0; k <= 50; ++k) {
    const double dt = 0.1 * k;
    o.prediction.push_back({t + dt, {lane.pointAt(s + speed * dt), lane.headingAt(s + speed * dt)}, speed});
    const double sigma = 0.2 + 0.3 * dt;
    o.covariance.push_back({sigma * sigma, 0.0, sigma * sigma});
  }
  return o;
}

const World* world() {
  static const auto w = []() -> std::unique_ptr<World> {
    const auto path = std::filesystem::path(ARBITER_SHARED_DATA_DIR) / "lanelet2/mapping_example.osm";
    if (!std::filesystem::exists(path)) return nullptr;
    auto loaded = geo::loadMap(path, geo::UtmProjector{});
    auto out = std::make_unique<World>();
    out->map = beh::DrivingMap::create(std::move(*loaded.lanelet2));
    out->route = std::make_shared<const geo::Route>(longestRoute(*out->map));
    const auto line = pathLine(*out->map, *out->route);
    // Traffic: 20 vehicles on the route's lanelets and their neighbours (seeded), not on the ego.
    std::mt19937 rng(7);
    std::vector<geo::LaneletRef> lanes;
    for (const auto& rl : out->route->lanelets()) lanes.push_back(rl.lanelet);
    std::vector<std::tuple<geo::Id, geo::LaneletRef, double, double>> traffic;
    for (int i = 0; traffic.size() < 20 && i < 10000; ++i) {
      const auto lane = lanes[std::uniform_int_distribution<std::size_t>(0, lanes.size() - 1)(rng)];
      const double len = out->map->map().directedAt(lane).centre.length();
      const double s = std::uniform_real_distribution<double>(0.0, len)(rng);
      const auto p = out->map->map().directedAt(lane).centre.pointAt(s);
      if (geo::distance(p, line.pointAt(line.project(p).s)) < 1.0 && line.project(p).s < 60.0) continue;  // keep the start clear
      traffic.emplace_back(100 + static_cast<geo::Id>(traffic.size()), lane, s,
                           std::uniform_real_distribution<double>(3.0, 10.0)(rng));
    }
    for (int k = 0; k < 60; ++k) {
      beh::Environment env;
      env.map = out->map;
      env.route = out->route;
      env.time = 0.1 * k;
      const double s = std::min(10.0 + 0.9 * k, line.length() - 1.0);
      env.ego.pose = {line.pointAt(s), line.headingAt(s)};
      env.ego.speed = 9.0;
      for (const auto& [id, lane, s0, v] : traffic) env.objects.push_back(vehicleOn(*out->map, id, lane, s0 + v * env.time, v, env.time));
      env.prepare();
      out->snapshots.push_back(std::move(env));
    }
    return out;
  }();
  return w.get();
}

void BM_FullGraphTick(benchmark::State& state) {
  const World* w = world();
  if (w == nullptr) {
    state.SkipWithError("real data absent: ../shared/data/lanelet2/mapping_example.osm");
    return;
  }
  beh::Parameters params;
  params.replanPeriod = 0.0;
  auto stack = beh::automatedDrivingStack(params);
  auto graph = stack.graph(arbiter::arbitration::GraphOptions{.trace = state.range(0) != 0});
  std::vector<double> times;
  std::size_t k = 0;
  std::size_t commands = 0;
  for (int warm = 0; warm < 5; ++warm) graph->tick(w->snapshots[warm], arbiter::arbitration::Time{w->snapshots[warm].time});
  for (auto _ : state) {
    const auto& env = w->snapshots[k % w->snapshots.size()];
    const auto t0 = std::chrono::steady_clock::now();
    auto d = graph->tick(env, arbiter::arbitration::Time{env.time + 6.0 * static_cast<double>(k / w->snapshots.size())});
    const auto t1 = std::chrono::steady_clock::now();
    benchmark::DoNotOptimize(d);
    times.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count());
    if (graph->tracing()) {
      for (std::size_t i = 0; i < graph->size(); ++i) {
        const auto& r = graph->trace().nodes[i];
        if (graph->structure()[i].kind == arbiter::arbitration::NodeKind::Behavior &&
            r.outcome != arbiter::arbitration::Outcome::NotEvaluated) {
          ++commands;
        }
      }
    }
    ++k;
  }
  std::sort(times.begin(), times.end());
  state.counters["median_ms"] = times[times.size() / 2];
  state.counters["p99_ms"] = times[std::min(times.size() - 1, times.size() * 99 / 100)];
  state.counters["max_ms"] = times.back();
  if (graph->tracing()) state.counters["commands_per_tick"] = static_cast<double>(commands) / static_cast<double>(k);
  state.counters["objects"] = static_cast<double>(w->snapshots.front().objects.size());
  state.counters["route_m"] = w->route->length();
}
BENCHMARK(BM_FullGraphTick)->Arg(1)->Arg(0)->ArgName("trace")->Unit(benchmark::kMillisecond)->Iterations(300);

/// Expected damage of 2 options x 5 evasive candidates (10 trajectories of 50 steps) against 20
/// predicted vehicles around the ego, road departure included (issue #12's target: under 1 ms).
void BM_ExpectedDamage(benchmark::State& state) {
  const World* w = world();
  if (w == nullptr) {
    state.SkipWithError("real data absent: ../shared/data/lanelet2/mapping_example.osm");
    return;
  }
  const beh::Environment& env = w->snapshots.front();
  std::vector<arbiter::planners::ObjectPrediction> objects;
  for (const auto& o : env.predicted) objects.push_back(arbiter::planners::toObjectPrediction(o, env.time));
  arbiter::planners::EvasiveOptions options;
  options.offsets = {-3.5, -2.5, -1.5, 1.5, 2.5};
  options.durations = {2.0};
  options.decelerations = {0.0};
  const auto path = beh::egoLanePath(env);
  std::vector<arbiter::planners::Trajectory> trajectories;
  for (int option = 0; option < 2; ++option) {
    for (const auto& c : arbiter::planners::evasiveCandidates(env.plannerEgo(), path, objects, env.vehicle.limits, options)) {
      auto t = c.trajectory;
      if (t.points.size() > 50) t.points.resize(50);
      trajectories.push_back(std::move(t));
    }
  }
  const beh::HarmParameters harm;
  std::size_t terms = 0;
  for (auto _ : state) {
    double total = 0.0;
    for (const auto& t : trajectories) {
      const auto d = beh::expectedDamage(env, t, harm);
      total += d.total;
      terms += d.terms.size();
    }
    benchmark::DoNotOptimize(total);
  }
  state.counters["trajectories"] = static_cast<double>(trajectories.size());
  state.counters["objects"] = static_cast<double>(env.objects.size());
  state.counters["steps"] = static_cast<double>(trajectories.front().points.size());
  state.counters["terms_per_run"] = static_cast<double>(terms) / static_cast<double>(state.iterations());
}
BENCHMARK(BM_ExpectedDamage)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
