// The verification subcommands end to end: verify, replay, export, lint (exit codes, files).

#include <gtest/gtest.h>

#include <array>
#include <cstdlib>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sys/wait.h>
#include <unistd.h>

#include "arbiter/verification/format.hpp"

namespace {

namespace ver = arbiter::verification;
const std::filesystem::path kGraphs = std::filesystem::path(ARBITER_SOURCE_DIR) / "examples" / "graphs";

struct Result {
  int exit = -1;
  std::string out;
};

Result cli(const std::string& args) {
  const std::string command = std::string(ARBITER_VERIFICATION_CLI) + " " + args + " 2>&1";
  std::array<char, 4096> buffer{};
  Result r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  while (fgets(buffer.data(), static_cast<int>(buffer.size()), pipe)) r.out += buffer.data();
  const int status = pclose(pipe);
  r.exit = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

std::filesystem::path scratch() {
  const auto dir = std::filesystem::temp_directory_path() / ("arbiter-cli-test-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

TEST(Cli, VerifyProvesThePaperGraph) {
  const auto r = cli("verify " + (kGraphs / "paper-automated-driving.json").string());
  EXPECT_EQ(r.exit, 0) << r.out;
  EXPECT_NE(r.out.find("I1-I5 hold (I6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("I5         holds       smt"), std::string::npos) << r.out;
}

TEST(Cli, VerifyRejectsABrokenGraphAndReplayShowsIt) {
  const auto dir = scratch();
  const auto r = cli("verify " + (kGraphs / "broken-safestop-untrusted.json").string() + " --out " + dir.string());
  EXPECT_EQ(r.exit, 1) << r.out;
  const auto file = dir / "broken-safestop-untrusted.I1.replay.json";
  ASSERT_TRUE(std::filesystem::exists(file)) << r.out;
  EXPECT_NE(r.out.find("the kernel shows it"), std::string::npos) << r.out;
  const auto replay = cli("replay " + file.string() + " --trace-out " + (dir / "t.jsonl").string());
  EXPECT_EQ(replay.exit, 1) << replay.out;
  EXPECT_NE(replay.out.find("VIOLATION I1"), std::string::npos) << replay.out;
  EXPECT_NE(replay.out.find("the kernel shows the violation of I1"), std::string::npos) << replay.out;
  const auto back = cli("replay --trace " + (dir / "t.jsonl").string() + " --graph " +
                        (kGraphs / "broken-safestop-untrusted.json").string());
  EXPECT_EQ(back.exit, 0) << back.out;
  EXPECT_NE(back.out.find("SafeStop"), std::string::npos) << back.out;
}

TEST(Cli, VerifyJson) {
  const auto r = cli("verify --json " + (kGraphs / "paper-experiment.json").string());
  EXPECT_EQ(r.exit, 0) << r.out;
  EXPECT_NE(r.out.find("\"allHold\": true"), std::string::npos) << r.out;
  // A violation says where: the arbitrators it concerns, by name.
  const auto broken = cli("verify --json --out " + scratch().string() + " " + (kGraphs / "broken-safestop-nested.json").string());
  EXPECT_EQ(broken.exit, 1) << broken.out;
  EXPECT_NE(broken.out.find("\"where\": [\n        \"AutomatedDriving\"\n      ]"), std::string::npos) << broken.out;
}

TEST(Cli, BadInputIsExitTwoWithThePath) {
  const auto file = scratch() / "bad.json";
  std::ofstream(file) << R"({"format": "arbiter-graph", "version": 1, "root": {"name": "A", "kind": "prio", "options": []}})";
  for (const char* command : {"verify ", "lint ", "export --format dot "}) {
    const auto r = cli(command + file.string());
    EXPECT_EQ(r.exit, 2) << r.out;
    EXPECT_NE(r.out.find("root.kind: unknown value \"prio\""), std::string::npos) << r.out;
  }
  EXPECT_EQ(cli("verify").exit, 2);
  EXPECT_EQ(cli("export --format nope " + file.string()).exit, 2);
}

TEST(Cli, LintExitCodes) {
  EXPECT_EQ(cli("lint " + (kGraphs / "paper-experiment.json").string()).exit, 0);
  const auto r = cli("lint " + (kGraphs / "broken-shadowed-fallback.json").string());
  EXPECT_EQ(r.exit, 1);
  EXPECT_NE(r.out.find("L002"), std::string::npos) << r.out;
}

TEST(Cli, ExportFormats) {
  const auto graph = (kGraphs / "paper-experiment.json").string();
  const auto json = cli("export --format json " + graph);
  EXPECT_EQ(json.exit, 0);
  EXPECT_EQ(json.out, ver::readText(graph));
  const auto example = cli("export --format json --example experiment");
  EXPECT_EQ(example.out, ver::readText(graph));
  const auto dot = cli("export --format dot " + graph);
  EXPECT_NE(dot.out.find("digraph"), std::string::npos);
  EXPECT_NE(dot.out.find("style=dashed"), std::string::npos);
  const auto smt = cli("export --format smtlib " + graph);
  EXPECT_NE(smt.out.find("(check-sat)"), std::string::npos);
}

bool haveSpin() { return std::system("command -v spin > /dev/null 2>&1 && command -v cc > /dev/null 2>&1") == 0; }

// Bug: `--engine spin` said "all invariants hold" (exit 0) without checking I2's "not shadowed".
TEST(Cli, SpinAloneNeverSaysAllHold) {
  if (!haveSpin()) GTEST_SKIP() << "spin or a C compiler is not installed";
  const auto r = cli("verify --engine spin --out " + scratch().string() + " " + (kGraphs / "paper-experiment.json").string());
  EXPECT_EQ(r.exit, 1) << r.out;
  EXPECT_EQ(r.out.find("I1-I5 hold (I6"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("not checked: I2 (not shadowed)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("NOT ESTABLISHED"), std::string::npos) << r.out;
  const auto all = cli("verify --engine all --out " + scratch().string() + " " + (kGraphs / "paper-experiment.json").string());
  EXPECT_EQ(all.exit, 0) << all.out;  // the SMT engine decides what SPIN does not
  EXPECT_NE(all.out.find("I1-I5 hold (I6"), std::string::npos) << all.out;
}

// Bug: more than 250 nodes (even with two behaviors) made `--engine spin` exit 3.
TEST(Cli, SpinOnLargeOrDeepGraphs) {
  const auto file = scratch() / "deep.json";
  std::string text = R"({"name": "Leaf", "kind": "behavior", "contracts": ["alwaysInvocable", "trusted", "noThrow"]})";
  for (int k = 0; k < 260; ++k) {
    text = R"({"name": "L)" + std::to_string(k) + R"(", "kind": "priority", "options": [)" + text + "]}";
  }
  std::ofstream(file) << R"({"format": "arbiter-graph", "version": 1, "root": {"name": "Root", "kind": "priority", "options": [)"
                      << text << R"(, {"name": "SafeStop", "kind": "behavior", "contracts": ["alwaysInvocable", "trusted", "noThrow"]}]}})";
  const auto forced = cli("verify --engine spin --monolithic " + file.string());
  EXPECT_EQ(forced.exit, 2) << forced.out;
  EXPECT_NE(forced.out.find("--compositional"), std::string::npos) << forced.out;
  EXPECT_NE(forced.out.find("--engine smt"), std::string::npos) << forced.out;
  if (!haveSpin()) GTEST_SKIP() << "spin or a C compiler is not installed";
  const auto r = cli("verify --engine spin --out " + scratch().string() + " " + file.string());
  EXPECT_NE(r.exit, 3) << r.out;
  EXPECT_NE(r.out.find("compositional (one model per arbitrator)"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(same as L"), std::string::npos) << r.out;  // the levels' identical models run once
}

}  // namespace

namespace {

// Bug: `replay --trace` on an empty file or a directory exited 0 and printed nothing.
TEST(Cli, ReplayOfAnEmptyTraceOrADirectoryIsBadInput) {
  const auto graph = (kGraphs / "paper-experiment.json").string();
  const auto empty = scratch() / "empty.jsonl";
  std::ofstream(empty).flush();
  const auto a = cli("replay --trace " + empty.string() + " --graph " + graph);
  EXPECT_EQ(a.exit, 2) << a.out;
  EXPECT_NE(a.out.find("no ticks"), std::string::npos) << a.out;
  const auto b = cli("replay --trace " + scratch().string() + " --graph " + graph);
  EXPECT_EQ(b.exit, 2) << b.out;
  EXPECT_NE(b.out.find("is a directory"), std::string::npos) << b.out;
  for (const char* command : {"verify ", "lint ", "export --format dot ", "replay "}) {
    const auto r = cli(command + scratch().string());
    EXPECT_EQ(r.exit, 2) << command << r.out;
    EXPECT_NE(r.out.find("is a directory"), std::string::npos) << command << r.out;
  }
}

TEST(Cli, Version) {
  const auto r = cli("--version");
  EXPECT_EQ(r.exit, 0) << r.out;
  EXPECT_EQ(r.out.rfind("arbiter ", 0), 0u) << r.out;
}

}  // namespace
