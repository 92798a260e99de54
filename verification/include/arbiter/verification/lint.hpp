#pragma once
// Static lint of a graph structure: structural findings before any solver runs, each with a
// stable id (docs/verification.md lists them).

#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/arbitration/describe.hpp"
#include "arbiter/arbitration/abstract.hpp"
#include "arbiter/arbitration/trace.hpp"

namespace arbiter::verification {

namespace arb = arbiter::arbitration;

enum class Severity : std::uint8_t { Warning, Error };
std::string_view toString(Severity s) noexcept;

struct Finding {
  std::string id;          ///< stable id, e.g. "L001"
  Severity severity = Severity::Error;
  std::int32_t node = -1;  ///< the node concerned (index), -1 for the whole graph
  std::string message;
};

/// Ids: L001 no last resort at the end of the root; L002 the fallback is shadowed: from some
/// state no inputs select it (the exact definition of shadow.hpp, shared with the SMT engine);
/// L003 fallback behind an always-invocable non-interruptable option; L004 option of a priority
/// arbitrator behind one that is sure to decide in every state; L005 one behavior instance in
/// two places (live graphs); L006 duplicate names; L007 empty arbitrator; L008 the fallback is
/// reachable only through a NaN or throwing cost estimate (shadowed if the costs were finite).
/// Linear in the graph.
std::vector<Finding> lint(const arb::GraphStructure& structure);

/// Lints a live graph: L005 when a node instance appears twice, else lint(describe(root)).
template <typename Env, typename Cmd>
std::vector<Finding> lintGraph(arb::Node<Env, Cmd>& root) {
  try {
    return lint(arb::describe(root));
  } catch (const std::invalid_argument& e) {
    return {Finding{"L005", Severity::Error, -1, e.what()}};
  }
}

/// The designated fallback F: the root's last option, or, if that is an arbitrator, the
/// behavior reached by following last options down from it. -1 if the root has no options.
std::int32_t fallbackOf(const arb::GraphStructure& structure);

/// The inputs most favourable to the fallback (I2, "not shadowed"), for behavior `leaf`: every
/// other behavior as inactive as its contracts allow (invocable only if alwaysInvocable, not
/// committed, rejected, its command throwing unless noThrow), the fallback as ready as its
/// contracts allow (invocable, committed unless neverCommits, accepted, no fault). Inputs that
/// broke a contract would make the shadow check vacuous. The SMT proof quantifies over the
/// states under these inputs; the run-time check (replay.hpp, checkTick) recognises them.
arb::LeafInputs favourableInput(const arb::GraphStructure& structure, std::size_t leaf, std::int32_t fallback);

/// A last resort per section 7: always invocable, trusted and no-throw.
bool isLastResort(const arb::NodeInfo& node) noexcept;

bool hasErrors(const std::vector<Finding>& findings) noexcept;

}  // namespace arbiter::verification

namespace arbiter::verification {

/// A reproducible random well-formed graph of about `behaviors` behaviors for benchmarks: a
/// priority root over subtrees of all four schemes (depth <= 4, 2-6 options per arbitrator),
/// ending in a last-resort SafeStop.
arb::GraphStructure randomStructure(std::size_t behaviors, std::uint64_t seed);

/// randomStructure with one defect planted: a new first option of the root, a chain priority >
/// random > sequence > priority > random > last resort (7 levels with the root), each level with
/// one more behavior beside it. The last resort makes every level sure to decide from the
/// initial state, so the fallback is shadowed (I2) and lint reports L002.
arb::GraphStructure plantedStructure(std::size_t behaviors, std::uint64_t seed);

/// `structure` with `subtree` (a structure of its own, root first) inserted as option
/// `position` of node `parent`; the result is in pre-order again.
arb::GraphStructure withSubtree(const arb::GraphStructure& structure, std::int32_t parent, std::size_t position,
                                const arb::GraphStructure& subtree);

}  // namespace arbiter::verification
