// Hot paths of the geometry module: map load, the traffic-rule index (built once per map),
// ego-lanelet location, routing, corridor construction, and one collision check of a 50-step trajectory against 20 predicted objects
// (target: under 100 us). Map benchmarks use the real Lanelet2 example map and skip without it.

#include <benchmark/benchmark.h>

#include <cmath>
#include <filesystem>
#include <random>

#include "arbiter/geometry/collision.hpp"
#include "arbiter/geometry/commonroad.hpp"
#include "arbiter/geometry/corridor.hpp"
#include "arbiter/geometry/lanelet2.hpp"
#include "arbiter/geometry/locator.hpp"
#include "arbiter/geometry/routing.hpp"
#include "arbiter/geometry/traffic_rules.hpp"

namespace geo = arbiter::geometry;

namespace {

const std::filesystem::path kExampleMap =
    std::filesystem::path(ARBITER_SHARED_DATA_DIR) / "lanelet2/mapping_example.osm";
const std::filesystem::path kPeach =
    std::filesystem::path(ARBITER_SHARED_DATA_DIR) / "commonroad/USA_Peach-4_8_T-1.xml";

struct Example {
  geo::LaneletMap map;
  geo::RoutingGraph graph;
  geo::LaneletLocator locator;
  geo::Route route;  ///< the longest route from a lanelet with lane changes on the way
  explicit Example(geo::LaneletMap m) : map(std::move(m)), graph(map), locator(map), route(longest()) {}

  /// The route whose follow-lane corridor from its start is longest (with a lane change on the
  /// way, so that lane changes needed are part of the work).
  geo::Route longest() const {
    std::optional<geo::Route> best;
    double bestLength = 0.0;
    const auto& all = map.directedLanelets();
    for (std::size_t i = 0; i < all.size(); i += 3) {
      for (std::size_t j = 0; j < all.size(); j += 7) {
        auto r = graph.route(all[i].ref, all[j].ref);
        if (!r || r->laneChanges() == 0) continue;
        const auto c = geo::followLaneCorridor(map, *r, r->start());
        if (c && c->length() > bestLength) {
          bestLength = c->length();
          best = std::move(r);
        }
      }
    }
    if (best) return *best;
    // No route with a lane change: any route will do.
    for (const auto& a : all) {
      for (const auto& b : all) {
        if (auto r = graph.route(a.ref, b.ref); r && r->path().size() > 1) return *r;
      }
    }
    return *graph.route(all.front().ref, all.front().ref);
  }
};

const Example* example() {
  static const std::unique_ptr<Example> instance = [] {
    if (!std::filesystem::exists(kExampleMap)) return std::unique_ptr<Example>();
    return std::make_unique<Example>(geo::loadLanelet2(kExampleMap, geo::UtmProjector()).map);
  }();
  return instance.get();
}

void BM_LoadLanelet2ExampleMap(benchmark::State& state) {
  if (!std::filesystem::exists(kExampleMap)) return state.SkipWithError("real data absent");
  const geo::UtmProjector projector;
  for (auto _ : state) benchmark::DoNotOptimize(geo::loadLanelet2(kExampleMap, projector));
}
BENCHMARK(BM_LoadLanelet2ExampleMap)->Unit(benchmark::kMillisecond);

void BM_LoadCommonRoadPeach(benchmark::State& state) {
  if (!std::filesystem::exists(kPeach)) return state.SkipWithError("real data absent");
  for (auto _ : state) benchmark::DoNotOptimize(geo::loadCommonRoad(kPeach));
}
BENCHMARK(BM_LoadCommonRoadPeach)->Unit(benchmark::kMillisecond);

void BM_BuildLocator(benchmark::State& state) {
  const Example* e = example();
  if (e == nullptr) return state.SkipWithError("real data absent");
  for (auto _ : state) benchmark::DoNotOptimize(geo::LaneletLocator(e->map));
}
BENCHMARK(BM_BuildLocator)->Unit(benchmark::kMicrosecond);

/// The traffic-rule index is built once per map: stop lines, lights, conflicts (overlaps of
/// every pair of lanelets whose boxes meet), priorities, crosswalks and intersections.
void BM_TrafficRuleIndexExampleMap(benchmark::State& state) {
  const Example* e = example();
  if (e == nullptr) return state.SkipWithError("real data absent");
  std::size_t conflicts = 0;
  for (auto _ : state) {
    const geo::TrafficRuleIndex index(e->map);
    conflicts = 0;
    for (const auto& r : index.lanelets()) conflicts += r.conflicts.size();
    benchmark::DoNotOptimize(conflicts);
  }
  state.counters["conflicts"] = static_cast<double>(conflicts);
}
BENCHMARK(BM_TrafficRuleIndexExampleMap)->Unit(benchmark::kMillisecond);

void BM_TrafficRuleIndexPeach(benchmark::State& state) {
  if (!std::filesystem::exists(kPeach)) return state.SkipWithError("real data absent");
  const geo::Scenario scenario = geo::loadCommonRoad(kPeach);
  for (auto _ : state) benchmark::DoNotOptimize(geo::TrafficRuleIndex(scenario.map));
}
BENCHMARK(BM_TrafficRuleIndexPeach)->Unit(benchmark::kMillisecond);

void BM_LocateEgo(benchmark::State& state) {
  const Example* e = example();
  if (e == nullptr) return state.SkipWithError("real data absent");
  // Poses on the centre lines of random lanelets, heading along them.
  std::mt19937 rng(42);
  std::vector<geo::Pose2> poses;
  for (int k = 0; k < 1000; ++k) {
    const auto& d = e->map.directedLanelets()[rng() % e->map.directedLanelets().size()];
    const double s = std::uniform_real_distribution<double>(0.0, d.centre.length())(rng);
    poses.push_back({d.centre.pointAt(s), d.centre.headingAt(s)});
  }
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(e->locator.locate(poses[i], &e->route));
    i = (i + 1) % poses.size();
  }
}
BENCHMARK(BM_LocateEgo)->Unit(benchmark::kMicrosecond);

