// Lint, the graph file reader and writer, and the shadow analysis (shadow.hpp) on deep and wide
// graphs: all linear. A chain of N levels (priority, random, sequence in turn, each with one
// behavior beside it, ending in a last resort) and a priority root with N behavior options.

#include <benchmark/benchmark.h>

#include <string>

#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/shadow.hpp"

namespace {

namespace arb = arbiter::arbitration;
namespace v = arbiter::verification;

arb::GraphStructure chain(std::size_t depth) {
  arb::GraphStructure s;
  const auto add = [&](arb::NodeKind kind, std::int32_t parent, const std::string& name) {
    arb::NodeInfo n;
    n.kind = kind;
    n.name = name;
    n.parent = parent;
    const auto index = static_cast<std::int32_t>(s.size());
    if (parent >= 0) {
      auto& p = s[static_cast<std::size_t>(parent)];
      n.indexInParent = static_cast<std::int32_t>(p.children.size());
      n.depth = p.depth + 1;
      p.children.push_back(index);
    }
    s.push_back(n);
    return index;
  };
  const arb::NodeKind kinds[] = {arb::NodeKind::Priority, arb::NodeKind::Random, arb::NodeKind::Sequence};
  std::vector<std::int32_t> levels;
  const auto root = add(arb::NodeKind::Priority, -1, "Root");
  auto parent = root;
  for (std::size_t k = 0; k < depth; ++k) {
    parent = add(kinds[k % 3], parent, "L" + std::to_string(k));
    levels.push_back(parent);
  }
  s[static_cast<std::size_t>(add(arb::NodeKind::Behavior, parent, "LR"))].contracts = arb::Contracts::lastResort();
  // The behavior beside each level comes after the chain below it: in pre-order, from the bottom up.
  for (std::size_t k = depth; k-- > 0;) add(arb::NodeKind::Behavior, levels[k], "b" + std::to_string(k));
  s[static_cast<std::size_t>(add(arb::NodeKind::Behavior, root, "SafeStop"))].contracts = arb::Contracts::lastResort();
  arb::validateStructure(s);
  return s;
}

arb::GraphStructure wide(std::size_t options) {
  arb::GraphStructure s(options + 2);
  s[0].name = "Root";
  s[0].kind = arb::NodeKind::Priority;
  for (std::size_t k = 1; k < s.size(); ++k) {
    s[k].name = "b" + std::to_string(k);
    s[k].parent = 0;
    s[k].indexInParent = static_cast<std::int32_t>(k - 1);
    s[k].depth = 1;
    s[0].children.push_back(static_cast<std::int32_t>(k));
  }
  s.back().name = "SafeStop";
  s.back().contracts = arb::Contracts::lastResort();
  return s;
}

void BM_LintDeepChain(benchmark::State& state) {
  const auto text = v::writeGraph(v::parseGraph(v::writeGraph(chain(static_cast<std::size_t>(state.range(0))))));
  for (auto _ : state) benchmark::DoNotOptimize(v::lint(v::parseGraph(text)));
  state.counters["bytes"] = static_cast<double>(text.size());
}
BENCHMARK(BM_LintDeepChain)->Arg(500)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_ReadWriteDeepChain(benchmark::State& state) {
  const auto text = v::writeGraph(chain(static_cast<std::size_t>(state.range(0))));
  for (auto _ : state) benchmark::DoNotOptimize(v::writeGraph(v::parseGraph(text)));
}
BENCHMARK(BM_ReadWriteDeepChain)->Arg(10000)->Unit(benchmark::kMillisecond);

void BM_LintWide(benchmark::State& state) {
  const auto s = wide(static_cast<std::size_t>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(v::lint(s));
}
BENCHMARK(BM_LintWide)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_ShadowAnalysisRandom(benchmark::State& state) {
  const auto s = v::plantedStructure(static_cast<std::size_t>(state.range(0)), 1);
  for (auto _ : state) benchmark::DoNotOptimize(v::ShadowAnalysis(s, v::fallbackOf(s)).verdict().shadowed);
  state.counters["nodes"] = static_cast<double>(s.size());
}
BENCHMARK(BM_ShadowAnalysisRandom)->Arg(2000)->Arg(20000)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
