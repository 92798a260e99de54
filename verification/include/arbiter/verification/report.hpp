#pragma once
// Machine-readable reports of `arbiter lint` and `arbiter verify` (--json), and the DOT view of
// a graph (`arbiter export --format dot`).

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/smt.hpp"

namespace arbiter::verification {

/// JSON object {"findings": [...]}.
std::string lintJson(const arb::GraphStructure& structure, const std::vector<Finding>& findings);

/// JSON object with the graph's name, the lint findings and one entry per check; `files[i]` is
/// the counterexample file of results[i] ("" for none).
std::string verifyJson(const arb::GraphStructure& structure, const std::vector<Finding>& findings,
                       const VerifyReport& report, const std::vector<std::string>& files);

/// Marks on nodes of the DOT view: node index -> a line of text (e.g. "I2 violated"); marked
/// nodes are drawn with a red border and the text under their label.
using NodeMarks = std::map<std::int32_t, std::string>;

/// Graphviz DOT: arbitrators as boxes labelled with their scheme (and hysteresis, dwell, seed),
/// behaviors as ellipses with their contracts; edges numbered in option order, dashed when the
/// option is interruptable, labelled with the weight under a random arbitrator.
std::string toDot(const arb::GraphStructure& structure, const NodeMarks& marks = {});

/// The DOT view rendered to SVG by Graphviz's `dot` (Debian package graphviz); std::nullopt if
/// `dot` is missing or fails.
std::optional<std::string> toSvg(const arb::GraphStructure& structure, const NodeMarks& marks = {});

}  // namespace arbiter::verification
