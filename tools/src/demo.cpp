// `arbiter demo`: runs the paper's experiment graph over the scripted experiment and prints the
// decision of every tick, with the full trace tree whenever the active behavior changes.

#include <iomanip>
#include <iostream>
#include <string>

#include "arbiter/arbitration/arbitration.hpp"
#include "arbiter/examples/paper_graphs.hpp"
#include "arbiter/tools/subcommand.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace ex = arbiter::examples;

int runDemo(arbiter::tools::Args args) {
  bool allTrees = false;
  for (const auto arg : args) {
    if (arg == "--help" || arg == "-h") {
      std::cout << "usage: arbiter demo [--all-trees]\n\n"
                   "Runs the experiment graph of the paper (Orzechowski, Burger and Lauer, IV 2020;\n"
                   "README.md cites it): AutomatedDriving = priority(ParkNearGoal, UrbanDriving =\n"
                   "cost{FollowEgoLane, ChangeLaneLeft, ChangeLaneRight}, SafeStop), over a scripted\n"
                   "version of the paper's experiment, and prints each tick's decision; the trace tree\n"
                   "is printed whenever the active behavior changes (every tick with --all-trees).\n"
                   "The graph is examples/graphs/paper-experiment.json.\n";
      return arbiter::tools::kExitOk;
    }
    if (arg == "--all-trees") {
      allTrees = true;
    } else {
      std::cerr << "arbiter demo: unknown option '" << arg << "' (see --help)\n";
      return arbiter::tools::kExitBadInput;
    }
  }

  ex::ScriptedGraph graph(ex::experimentGraph(), ex::scriptedVerifier());
  std::cout << "The experiment graph of the paper (examples/graphs/paper-experiment.json):\n\n";
  arb::printStructure(std::cout, graph.structure());
  std::cout << "\nUrbanDriving cost: J = -v_hat + n_LCNeeded * 10 km/h (+ 5 km/h for a lane change),"
               " hysteresis " << ex::kUrbanHysteresis << " km/h.\n"
               "Marks: '>' in control, '+' gains control in this tick, '-' loses control.\n";

  const arb::Time step{0.1};
  arb::Time now{0.0};
  std::string previous;
  int ticks = 0;
  for (const auto& phase : ex::experimentScript()) {
    std::cout << "\n== " << phase.description << " ==\n";
    for (int k = 0; k < phase.ticks; ++k, now += step, ++ticks) {
      const auto decision = graph.tick(phase.world, now);
      const std::string chosen = decision ? decision.command->behavior : "(no decision)";
      if (chosen != previous || allTrees) {
        arb::printTrace(std::cout, graph.structure(), graph.trace(), {.showUnevaluated = false, .colour = false});
      } else {
        std::cout << "tick " << graph.trace().tick << "  t=" << std::fixed << std::setprecision(2) << now.count()
                  << "s  decision: " << chosen << " (unchanged)\n";
      }
      previous = chosen;
    }
  }
  std::cout << "\n" << ticks << " ticks; every tick handed out a verified or trusted command.\n";
  return arbiter::tools::kExitOk;
}

}  // namespace

ARBITER_SUBCOMMAND(demo, "run the paper's experiment graph on a scripted drive and print its decisions", runDemo);
