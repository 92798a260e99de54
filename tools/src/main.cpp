// Entry point of the `arbiter` command line: dispatches to the registered subcommands.

#include <algorithm>
#include <exception>
#include <iostream>
#include <vector>

#include "arbiter/tools/subcommand.hpp"

#ifndef ARBITER_VERSION
#define ARBITER_VERSION "(version unknown)"
#endif

namespace arbiter::tools {

std::vector<Subcommand>& subcommands() {
  static std::vector<Subcommand> registry;
  return registry;
}

}  // namespace arbiter::tools

namespace {

void printUsage(std::ostream& out) {
  auto commands = arbiter::tools::subcommands();
  std::sort(commands.begin(), commands.end(),
            [](const auto& a, const auto& b) { return a.name < b.name; });
  out << "usage: arbiter <command> [options]\n\ncommands:\n";
  for (const auto& command : commands) {
    out << "  " << command.name << std::string(command.name.size() < 12 ? 12 - command.name.size() : 1, ' ')
        << command.summary << '\n';
  }
  out << "\n'arbiter <command> --help' describes a command; 'arbiter --version' prints the version.\n"
         "exit codes: 0 ok, 1 a check failed, 2 bad input or usage, 3 internal error\n";
}

}  // namespace

int main(int argc, char** argv) {
  using namespace arbiter::tools;
  if (argc < 2) {
    printUsage(std::cerr);
    return kExitBadInput;
  }
  const std::string_view name = argv[1];
  if (name == "--help" || name == "-h" || name == "help") {
    printUsage(std::cout);
    return kExitOk;
  }
  if (name == "--version" || name == "version") {
    std::cout << "arbiter " << ARBITER_VERSION << '\n';
    return kExitOk;
  }
  const auto& commands = subcommands();
  const auto it = std::find_if(commands.begin(), commands.end(),
                               [&](const Subcommand& c) { return c.name == name; });
  if (it == commands.end()) {
    std::cerr << "arbiter: unknown command '" << name << "'\n\n";
    printUsage(std::cerr);
    return kExitBadInput;
  }
  const std::vector<std::string_view> args(argv + 2, argv + argc);
  try {
    return it->run(args);
  } catch (const std::exception& e) {
    std::cerr << "arbiter " << name << ": internal error: " << e.what() << '\n';
    return kExitInternalError;
  }
}
