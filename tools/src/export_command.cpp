// `arbiter export --format FORMAT GRAPH.json`: writes a graph in another form. Formats are a
// table (kFormats below): adding one (e.g. promela) means adding one entry.

#if defined(ARBITER_HAVE_VERIFICATION)

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

#include "arbiter/arbitration/describe.hpp"
#include "arbiter/examples/paper_graphs.hpp"
#include "arbiter/tools/subcommand.hpp"
#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/promela.hpp"
#include "arbiter/verification/report.hpp"
#include "arbiter/verification/smt.hpp"
#if defined(ARBITER_HAVE_BEHAVIORS)
#include "arbiter/behaviors/graphs.hpp"
#endif

namespace {

namespace arb = arbiter::arbitration;
namespace ver = arbiter::verification;
namespace tools = arbiter::tools;

/// Output of a format, or an error message (exit 2) when `ok` is false.
struct Exported {
  bool ok = true;
  std::string text;
};

struct Format {
  const char* name;
  const char* description;
  std::function<Exported(const arb::GraphStructure&)> write;
};

Exported svgOf(const arb::GraphStructure& s) {
  auto svg = ver::toSvg(s);
  if (!svg) return {false, "Graphviz 'dot' failed or is not installed (Debian package graphviz); --format dot works without it"};
  return {true, std::move(*svg)};
}

const std::vector<Format>& formats() {
  static const std::vector<Format> table{
      {"json", "the graph file format (docs/graph-format.md)",
       [](const arb::GraphStructure& s) { return Exported{true, ver::writeGraph(s)}; }},
      {"dot", "Graphviz DOT: schemes, flags, contracts, option order",
       [](const arb::GraphStructure& s) { return Exported{true, ver::toDot(s)}; }},
      {"svg", "the DOT view rendered by Graphviz", svgOf},
      {"smtlib", "SMT-LIB 2 queries of Inv and I1-I5, for z3 or cvc5 (docs/verification.md)",
       [](const arb::GraphStructure& s) { return Exported{true, ver::exportSmtlib(s)}; }},
      {"promela", "Promela model of the whole graph with LTL properties, for SPIN (docs/verification.md)",
       [](const arb::GraphStructure& s) { return Exported{true, ver::toPromela(s).text}; }},
  };
  return table;
}

std::string usage() {
  std::string text =
      "usage: arbiter export --format FORMAT (GRAPH.json | --graph full|experiment | --example NAME)\n"
      "                      [-o FILE]\n\n"
      "Writes the graph in FORMAT to FILE (default: standard output). --graph takes the graph that\n"
      "drives, built from the real driving behaviors (the paper's full automated-driving graph or\n"
      "its experiment graph), as it describes itself. --example takes the table-driven stand-ins\n"
      "of those graphs: 'experiment' or 'automated-driving', or 'random:N[:SEED]', a reproducible\n"
      "random well-formed graph of about N behaviors (for benchmarks).\n\nformats:\n";
  for (const auto& f : formats()) text += "  " + std::string(f.name) + std::string(8 - std::string(f.name).size(), ' ') + f.description + "\n";
  text += "\nexit: 0 written, 2 bad input or usage\n";
  return text;
}

int runExport(tools::Args args) {
  std::string format;
  std::string graphPath;
  std::string example;
  std::string output;
  std::string driving;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << usage();
      return tools::kExitOk;
    }
    if (a == "--format" || a == "--example" || a == "--graph" || a == "-o" || a == "--output") {
      if (i + 1 >= args.size()) {
        std::cerr << "arbiter export: " << a << " needs a value\n";
        return tools::kExitBadInput;
      }
      const std::string v(args[++i]);
      (a == "--format" ? format : a == "--example" ? example : a == "--graph" ? driving : output) = v;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "arbiter export: unknown option '" << a << "' (see --help)\n";
      return tools::kExitBadInput;
    } else {
      graphPath = std::string(a);
    }
  }
  const Format* chosen = nullptr;
  for (const auto& f : formats()) {
    if (format == f.name) chosen = &f;
  }
  if (!chosen) {
    std::cerr << "arbiter export: " << (format.empty() ? "--format is required" : "unknown format '" + format + "'") << "\n\n"
              << usage();
    return tools::kExitBadInput;
  }
  if (int(!graphPath.empty()) + int(!example.empty()) + int(!driving.empty()) != 1) {
    std::cerr << "arbiter export: give a graph file, --graph KIND or --example NAME (one of them)\n";
    return tools::kExitBadInput;
  }
  arb::GraphStructure structure;
  if (!driving.empty()) {
#if defined(ARBITER_HAVE_BEHAVIORS)
    const auto kind = arbiter::behaviors::graphKindFromString(driving);
    if (!kind) {
      std::cerr << "arbiter export: unknown --graph '" << driving << "' (full, experiment)\n";
      return tools::kExitBadInput;
    }
    structure = arb::describe(*arbiter::behaviors::makeStack(*kind).root);
#else
    std::cerr << "arbiter export: --graph needs the behaviors module, which this build left out\n";
    return tools::kExitBadInput;
#endif
  } else if (!example.empty()) {
    if (example == "experiment") {
      structure = arb::describe(*arbiter::examples::experimentGraph());
    } else if (example == "automated-driving") {
      structure = arb::describe(*arbiter::examples::automatedDrivingGraph());
    } else if (example.rfind("random:", 0) == 0) {
      // random:N[:SEED]: a reproducible random well-formed graph of about N behaviors
      const auto rest = example.substr(7);
      const auto colon = rest.find(':');
      try {
        const auto n = std::stoul(rest.substr(0, colon));
        const auto seed = colon == std::string::npos ? 1ul : std::stoul(rest.substr(colon + 1));
        if (n < 2) throw std::invalid_argument("n");
        structure = ver::randomStructure(n, seed);
      } catch (const std::exception&) {
        std::cerr << "arbiter export: --example random:N[:SEED] needs N >= 2 and an integer seed\n";
        return tools::kExitBadInput;
      }
    } else {
      std::cerr << "arbiter export: unknown example '" << example << "' (experiment, automated-driving, random:N[:SEED])\n";
      return tools::kExitBadInput;
    }
  } else {
    try {
      structure = ver::readGraphFile(graphPath);
    } catch (const ver::FormatError& e) {
      std::cerr << "arbiter export: " << e.what() << '\n';
      return tools::kExitBadInput;
    }
  }
  const auto result = chosen->write(structure);
  if (!result.ok) {
    std::cerr << "arbiter export: " << result.text << '\n';
    return tools::kExitBadInput;
  }
  if (output.empty()) {
    std::cout << result.text;
  } else {
    std::ofstream out(output, std::ios::binary);
    if (!(out << result.text)) {
      std::cerr << "arbiter export: cannot write " << output << '\n';
      return tools::kExitBadInput;
    }
  }
  return tools::kExitOk;
}

}  // namespace

ARBITER_SUBCOMMAND(export, "write a graph as json, dot, svg, smtlib or promela", runExport);

#endif
