// A downstream user of the installed kernel: one priority arbitrator with a fallback.
#include <arbiter/arbitration/arbitration.hpp>
#include <iostream>
#include <memory>

namespace arb = arbiter::arbitration;

struct World {
  bool obstacle = false;
};

int main() {
  auto cruise = arb::makeBehavior<World, int>(
      "Cruise", [](const World& w, arb::Time) { return !w.obstacle; }, [](const World&, arb::Time) { return false; },
      [](const World&, arb::Time) { return 1; });
  auto stop = arb::makeBehavior<World, int>(
      "SafeStop", [](const World&, arb::Time) { return true; }, [](const World&, arb::Time) { return false; },
      [](const World&, arb::Time) { return 0; }, arb::Contracts::lastResort());
  auto root = std::make_shared<arb::PriorityArbitrator<World, int>>("Root");
  root->addOption(cruise).addOption(stop);
  arb::Graph<World, int> graph(root);
  const auto a = graph.tick(World{false}, arb::Time{0.0});
  const auto b = graph.tick(World{true}, arb::Time{0.1});
  arb::printTrace(std::cout, graph.structure(), graph.trace());
  if (!a || *a.command != 1 || !b || *b.command != 0) {
    std::cerr << "downstream: unexpected decisions\n";
    return 1;
  }
  std::cout << "downstream: ok\n";
  return 0;
}
