#pragma once
// Registry of the `arbiter` command line's subcommands. A subcommand is one source file in
// tools/src that defines a function and registers it at namespace scope:
//
//   namespace { int runMap(arbiter::tools::Args args) { ... } }
//   ARBITER_SUBCOMMAND(map, "inspect, route and draw lanelet maps", runMap);
//
// Exit codes are shared by every subcommand (documented in README.md):
//   0 success / all checks hold, 1 a check failed (property, invariant, verification),
//   2 bad input or usage (the message names the file, the element and what is wrong),
//   3 internal error (a bug in arbiter: please report it).

#include <functional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace arbiter::tools {

inline constexpr int kExitOk = 0;
inline constexpr int kExitCheckFailed = 1;
inline constexpr int kExitBadInput = 2;
inline constexpr int kExitInternalError = 3;

/// Arguments after the subcommand name (argv[2..]).
using Args = std::span<const std::string_view>;
using SubcommandFn = std::function<int(Args)>;

struct Subcommand {
  std::string name;
  std::string summary;
  SubcommandFn run;
};

/// All registered subcommands, in registration order.
std::vector<Subcommand>& subcommands();

struct SubcommandRegistrar {
  SubcommandRegistrar(std::string name, std::string summary, SubcommandFn run) {
    subcommands().push_back({std::move(name), std::move(summary), std::move(run)});
  }
};

}  // namespace arbiter::tools

#define ARBITER_SUBCOMMAND(name, summary, fn) \
  static const ::arbiter::tools::SubcommandRegistrar arbiterSubcommand_##name{#name, summary, fn}
