#pragma once
// Human-readable printing of a graph's structure and of a decision trace: a tree with the
// active path marked. Kept apart from the kernel's classes (STYLE.md).

#include <iosfwd>

#include "arbiter/arbitration/trace.hpp"

namespace arbiter::arbitration {

struct PrintOptions {
  /// Also list nodes that were not evaluated in the tick.
  bool showUnevaluated = true;
  /// Use ANSI colours (for terminals).
  bool colour = false;
};

/// The graph as an indented tree: kind, flags, contracts, scheme settings.
void printStructure(std::ostream& out, const GraphStructure& structure);

/// One tick as a tree. Marks: '>' in control after the tick, '+' gained control in this tick,
/// '-' lost control in this tick, ' ' otherwise. Per node: conditions, outcome and reason,
/// cost, exception, contract breaches; per arbitrator: why its option won.
void printTrace(std::ostream& out, const GraphStructure& structure, const DecisionTrace& trace,
                const PrintOptions& options = {});

}  // namespace arbiter::arbitration
