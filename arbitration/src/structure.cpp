#include <cmath>
#include <stdexcept>
#include <string>

#include "arbiter/arbitration/abstract.hpp"

namespace arbiter::arbitration {

namespace {

[[noreturn]] void invalid(const GraphStructure& s, std::size_t i, const std::string& what) {
  const std::string name = i < s.size() ? s[i].name : std::string("?");
  throw std::invalid_argument("graph structure: node " + std::to_string(i) + " '" + name + "': " + what);
}

}  // namespace

void validateStructure(const GraphStructure& s) {
  if (s.empty()) throw std::invalid_argument("graph structure: no nodes");
  // Pre-order: walking from the root through the children lists must visit 0, 1, 2, ... in turn.
  std::size_t next = 0;
  std::vector<std::int32_t> stack{0};
  while (!stack.empty()) {
    const auto i = static_cast<std::size_t>(stack.back());
    stack.pop_back();
    if (i != next) invalid(s, i, "nodes are not in pre-order (expected node " + std::to_string(next) + " here)");
    ++next;
    const auto& n = s[i];
    if (n.name.empty()) invalid(s, i, "empty name");
    if (n.kind == NodeKind::Behavior && !n.children.empty()) invalid(s, i, "a behavior cannot have options");
    if (n.kind == NodeKind::Cost && !(std::isfinite(n.hysteresis) && n.hysteresis >= 0.0)) {
      invalid(s, i, "hysteresis must be finite and >= 0");
    }
    if (n.kind == NodeKind::Cost && !(std::isfinite(n.minDwell) && n.minDwell >= 0.0)) {
      invalid(s, i, "minDwell must be finite and >= 0");
    }
    if (n.kind != NodeKind::Cost && n.finiteCost) invalid(s, i, "finiteCost is a contract of cost arbitrators only (C5)");
    for (std::size_t k = 0; k < n.children.size(); ++k) {
      const auto c = n.children[k];
      if (c <= static_cast<std::int32_t>(i) || static_cast<std::size_t>(c) >= s.size()) {
        invalid(s, i, "option " + std::to_string(k) + " refers to node " + std::to_string(c) + ", which is out of range");
      }
      const auto& child = s[static_cast<std::size_t>(c)];
      if (child.parent != static_cast<std::int32_t>(i) || child.indexInParent != static_cast<std::int32_t>(k)) {
        invalid(s, static_cast<std::size_t>(c), "parent link does not match its place as option " + std::to_string(k) +
                                                    " of '" + n.name + "'");
      }
      if (child.depth != n.depth + 1) invalid(s, static_cast<std::size_t>(c), "depth does not match its parent's");
      if (n.kind == NodeKind::Sequence && child.flags.interruptable()) {
        invalid(s, static_cast<std::size_t>(c), "a sequence step cannot be interruptable (Q1)");
      }
      if (n.kind == NodeKind::Random && !(std::isfinite(child.weight) && child.weight > 0.0)) {
        invalid(s, static_cast<std::size_t>(c), "weight must be finite and > 0 (R2)");
      }
    }
    for (auto it = n.children.rbegin(); it != n.children.rend(); ++it) stack.push_back(*it);
  }
  if (next != s.size()) invalid(s, next, "not reachable from the root");
  if (s[0].parent != -1) invalid(s, 0, "the root cannot have a parent");
}

}  // namespace arbiter::arbitration
