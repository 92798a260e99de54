// Replays the fuzz corpus through the harnesses in the normal build, on every scripts/test:
// every stored regression (test/fuzz/regressions/<harness>/), the seed files (examples/graphs,
// test/geometry/data and, where present, ../shared/data) and the generated seeds. A harness
// that throws HarnessFailure or an unexpected exception fails the test and names the file.

#include <gtest/gtest.h>

#include <algorithm>
#include <exception>
#include <filesystem>
#include <fstream>
#include <ostream>
#include <sstream>
#include <string>
#include <vector>

#include "harness.hpp"
#include "seeds.hpp"

namespace {

namespace fs = std::filesystem;
using arbiter::fuzz::Harness;

const Harness kHarnesses[] = {
    {"graphJson", arbiter::fuzz::graphJson},           {"replayFile", arbiter::fuzz::replayFile},
    {"traceJsonl", arbiter::fuzz::traceJsonl},         {"osmReader", arbiter::fuzz::osmReader},
    {"lanelet2Loader", arbiter::fuzz::lanelet2Loader}, {"commonroadLoader", arbiter::fuzz::commonroadLoader},
#if defined(ARBITER_FUZZ_HAVE_SIMULATION)
    {"driveTrace", arbiter::fuzz::driveTrace},
#endif
};

std::string readFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

std::vector<fs::path> filesIn(const fs::path& dir, const std::string& extension) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir)) {
    if (!e.is_regular_file() || e.path().filename().string().front() == '.') continue;
    if (extension.empty() || e.path().extension() == extension) out.push_back(e.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// Runs one input; returns "" when the harness kept its promises, else what went wrong.
std::string runOne(const Harness& harness, const std::string& input) {
  try {
    harness.run(input);
    return {};
  } catch (const arbiter::fuzz::HarnessFailure& e) {
    return std::string("harness failure: ") + e.what();
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  }
}

class FuzzCorpus : public ::testing::TestWithParam<Harness> {};

}  // namespace

namespace arbiter::fuzz {
// Test names and messages show the harness's name, not its bytes.
void PrintTo(const Harness& harness, std::ostream* os) { *os << harness.name; }
}  // namespace arbiter::fuzz

namespace {

TEST_P(FuzzCorpus, StoredRegressionsKeepTheReadersPromises) {
  const Harness& h = GetParam();
  const auto files = filesIn(fs::path(ARBITER_SOURCE_DIR) / "test/fuzz/regressions" / h.name, "");
  for (const auto& f : files) EXPECT_EQ(runOne(h, readFile(f)), "") << f;
  RecordProperty("regressions", static_cast<int>(files.size()));
}

TEST_P(FuzzCorpus, SeedCorpusKeepsTheReadersPromises) {
  const Harness& h = GetParam();
  const auto spec = arbiter::fuzz::seedFiles(h.name);
  std::size_t count = 0;
  for (const auto& dir : spec.sourceDirs) {
    for (const auto& f : filesIn(fs::path(ARBITER_SOURCE_DIR) / dir, spec.extension)) {
      EXPECT_EQ(runOne(h, readFile(f)), "") << f;
      ++count;
    }
  }
  for (const auto& dir : spec.sharedDirs) {
    const fs::path shared = fs::path(ARBITER_SHARED_DATA_DIR) / dir;
    if (!fs::is_directory(shared)) {
      std::cout << "[ note ] " << shared << " is absent: its files are not replayed\n";
      continue;
    }
    for (const auto& f : filesIn(shared, spec.extension)) {
      EXPECT_EQ(runOne(h, readFile(f)), "") << f;
      ++count;
    }
  }
  for (const auto& seed : arbiter::fuzz::generatedSeeds(h.name)) {
    EXPECT_EQ(runOne(h, seed.text), "") << seed.name;
    ++count;
  }
  // Every harness has seeds; an empty corpus would mean a moved folder, not a pass.
  EXPECT_GT(count, 0u);
}

INSTANTIATE_TEST_SUITE_P(Readers, FuzzCorpus, ::testing::ValuesIn(kHarnesses),
                         [](const auto& param) { return std::string(param.param.name); });

}  // namespace
