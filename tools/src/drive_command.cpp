// `arbiter drive`: a closed-loop drive (simulation/): the embedded town's default route by
// default, or a map file with --from/--to or a random route; writes trace.jsonl, summary.json,
// timeline.svg and map.svg into --out (issue #13). --live PORT streams the running drive to the
// viewer's page on 127.0.0.1:PORT (tools/include/arbiter/tools/view.hpp, docs/viewer.md).

#if defined(ARBITER_HAVE_SIMULATION)

#include <unistd.h>

#include <charconv>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <string>

#include "arbiter/simulation/drive.hpp"
#include "arbiter/simulation/recording.hpp"
#include "arbiter/simulation/scenario.hpp"
#include "arbiter/tools/args.hpp"
#include "arbiter/tools/subcommand.hpp"
#include "arbiter/tools/view.hpp"

namespace {

namespace sim = arbiter::simulation;
using namespace arbiter::tools;

/// The usage text; its scenario list comes from the code (townScenarios()).
std::string usage() {
  std::string text =
      "usage: arbiter drive [--map FILE] [--from LANELET --to LANELET | --random-route SEED]\n"
      "                     [--scenario NAME] [--graph full|experiment] [--traffic N] [--seed S]\n"
      "                     [--out DIR] [--json] [--origin LAT,LON] [--lenient] [--time-limit S]\n"
      "                     [--live PORT]\n\n"
      "Drives the behaviors in closed loop: the ego (single-track model and tracking controller),\n"
      "traffic (IDM, MOBIL, right of way, lights), pedestrians and scripted events, decisions at\n"
      "10 Hz with the kernel's run-time checks each tick. Without options: the full graph's default\n"
      "route on the embedded town, with traffic. Writes into --out (default drive-out):\n"
      "trace.jsonl (replays with `arbiter drive --replay DIR/trace.jsonl`), summary.json,\n"
      "timeline.svg and map.svg. --json prints the summary. --live PORT serves the viewer's page of\n"
      "the running drive on http://127.0.0.1:PORT/ (localhost only), following the newest tick, and\n"
      "goes on serving it after the drive until interrupted.\n\n"
      "--scenario NAME drives the full graph through one scripted situation on the town: a short\n"
      "route from a few seconds before the event, for the seconds it needs (--time-limit\n"
      "overrides), without random traffic unless --traffic is given. Scenarios:\n";
  for (const auto& s : sim::townScenarios()) {
    std::string name = "  " + s.name;
    name.resize(20, ' ');
    text += name + s.summary + "\n";
  }
  text +=
      "A scenario whose collision cannot be avoided (unavoidable) ends with exit 1: its outcome is\n"
      "the lower expected damage, not a drive without collision.\n\n"
      "exit codes: 0 ok, 1 a collision, leaving the road, a tick without a decision, an invariant\n"
      "violation or a contract breach, 2 bad input, 3 internal error\n";
  return text;
}

template <class T>
T integer(std::string_view text, std::string_view option) {
  return integerOption<T>(text, option);
}

double real(std::string_view text, std::string_view option) {
  try {
    std::size_t used = 0;
    const double v = std::stod(std::string(text), &used);
    if (used == text.size() && std::isfinite(v)) return v;
  } catch (const std::exception&) {
  }
  throw UsageError(std::string(option) + " needs a number, not '" + std::string(text) + "'");
}

void progressBar(const sim::TickRecord& r, double routeLength) {
  const double share = routeLength > 0.0 ? std::min(1.0, r.distance / routeLength) : 0.0;
  const int filled = static_cast<int>(share * 30.0);
  std::fprintf(stderr, "\r[%-30s] %6.1f s %7.0f m %-24s", std::string(static_cast<std::size_t>(filled), '#').c_str(), r.time,
               r.distance, r.behavior.c_str());
}

int runDrive(Args args) {
  sim::DriveRequest request;
  sim::SimulationConfig config;
  std::filesystem::path out = "drive-out";
  bool json = false;
  std::string replay;
  std::optional<int> traffic;
  std::optional<int> live;
  try {
    for (std::size_t i = 0; i < args.size(); ++i) {
      const std::string_view a = args[i];
      auto value = [&]() -> std::string_view {
        if (i + 1 >= args.size()) throw UsageError(std::string(a) + " needs a value");
        return args[++i];
      };
      if (a == "--help" || a == "-h") {
        std::cout << usage();
        return kExitOk;
      } else if (a == "--map") {
        request.mapFile = std::string(value());
      } else if (a == "--from") {
        request.from = integer<arbiter::geometry::Id>(value(), a);
      } else if (a == "--to") {
        request.to = integer<arbiter::geometry::Id>(value(), a);
      } else if (a == "--random-route") {
        request.randomRoute = integer<std::uint64_t>(value(), a);
      } else if (a == "--scenario") {
        request.scenario = std::string(value());
      } else if (a == "--graph") {
        const auto kind = arbiter::behaviors::graphKindFromString(value());
        if (!kind) throw UsageError("--graph needs full or experiment");
        request.graph = *kind;
      } else if (a == "--traffic") {
        traffic = integer<int>(value(), a);
      } else if (a == "--seed") {
        config.seed = integer<std::uint64_t>(value(), a);
      } else if (a == "--out") {
        out = std::string(value());
      } else if (a == "--json") {
        json = true;
      } else if (a == "--lenient") {
        request.lenient = true;
      } else if (a == "--time-limit") {
        config.timeLimit = real(value(), a);
      } else if (a == "--live") {
        const std::string_view v = value();
        const int port = integer<int>(v, a);
        if (port < 1 || port > 65535) throw UsageError("--live needs a port (1-65535), not '" + std::string(v) + "'");
        live = port;
      } else if (a == "--replay") {
        replay = std::string(value());
      } else if (a == "--origin") {
        const std::string v(value());
        const auto comma = v.find(',');
        if (comma == std::string::npos) throw UsageError("--origin needs LAT,LON in degrees");
        const double lat = real(v.substr(0, comma), a), lon = real(v.substr(comma + 1), a);
        if (std::abs(lat) > 90.0 || std::abs(lon) > 180.0) throw UsageError("--origin needs LAT,LON in degrees");
        request.origin = arbiter::geometry::GeoPoint{lat, lon};
      } else {
        throw UsageError("unexpected argument '" + std::string(a) + "'");
      }
    }
  } catch (const UsageError& e) {
    std::cerr << "arbiter drive: " << e.what() << "\n\n" << usage();
    return kExitBadInput;
  }

  if (!replay.empty()) {
    sim::ReplayReport report;
    try {
      report = sim::replayDriveTrace(replay);
    } catch (const std::exception& e) {
      std::cerr << "arbiter drive --replay: " << e.what() << '\n';
      return kExitBadInput;
    }
    std::cout << replay << ": " << report.ticks << " ticks replayed, " << report.mismatches << " differ"
              << (report.firstMismatch.empty() ? "" : "; first: " + report.firstMismatch) << '\n';
    return report.mismatches == 0 ? kExitOk : kExitCheckFailed;
  }

  std::unique_ptr<sim::Scenario> scenario;
  sim::DriveSetup setup;
  std::optional<double> timeLimit;
  if (config.timeLimit > 0.0) timeLimit = config.timeLimit;
  try {
    if (!request.scenario.empty()) {
      // A scenario drive: its own route and start, the full graph, its duration, no random
      // traffic unless asked for.
      const auto seed = config.seed;
      config = sim::scenarioConfig(request.scenario);
      config.seed = seed;
      request.graph = config.graph;
      setup = sim::makeDriveSetup(request);
      scenario = sim::makeTownScenario(request.scenario, sim::generateTown().info, setup.map);
    } else {
      setup = sim::makeDriveSetup(request);
      // The same report as `arbiter map`: every warning, every element a lenient load left out.
      arbiter::geometry::reportLoadIssues(std::cerr, "arbiter drive", request.mapFile, setup.loadIssues);
    }
  } catch (const sim::DriveInputError& e) {
    std::cerr << "arbiter drive: " << e.what() << '\n';
    return kExitBadInput;
  }
  if (timeLimit) config.timeLimit = *timeLimit;
  config.graph = request.graph;
  config.scenario = request.scenario;
  if (traffic) {
    config.traffic.vehicles = *traffic;
    config.traffic.pedestrians = *traffic == 0 ? 0 : sim::TrafficParameters{}.pedestrians;
  }

  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  std::ofstream trace(out / "trace.jsonl", std::ios::binary);
  if (ec || !trace) {
    std::cerr << "arbiter drive: cannot write into " << out.string() << '\n';
    return kExitBadInput;
  }
  std::unique_ptr<arbiter::tools::LiveServer> server;
  if (live) {
    if (!std::filesystem::exists(arbiter::tools::viewBundlePath())) {
      std::cerr << "arbiter drive --live: the page script " << arbiter::tools::viewBundlePath().string()
                << " is missing (arbiter was built without node/npm; see docs/viewer.md)\n";
      return kExitInternalError;
    }
    try {
      server = std::make_unique<arbiter::tools::LiveServer>(*live, out / "trace.jsonl");
    } catch (const std::exception& e) {
      std::cerr << "arbiter drive: --live " << *live << ": " << e.what() << '\n';
      return kExitBadInput;
    }
    std::cout << "live: http://127.0.0.1:" << *live << "/" << std::endl;
  }
  const double routeLength = setup.route ? setup.route->length() : 0.0;
  sim::Simulation simulation(std::move(setup), config, std::move(scenario));
  simulation.setTraceSink([&](const std::string& line) {
    trace << line << '\n';
    if (server) server->push(line);
  });
  const bool terminal = isatty(fileno(stderr)) != 0;
  simulation.run([&](const sim::TickRecord& r) {
    if (terminal && r.tick % 10 == 0) progressBar(r, routeLength);
  });
  if (terminal) std::fputc('\n', stderr);
  trace.close();
  const sim::Summary summary = simulation.summary();
  const std::string text = sim::summaryJson(summary);
  std::ofstream(out / "summary.json") << text;
  {
    std::ofstream timeline(out / "timeline.svg");
    sim::writeTimelineSvg(timeline, simulation);
    std::ofstream mapSvg(out / "map.svg");
    sim::writeMapSvg(mapSvg, simulation);
  }
  if (json) {
    std::cout << text;
  } else {
    std::cout << "drove " << static_cast<long>(summary.distance) << " m of " << static_cast<long>(summary.routeLength)
              << " m in " << summary.simTime << " s (" << summary.end << "), " << summary.realtimeFactor
              << "x real time; collisions " << summary.collisions << ", ticks without decision "
              << summary.ticksWithoutDecision << ", invariant violations " << summary.invariantViolations
              << ", contract breaches " << summary.contractBreaches << ", offroad ticks " << summary.offroadTicks
              << "; wrote " << out.string() << "/{trace.jsonl,summary.json,timeline.svg,map.svg}\n";
  }
  if (server) {
    server->end();
    std::cout << "live: the drive ended (exit code " << sim::exitCode(summary) << "); still serving http://127.0.0.1:"
              << *live << "/ until interrupted" << std::endl;
    for (;;) ::pause();
  }
  return sim::exitCode(summary);
}

}  // namespace

ARBITER_SUBCOMMAND(drive, "drive the behaviors in closed loop (simulator, traffic, scenarios)", runDrive);

#endif  // ARBITER_HAVE_SIMULATION
