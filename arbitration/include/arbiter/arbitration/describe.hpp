#pragma once
// describe(root): the structure of a live graph as plain data (GraphStructure, pre-order), the
// input of the static checks and of the graph file format.

#include <memory>
#include <stdexcept>
#include <unordered_set>
#include <utility>
#include <vector>

#include "arbiter/arbitration/arbitrator.hpp"
#include "arbiter/arbitration/cost_arbitrator.hpp"
#include "arbiter/arbitration/random_arbitrator.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::arbitration {

template <typename Env, typename Cmd>
struct DescribedGraph {
  GraphStructure structure;
  std::vector<Node<Env, Cmd>*> nodes;  ///< the live node of each structure entry
};

/// Walks the graph below `root` in pre-order. Throws std::invalid_argument when a node appears
/// twice (G3).
template <typename Env, typename Cmd>
DescribedGraph<Env, Cmd> describeWithNodes(Node<Env, Cmd>& root) {
  DescribedGraph<Env, Cmd> out;
  std::unordered_set<const Node<Env, Cmd>*> seen;
  struct Frame {
    Node<Env, Cmd>* node;
    std::int32_t parent;
    std::int32_t indexInParent;
    const Option<Env, Cmd>* option;
  };
  std::vector<Frame> stack{{&root, -1, -1, nullptr}};
  while (!stack.empty()) {
    const Frame f = stack.back();
    stack.pop_back();
    if (!seen.insert(f.node).second) {
      throw std::invalid_argument("arbiter: node '" + f.node->name() + "' appears twice in the graph (second time under '" +
                                  out.structure[static_cast<std::size_t>(f.parent)].name +
                                  "'); every behavior instance must have exactly one place (G3)");
    }
    const auto index = static_cast<std::int32_t>(out.structure.size());
    NodeInfo info;
    info.name = f.node->name();
    info.kind = f.node->kind();
    info.parent = f.parent;
    info.indexInParent = f.indexInParent;
    info.depth = f.parent < 0 ? 0 : out.structure[static_cast<std::size_t>(f.parent)].depth + 1;
    info.contracts = f.node->contracts();
    if (f.option) {
      info.flags = f.option->flags;
      info.weight = f.option->weight;
    }
    if (const auto* cost = dynamic_cast<const CostArbitrator<Env, Cmd>*>(f.node)) {
      info.hysteresis = cost->settings().hysteresis;
      info.minDwell = cost->settings().minDwell.count();
      info.finiteCost = cost->settings().finiteCost;
    }
    if (const auto* random = dynamic_cast<const RandomArbitrator<Env, Cmd>*>(f.node)) info.seed = random->seed();
    if (f.parent >= 0) out.structure[static_cast<std::size_t>(f.parent)].children.push_back(index);
    out.structure.push_back(std::move(info));
    out.nodes.push_back(f.node);
    if (const auto* arbitrator = dynamic_cast<const Arbitrator<Env, Cmd>*>(f.node)) {
      const auto& options = arbitrator->options();
      for (std::size_t k = options.size(); k-- > 0;) {
        stack.push_back({options[k].node.get(), index, static_cast<std::int32_t>(k), &options[k]});
      }
    }
  }
  return out;
}

template <typename Env, typename Cmd>
GraphStructure describe(Node<Env, Cmd>& root) {
  return describeWithNodes(root).structure;
}

}  // namespace arbiter::arbitration
