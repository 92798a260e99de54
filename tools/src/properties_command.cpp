// `arbiter properties`: the kernel's property suite for users (docs/properties.md). The logic is
// in the properties module (runner.hpp); this file registers the subcommand and, when the
// verification module is built, reads graph files (docs/graph-format.md) with its reader.

#include <iostream>
#include <string>

#include "arbiter/tools/subcommand.hpp"

#if defined(ARBITER_HAVE_PROPERTIES)
#include "arbiter/properties/runner.hpp"
#if defined(ARBITER_HAVE_VERIFICATION)
#include "arbiter/verification/format.hpp"
#endif

namespace {

int runProperties(arbiter::tools::Args args) {
  arbiter::properties::GraphLoader loader;
#if defined(ARBITER_HAVE_VERIFICATION)
  loader = [](const std::string& path) { return arbiter::verification::readGraphFile(path); };
#endif
  return arbiter::properties::runPropertiesCommand(args, loader, std::cout, std::cerr);
}

}  // namespace

ARBITER_SUBCOMMAND(properties, "check the kernel's properties (RapidCheck) on random or given graphs", runProperties);
#endif