void BM_Route(benchmark::State& state) {
  const Example* e = example();
  if (e == nullptr) return state.SkipWithError("real data absent");
  for (auto _ : state) benchmark::DoNotOptimize(e->graph.route(e->route.start(), e->route.goal()));
  state.counters["length_m"] = e->route.length();
}
BENCHMARK(BM_Route)->Unit(benchmark::kMicrosecond);

void BM_FollowLaneCorridor(benchmark::State& state) {
  const Example* e = example();
  if (e == nullptr) return state.SkipWithError("real data absent");
  double length = 0.0;
  for (auto _ : state) {
    auto c = geo::followLaneCorridor(e->map, e->route, e->route.start());
    length = c->length();
    benchmark::DoNotOptimize(c);
  }
  state.counters["corridor_m"] = length;
}
BENCHMARK(BM_FollowLaneCorridor)->Unit(benchmark::kMicrosecond);

/// Ego at 14 m/s on a straight road, 20 vehicles on three lanes around it (some close, a few
/// far), 50 samples at 0.1 s. collide = whether one of them is in the ego's way.
struct Traffic {
  std::vector<geo::TimedPose> ego;
  std::vector<geo::PredictedObject> objects;
  explicit Traffic(bool collide) {
    for (int k = 0; k < 50; ++k) ego.push_back({0.1 * k, {{14.0 * 0.1 * k, 0.0}, 0.0}, 14.0});
    std::mt19937 rng(7);
    std::uniform_real_distribution<double> x(-60.0, 120.0);
    std::uniform_real_distribution<double> v(8.0, 16.0);
    for (int j = 0; j < 20; ++j) {
      const double lane = (j % 3 - 1) * 3.5;
      double x0 = x(rng);
      const double speed = v(rng);
      if (lane == 0.0 && std::abs(x0) < 12.0) x0 += 25.0;  // nobody starts inside the ego
      geo::PredictedObject o{j + 1, 4.5, 1.9, {}};
      for (int k = 0; k < 50; ++k) {
        const double t = 0.1 * k;
        const double speedNow = collide && j == 3 ? 0.0 : speed;
        o.prediction.push_back({t, {{x0 + speedNow * t, lane}, 0.0}, speedNow});
      }
      if (collide && j == 3) o.prediction = {{0.0, {{40.0, 0.0}, 0.0}, 0.0}};  // stopped ahead
      o.prediction.front().t = 0.0;
      objects.push_back(std::move(o));
    }
  }
};

void BM_CollisionCheck50x20(benchmark::State& state) {
  const Traffic traffic(state.range(0) != 0);
  const geo::CollisionChecker checker;
  geo::CollisionReport report;
  for (auto _ : state) {
    report = checker.check({4.8, 1.9}, traffic.ego, traffic.objects);
    benchmark::DoNotOptimize(report);
  }
  state.counters["collision"] = report.collision ? 1 : 0;
  state.counters["min_distance_m"] = report.minDistance;
  state.counters["fcl_calls"] = static_cast<double>(report.narrowPhaseChecks);
}
BENCHMARK(BM_CollisionCheck50x20)->Arg(0)->Arg(1)->ArgName("collide")->Unit(benchmark::kMicrosecond);

void BM_CollisionCheck50x20NoDistance(benchmark::State& state) {
  const Traffic traffic(false);
  geo::CollisionOptions options;
  options.computeDistance = false;
  const geo::CollisionChecker checker(options);
  for (auto _ : state) benchmark::DoNotOptimize(checker.check({4.8, 1.9}, traffic.ego, traffic.objects));
}
BENCHMARK(BM_CollisionCheck50x20NoDistance)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
