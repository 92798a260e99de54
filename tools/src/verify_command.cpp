// `arbiter verify GRAPH.json`: lint, then the SMT proof of Inv and I1-I5 (docs/verification.md).
// Counterexamples are shrunk, written as replay files and replayed through the real kernel.

#if defined(ARBITER_HAVE_VERIFICATION)

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <sstream>
#include <string>

#include "arbiter/tools/subcommand.hpp"
#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/replay.hpp"
#include "arbiter/verification/report.hpp"
#include "arbiter/verification/smt.hpp"

namespace {

namespace ver = arbiter::verification;
namespace tools = arbiter::tools;

constexpr const char* kUsage =
    "usage: arbiter verify GRAPH.json [--engine smt] [--json] [--out DIR] [--no-shrink]\n\n"
    "Lints the graph, then proves with z3, for every state satisfying the structural invariant\n"
    "Inv (G1): Inv is inductive, I1 never no decision, I2 fallback reachable and not shadowed,\n"
    "I3 commitment respected, I4 only applicable options selected, I5 scheme order, and that\n"
    "the fallback can be selected (I2-witness). I6 (lifecycle) is a runtime property.\n"
    "A violated invariant gets a shrunk counterexample, written to DIR (default: the current\n"
    "directory) as GRAPH.<id>.replay.json and replayed through the kernel; run it again with\n"
    "'arbiter replay FILE'.\n\n"
    "  --engine smt   the engine (smt is the only one in this build)\n"
    "  --json         print the report as JSON\n"
    "  --out DIR      where counterexample files go\n"
    "  --no-shrink    keep counterexamples as the solver found them\n\n"
    "exit: 0 every invariant holds, 1 a violation or a lint error, 2 bad input\n";

std::string seconds(double s) {
  std::ostringstream out;
  out << std::fixed << std::setprecision(s < 0.1 ? 4 : 3) << s << " s";
  return out.str();
}

int runVerify(tools::Args args) {
  std::string graphPath;
  std::string outDir = ".";
  bool json = false;
  ver::EncodingOptions options;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return tools::kExitOk;
    }
    if (a == "--json") {
      json = true;
    } else if (a == "--no-shrink") {
      options.shrink = false;
    } else if (a == "--engine" || a == "--out") {
      if (i + 1 >= args.size()) {
        std::cerr << "arbiter verify: " << a << " needs a value\n";
        return tools::kExitBadInput;
      }
      const auto v = args[++i];
      if (a == "--engine" && v != "smt") {
        std::cerr << "arbiter verify: unknown engine '" << v << "' (this build has: smt)\n";
        return tools::kExitBadInput;
      }
      if (a == "--out") outDir = std::string(v);
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "arbiter verify: unknown option '" << a << "' (see --help)\n";
      return tools::kExitBadInput;
    } else if (graphPath.empty()) {
      graphPath = std::string(a);
    } else {
      std::cerr << "arbiter verify: one graph file only\n";
      return tools::kExitBadInput;
    }
  }
  if (graphPath.empty()) {
    std::cerr << kUsage;
    return tools::kExitBadInput;
  }
  arbiter::arbitration::GraphStructure structure;
  try {
    structure = ver::readGraphFile(graphPath);
  } catch (const ver::FormatError& e) {
    std::cerr << "arbiter verify: " << e.what() << '\n';
    return tools::kExitBadInput;
  }

  const auto findings = ver::lint(structure);
  const auto report = ver::verifySmt(structure, options);

  // Counterexample files, each replayed through the kernel at once.
  std::vector<std::string> files(report.results.size());
  std::vector<std::string> replayed(report.results.size());
  const std::string stem = std::filesystem::path(graphPath).stem().string();
  for (std::size_t i = 0; i < report.results.size(); ++i) {
    const auto& r = report.results[i];
    if (!r.counterexample) continue;
    std::error_code ec;
    std::filesystem::create_directories(outDir, ec);
    const auto file = (std::filesystem::path(outDir) / (stem + "." + r.id + ".replay.json")).string();
    auto replay = ver::replayOf(structure, r, std::filesystem::absolute(graphPath).string());
    std::ofstream(file) << ver::writeReplay(replay);
    files[i] = file;
    try {
      const auto run = ver::runReplay(replay);
      bool shown = false;
      for (const auto& v : run.front().violations) shown = shown || v.invariant == r.id;
      replayed[i] = shown ? "the kernel shows it" : "the kernel does not show it (see docs/verification.md)";
    } catch (const std::exception& e) {
      replayed[i] = std::string("replay failed: ") + e.what();
    }
  }

  if (json) {
    std::cout << ver::verifyJson(structure, findings, report, files);
  } else {
    std::cout << "graph " << graphPath << ": '" << structure[0].name << "', " << structure.size() << " nodes\n";
    std::cout << "lint: " << (findings.empty() ? "no findings" : std::to_string(findings.size()) + " finding(s)") << '\n';
    for (const auto& f : findings) {
      std::cout << "  " << f.id << ' ' << ver::toString(f.severity) << ": " << f.message << '\n';
    }
    std::cout << "encoding: " << report.variables << " variables, " << report.assertions << " assertions, "
              << seconds(report.encodeSeconds) << "\n\n";
    std::cout << std::left << std::setw(11) << "invariant" << std::setw(12) << "verdict" << std::setw(7) << "engine"
              << std::setw(10) << "time" << "counterexample\n";
    for (std::size_t i = 0; i < report.results.size(); ++i) {
      const auto& r = report.results[i];
      std::cout << std::left << std::setw(11) << r.id << std::setw(12) << ver::toString(r.verdict) << std::setw(7)
                << r.engine << std::setw(10) << (r.engine == "smt" ? seconds(r.seconds) : "-")
                << (files[i].empty() ? "-" : files[i]) << '\n';
    }
    for (std::size_t i = 0; i < report.results.size(); ++i) {
      const auto& r = report.results[i];
      if (r.verdict != ver::CheckResult::Verdict::Violated) continue;
      std::cout << '\n' << r.id << " (" << r.title << "): " << r.detail << '\n';
      if (!replayed[i].empty()) std::cout << "  replay: " << replayed[i] << '\n';
    }
    const bool ok = report.allHold() && !ver::hasErrors(findings);
    std::cout << '\n' << (ok ? "all invariants hold" : "verification FAILED") << '\n';
  }
  return report.allHold() && !ver::hasErrors(findings) ? tools::kExitOk : tools::kExitCheckFailed;
}

}  // namespace

ARBITER_SUBCOMMAND(verify, "prove the invariants of a graph file with z3 (lint first)", runVerify);

#endif
