#pragma once
// The common base of everything that can be an option of an arbitrator: behaviors (leaves) and
// arbitrators. A node has a name, a kind, declared contracts and lifecycle notifications.

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>

#include "arbiter/arbitration/contracts.hpp"
#include "arbiter/arbitration/time.hpp"

namespace arbiter::arbitration {

/// The closed set of node kinds. It is closed on purpose: the verification back-ends encode each
/// scheme, so a user-defined scheme would have no formal meaning.
enum class NodeKind : std::uint8_t { Behavior, Priority, Sequence, Random, Cost };

constexpr std::string_view toString(NodeKind kind) noexcept {
  switch (kind) {
    case NodeKind::Behavior: return "behavior";
    case NodeKind::Priority: return "priority";
    case NodeKind::Sequence: return "sequence";
    case NodeKind::Random: return "random";
    case NodeKind::Cost: return "cost";
  }
  return "?";
}

template <typename Env, typename Cmd>
class Node {
 public:
  using Ptr = std::shared_ptr<Node>;

  virtual ~Node() = default;
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  [[nodiscard]] const std::string& name() const noexcept { return name_; }
  [[nodiscard]] NodeKind kind() const noexcept { return kind_; }
  [[nodiscard]] bool isBehavior() const noexcept { return kind_ == NodeKind::Behavior; }
  /// What the checks may assume about this node (docs/semantics.md, C1-C4).
  [[nodiscard]] const Contracts& contracts() const noexcept { return contracts_; }

  /// Called exactly once when the node comes into control (after the tick's selection, before
  /// its command is handed out), and loseControl exactly once when it leaves control (L1-L4).
  virtual void gainControl(const Env& /*env*/, Time /*now*/) {}
  virtual void loseControl(const Env& /*env*/, Time /*now*/) {}

 protected:
  Node(std::string name, NodeKind kind, Contracts contracts)
      : name_(std::move(name)), kind_(kind), contracts_(contracts) {
    if (name_.empty()) throw std::invalid_argument("arbiter: a node needs a non-empty name");
  }

 private:
  std::string name_;
  NodeKind kind_;
  Contracts contracts_;
};

}  // namespace arbiter::arbitration
