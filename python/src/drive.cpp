// The closed loop from Python (simulation/): one drive as `arbiter drive` makes it
// (tools/src/drive_command.cpp), the summary as the JSON of summary.json and the trace as the
// lines of trace.jsonl, kept in memory or written with the pictures into an output folder.
// Bad input raises arbiter.DriveInputError with the message the command line prints before it
// exits with code 2.

#include <pybind11/stl.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/simulation/drive.hpp"
#include "arbiter/simulation/scenario.hpp"
#include "common.hpp"

namespace arbiter::python {

namespace sim = arbiter::simulation;

namespace {

// Created once at import and kept for the interpreter's life (module state, as in module.cpp).
PyObject* gDriveInputError = nullptr;

std::string pathText(const py::object& path) {
  return std::string(py::str(py::module_::import("os").attr("fspath")(path)));
}

py::dict drive(const std::string& graph, const py::object& mapFile, const py::object& origin, bool lenient,
               std::optional<geometry::Id> from, std::optional<geometry::Id> to, std::optional<std::uint64_t> randomRoute,
               const std::string& scenarioName, std::uint64_t seed, std::optional<int> traffic, double timeLimit,
               const py::object& outDir) {
  sim::DriveRequest request;
  sim::SimulationConfig config;
  const auto kind = behaviors::graphKindFromString(graph);
  if (!kind) throw sim::DriveInputError("--graph needs full or experiment");
  request.graph = *kind;
  if (!mapFile.is_none()) request.mapFile = pathText(mapFile);
  if (!origin.is_none()) {
    const auto latLon = origin.cast<std::vector<double>>();
    if (latLon.size() != 2 || !std::isfinite(latLon[0]) || !std::isfinite(latLon[1]) || std::abs(latLon[0]) > 90.0 ||
        std::abs(latLon[1]) > 180.0) {
      throw sim::DriveInputError("--origin needs LAT,LON in degrees");
    }
    request.origin = geometry::GeoPoint{latLon[0], latLon[1]};
  }
  request.lenient = lenient;
  request.from = from;
  request.to = to;
  request.randomRoute = randomRoute;
  request.scenario = scenarioName;
  if (traffic && *traffic < 0) {
    throw sim::DriveInputError("--traffic needs a non-negative integer, not '" + std::to_string(*traffic) + "'");
  }
  if (!std::isfinite(timeLimit) || timeLimit < 0.0) {
    throw sim::DriveInputError("--time-limit needs a non-negative number of seconds, not '" +
                               std::string(py::str(py::float_(timeLimit))) + "'");
  }
  // As `arbiter drive --scenario`: the scenario's route, start, duration, no random traffic.
  if (!request.scenario.empty()) {
    config = sim::scenarioConfig(request.scenario);
    request.graph = config.graph;
  }
  config.seed = seed;
  if (timeLimit > 0.0) config.timeLimit = timeLimit;

  sim::DriveSetup setup = sim::makeDriveSetup(request);
  std::unique_ptr<sim::Scenario> scenario;
  if (!request.scenario.empty()) scenario = sim::makeTownScenario(request.scenario, sim::generateTown().info, setup.map);
  config.graph = request.graph;
  config.scenario = request.scenario;
  if (traffic) {
    config.traffic.vehicles = *traffic;
    config.traffic.pedestrians = *traffic == 0 ? 0 : sim::TrafficParameters{}.pedestrians;
  }

  std::optional<std::filesystem::path> out;
  std::ofstream trace;
  if (!outDir.is_none()) {
    out = pathText(outDir);
    std::error_code ec;
    std::filesystem::create_directories(*out, ec);
    trace.open(*out / "trace.jsonl", std::ios::binary);
    if (ec || !trace) throw sim::DriveInputError("cannot write into " + out->string());
  }

  py::list lines;
  sim::Simulation simulation(std::move(setup), config, std::move(scenario));
  if (out) {
    simulation.setTraceSink([&](const std::string& line) { trace << line << '\n'; });
  } else {
    simulation.setTraceSink([&](const std::string& line) { lines.append(py::str(line)); });
  }
  // Ctrl-C ends a long drive (the GIL is held throughout: the loop calls no Python code).
  simulation.run([](const sim::TickRecord& r) {
    if (r.tick % 10 == 0 && PyErr_CheckSignals() != 0) throw py::error_already_set();
  });
  const sim::Summary summary = simulation.summary();
  const std::string text = sim::summaryJson(summary);
  if (out) {
    trace.close();
    std::ofstream(*out / "summary.json") << text;
    std::ofstream timeline(*out / "timeline.svg");
    sim::writeTimelineSvg(timeline, simulation);
    std::ofstream mapSvg(*out / "map.svg");
    sim::writeMapSvg(mapSvg, simulation);
    if (!trace || !timeline || !mapSvg) throw sim::DriveInputError("cannot write into " + out->string());
  }

  py::dict result;
  result["summary"] = text;
  result["exit_code"] = sim::exitCode(summary);
  result["trace"] = out ? py::object(py::none()) : py::object(lines);
  return result;
}

}  // namespace

void bindDrive(py::module_& m) {
  gDriveInputError = PyErr_NewExceptionWithDoc("arbiter.DriveInputError",
                                               "Bad input of a drive (a map, a lanelet, a route, a scenario or an option); "
                                               "the message is the one `arbiter drive` prints before it exits with code 2.",
                                               PyExc_ValueError, nullptr);
  m.attr("DriveInputError") = py::reinterpret_borrow<py::object>(gDriveInputError);
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const sim::DriveInputError& e) {
      PyErr_SetString(gDriveInputError, e.what());
    }
  });

  m.def("_drive", &drive, py::kw_only(), py::arg("graph"), py::arg("map_file"), py::arg("origin"), py::arg("lenient"),
        py::arg("from_lanelet"), py::arg("to_lanelet"), py::arg("random_route"), py::arg("scenario"), py::arg("seed"),
        py::arg("traffic"), py::arg("time_limit"), py::arg("out_dir"),
        "One closed-loop drive (arbiter.drive wraps it): {'summary': summary.json's text, 'exit_code': 0 or 1,\n"
        "'trace': the lines of trace.jsonl, or None when they were written into out_dir}.");
}

}  // namespace arbiter::python
