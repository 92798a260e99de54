// `arbiter replay FILE`: runs a replay file (a counterexample of `arbiter verify`) through the
// real kernel, prints each tick's trace and the invariants the tick violates; or, with
// --trace, reads a trace file (JSON Lines) back and prints it.

#if defined(ARBITER_HAVE_VERIFICATION)

#include <fstream>
#include <iostream>
#include <string>

#include "arbiter/arbitration/print.hpp"
#include "arbiter/tools/subcommand.hpp"
#include "arbiter/verification/format.hpp"
#include "arbiter/verification/replay.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ver = arbiter::verification;
namespace tools = arbiter::tools;

constexpr const char* kUsage =
    "usage: arbiter replay REPLAY.json [--trace-out TRACE.jsonl] [--all]\n"
    "       arbiter replay --trace TRACE.jsonl --graph GRAPH.json\n\n"
    "Runs the replay file's ticks through the real kernel (the abstract graph of its graph,\n"
    "restored to its state), prints every tick's decision trace and checks I1-I5 on it at run\n"
    "time. --trace-out writes the traces as JSON Lines. --all also lists nodes that were not\n"
    "evaluated. With --trace, prints a trace file against its graph.\n\n"
    "exit: 0 no violation, 1 a tick violates an invariant, 2 bad input\n";

int printTraceFile(const std::string& tracePath, const std::string& graphPath, bool all) {
  try {
    const auto structure = ver::readGraphFile(graphPath);
    std::vector<std::size_t> lines;
    const auto traces = ver::readTraceFile(tracePath, &lines);
    if (traces.empty()) {
      std::cerr << "arbiter replay: " << tracePath << ": no ticks (the trace file has no lines)\n";
      return tools::kExitBadInput;
    }
    // Every line is checked against the graph before anything is printed.
    for (std::size_t k = 0; k < traces.size(); ++k) {
      if (const auto problem = ver::checkTraceAgainst(structure, traces[k], tracePath, lines[k]); !problem.empty()) {
        std::cerr << "arbiter replay: " << problem << '\n';
        return tools::kExitBadInput;
      }
    }
    for (const auto& t : traces) arb::printTrace(std::cout, structure, t, {.showUnevaluated = all, .colour = false});
  } catch (const ver::FormatError& e) {
    std::cerr << "arbiter replay: " << e.what() << '\n';
    return tools::kExitBadInput;
  }
  return tools::kExitOk;
}

int runReplay(tools::Args args) {
  std::string replayPath;
  std::string traceOut;
  std::string traceIn;
  std::string graphPath;
  bool all = false;
  for (std::size_t i = 0; i < args.size(); ++i) {
    const auto a = args[i];
    if (a == "--help" || a == "-h") {
      std::cout << kUsage;
      return tools::kExitOk;
    }
    if (a == "--all") {
      all = true;
    } else if (a == "--trace-out" || a == "--trace" || a == "--graph") {
      if (i + 1 >= args.size()) {
        std::cerr << "arbiter replay: " << a << " needs a value\n";
        return tools::kExitBadInput;
      }
      const std::string v(args[++i]);
      (a == "--trace-out" ? traceOut : a == "--trace" ? traceIn : graphPath) = v;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "arbiter replay: unknown option '" << a << "' (see --help)\n";
      return tools::kExitBadInput;
    } else {
      replayPath = std::string(a);
    }
  }
  if (!traceIn.empty()) {
    if (graphPath.empty()) {
      std::cerr << "arbiter replay: --trace needs --graph GRAPH.json\n";
      return tools::kExitBadInput;
    }
    return printTraceFile(traceIn, graphPath, all);
  }
  if (replayPath.empty()) {
    std::cerr << kUsage;
    return tools::kExitBadInput;
  }
  ver::ReplayFile replay;
  std::vector<ver::ReplayTickResult> results;
  try {
    replay = ver::readReplayFile(replayPath);
    results = ver::runReplay(replay);
  } catch (const ver::FormatError& e) {
    std::cerr << "arbiter replay: " << e.what() << '\n';
    return tools::kExitBadInput;
  } catch (const std::invalid_argument& e) {
    std::cerr << "arbiter replay: " << replayPath << ": " << e.what() << '\n';
    return tools::kExitBadInput;
  }
  if (!replay.description.empty()) std::cout << "replay: " << replay.description << "\n";
  std::cout << "graph: '" << replay.structure[0].name << "', " << replay.structure.size() << " nodes; "
            << replay.ticks.size() << " tick(s) from the recorded state\n\n";
  std::ofstream traces;
  if (!traceOut.empty()) traces.open(traceOut);
  bool violated = false;
  bool claimedShown = replay.invariant.empty();
  for (const auto& r : results) {
    arb::printTrace(std::cout, replay.structure, r.trace, {.showUnevaluated = all, .colour = false});
    if (traces) traces << ver::writeTraceLine(r.trace) << '\n';
    for (const auto& v : r.violations) {
      std::cout << "  VIOLATION " << v.invariant << ": " << v.message << '\n';
      violated = true;
      claimedShown = claimedShown || v.invariant == replay.invariant;
    }
    if (r.violations.empty()) std::cout << "  no invariant violated in this tick\n";
    std::cout << '\n';
  }
  if (!claimedShown) {
    std::cout << "the kernel does not show the claimed violation of " << replay.invariant << '\n';
  } else if (!replay.invariant.empty()) {
    std::cout << "the kernel shows the violation of " << replay.invariant << '\n';
  }
  return violated ? tools::kExitCheckFailed : tools::kExitOk;
}

}  // namespace

ARBITER_SUBCOMMAND(replay, "run a replay file through the kernel, or print a trace file", runReplay);

#endif
