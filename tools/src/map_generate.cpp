// `arbiter map generate --out FILE`: writes the embedded town (simulation/town.hpp) as a
// Lanelet2 OSM file. Dispatched from `arbiter map` (map_command.cpp).

#if defined(ARBITER_HAVE_SIMULATION)

#include <fstream>
#include <iostream>
#include <string>

#include "arbiter/geometry/routing.hpp"
#include "arbiter/simulation/town.hpp"
#include "arbiter/tools/subcommand.hpp"

namespace arbiter::tools {

int runMapGenerate(Args args) {
  constexpr const char* usage =
      "usage: arbiter map generate --out FILE\n\n"
      "Writes arbiter's embedded town as a Lanelet2 OSM file (WGS84 coordinates around lat 49.0, lon 8.4):\n"
      "arterials and side streets, 15 junctions with right of way (4 with traffic lights), a roundabout,\n"
      "crosswalks, three parking lots and a highway with ramps. `arbiter map info FILE` reads it back.\n";
  std::string out;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const std::string_view a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage;
      return kExitOk;
    }
    if ((a == "--out" || a == "-o") && i + 1 < args.size()) {
      out = std::string(args[++i]);
    } else {
      std::cerr << "arbiter map generate: unexpected argument '" << a << "'\n\n" << usage;
      return kExitBadInput;
    }
  }
  if (out.empty()) {
    std::cerr << "arbiter map generate: --out FILE is required\n\n" << usage;
    return kExitBadInput;
  }
  const simulation::Town town = simulation::generateTown();
  std::ofstream file(out, std::ios::binary);
  file << town.osm;
  if (!file.flush()) {
    std::cerr << "arbiter map generate: cannot write " << out << '\n';
    return kExitBadInput;
  }
  // Read it back as any map would be, and say what it holds.
  const geometry::LaneletMap map = simulation::loadTown(town, out);
  const geometry::RoutingGraph graph(map);
  const auto experiment = simulation::townRoute(graph, town.info.experiment);
  const auto full = simulation::townRoute(graph, town.info.full);
  std::cout << "wrote " << out << ": " << map.lanelets().size() << " lanelets, " << town.info.intersections.size()
            << " intersections, a roundabout, " << town.info.crosswalks.size() << " crosswalks, "
            << town.info.parkingAreas.size() << " parking lots; default routes "
            << (experiment ? static_cast<long>(experiment->length()) : -1L) << " m (experiment) and "
            << (full ? static_cast<long>(full->length()) : -1L) << " m (full graph, with the highway)\n";
  return kExitOk;
}

}  // namespace arbiter::tools

#endif  // ARBITER_HAVE_SIMULATION
