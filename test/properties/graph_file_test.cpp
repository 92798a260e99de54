// `arbiter properties --graph FILE`: the runner with the verification module's graph file
// reader (docs/graph-format.md), as tools/src/properties_command.cpp wires it.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include "arbiter/properties/runner.hpp"
#include "arbiter/verification/format.hpp"

namespace props = arbiter::properties;
namespace ver = arbiter::verification;

namespace {

std::filesystem::path writeFile(const std::string& name, const std::string& text) {
  const auto path = std::filesystem::temp_directory_path() / name;
  std::ofstream(path) << text;
  return path;
}

int run(const std::filesystem::path& file, std::string& out, std::string& err) {
  const std::string path = file.string();
  const std::vector<std::string_view> args{"--graph", path, "--runs", "30", "--seed", "5"};
  std::ostringstream o, e;
  const int code = props::runPropertiesCommand(
      args, [](const std::string& p) { return ver::readGraphFile(p); }, o, e);
  out = o.str();
  err = e.str();
  return code;
}

}  // namespace

TEST(PropertiesGraphFile, ChecksAGraphFile) {
  const auto file = writeFile("arbiter-properties-experiment.json", ver::writeGraph(*props::builtInGraph("automated-driving")));
  std::string out, err;
  EXPECT_EQ(run(file, out, err), 0) << out << err;
  EXPECT_NE(out.find("graph file '" + file.string() + "' (27 nodes, well-formed)"), std::string::npos) << out;
  EXPECT_NE(out.find("19 hold, 0 failed"), std::string::npos) << out;
  std::filesystem::remove(file);
}

TEST(PropertiesGraphFile, AMalformedFileIsBadInput) {
  const auto file = writeFile("arbiter-properties-broken.json", "{\"format\": \"arbiter-graph\", \"root\": 3}\n");
  std::string out, err;
  EXPECT_EQ(run(file, out, err), 2);
  EXPECT_NE(err.find("arbiter-properties-broken.json"), std::string::npos) << err;
  std::filesystem::remove(file);
  EXPECT_EQ(run("/nonexistent/graph.json", out, err), 2);
}
