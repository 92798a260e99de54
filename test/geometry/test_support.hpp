#pragma once
// Paths of the test data: the handmade corpus in test/geometry/data and the real data sets in
// ../shared/data (tests that need the latter skip when it is absent).

#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace arbiter::geometry::test {

inline std::filesystem::path corpus(const std::string& name) {
  return std::filesystem::path(ARBITER_SOURCE_DIR) / "test/geometry/data" / name;
}

/// ../shared/data, or the folder in the environment variable ARBITER_SHARED_DATA (a user's own
/// copy, with more files than the shared one).
inline std::filesystem::path sharedData(const std::string& name) {
  const char* own = std::getenv("ARBITER_SHARED_DATA");
  return std::filesystem::path(own != nullptr && *own != '\0' ? own : ARBITER_SHARED_DATA_DIR) / name;
}

}  // namespace arbiter::geometry::test

/// Skips the test when a real data file is missing (the data folder is not in the repository).
#define ARBITER_REQUIRE_DATA(path)                                                      \
  do {                                                                                  \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << "real data absent: " << (path); \
  } while (false)
