// libFuzzer entry of one harness (ARBITER_FUZZ_HARNESS names the function of harness.hpp).
// Built by scripts/fuzz with clang -fsanitize=fuzzer,address,undefined. A HarnessFailure or an
// exception of an unexpected type is a finding: it is printed and the process aborts, so that
// libFuzzer stores the input as a crash.
//
// With ARBITER_FUZZ_SEEDS_OUT=DIR in the environment the executable writes its seed corpus
// (seeds.hpp: the seed files and the generated seeds) into DIR and exits instead of fuzzing.

#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string_view>

#include "harness.hpp"
#include "seeds.hpp"

#define ARBITER_FUZZ_STR2(x) #x
#define ARBITER_FUZZ_STR(x) ARBITER_FUZZ_STR2(x)

namespace {

void writeSeeds(const std::filesystem::path& out) {
  namespace fs = std::filesystem;
  const std::string harness = ARBITER_FUZZ_STR(ARBITER_FUZZ_HARNESS);
  fs::create_directories(out);
  const auto spec = arbiter::fuzz::seedFiles(harness);
  std::size_t count = 0;
  auto copyFrom = [&](const fs::path& dir) {
    if (!fs::is_directory(dir)) {
      std::fprintf(stderr, "seeds: %s is absent, skipped\n", dir.c_str());
      return;
    }
    for (const auto& e : fs::directory_iterator(dir)) {
      if (e.is_regular_file() && e.path().extension() == spec.extension) {
        fs::copy_file(e.path(), out / (dir.filename().string() + "-" + e.path().filename().string()),
                      fs::copy_options::overwrite_existing);
        ++count;
      }
    }
  };
  for (const auto& d : spec.sourceDirs) copyFrom(fs::path(ARBITER_SOURCE_DIR) / d);
  for (const auto& d : spec.sharedDirs) copyFrom(fs::path(ARBITER_SHARED_DATA_DIR) / d);
  for (const auto& seed : arbiter::fuzz::generatedSeeds(harness)) {
    std::ofstream(out / ("gen-" + seed.name), std::ios::binary) << seed.text;
    ++count;
  }
  std::fprintf(stderr, "seeds: %zu files for %s in %s\n", count, harness.c_str(), out.c_str());
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* out = std::getenv("ARBITER_FUZZ_SEEDS_OUT")) {
    writeSeeds(out);
    std::exit(0);
  }
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  try {
    arbiter::fuzz::ARBITER_FUZZ_HARNESS(std::string_view(reinterpret_cast<const char*>(data), size));
  } catch (const arbiter::fuzz::HarnessFailure& e) {
    std::fprintf(stderr, "harness failure: %s\n", e.what());
    std::abort();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "unexpected exception: %s\n", e.what());
    std::abort();
  }
  return 0;
}
