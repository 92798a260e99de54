// `arbiter lint GRAPH.json`: the structural findings of a graph file (docs/verification.md).

#if defined(ARBITER_HAVE_VERIFICATION)

#include <iostream>
#include <string>

#include "arbiter/tools/subcommand.hpp"
#include "arbiter/verification/format.hpp"
#include "arbiter/verification/lint.hpp"
#include "arbiter/verification/report.hpp"

namespace {

namespace ver = arbiter::verification;
namespace tools = arbiter::tools;

int runLint(tools::Args args) {
  std::string path;
  bool json = false;
  for (const auto a : args) {
    if (a == "--help" || a == "-h") {
      std::cout << "usage: arbiter lint GRAPH.json [--json]\n\n"
                   "Structural findings, each with a stable id (L001-L007, docs/verification.md).\n"
                   "exit: 0 no error (warnings allowed), 1 an error finding, 2 bad input\n";
      return tools::kExitOk;
    }
    if (a == "--json") {
      json = true;
    } else if (!a.empty() && a[0] == '-') {
      std::cerr << "arbiter lint: unknown option '" << a << "'\n";
      return tools::kExitBadInput;
    } else {
      path = std::string(a);
    }
  }
  if (path.empty()) {
    std::cerr << "usage: arbiter lint GRAPH.json [--json]\n";
    return tools::kExitBadInput;
  }
  arbiter::arbitration::GraphStructure structure;
  try {
    structure = ver::readGraphFile(path);
  } catch (const ver::FormatError& e) {
    std::cerr << "arbiter lint: " << e.what() << '\n';
    return tools::kExitBadInput;
  }
  const auto findings = ver::lint(structure);
  if (json) {
    std::cout << ver::lintJson(structure, findings);
  } else {
    for (const auto& f : findings) {
      std::cout << path << ": " << f.id << ' ' << ver::toString(f.severity) << ": " << f.message << '\n';
    }
    if (findings.empty()) std::cout << path << ": no findings\n";
  }
  return ver::hasErrors(findings) ? tools::kExitCheckFailed : tools::kExitOk;
}

}  // namespace

ARBITER_SUBCOMMAND(lint, "structural findings of a graph file", runLint);

#endif
