#pragma once
// Helpers shared by the test areas.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace oqbench::test {

// The folder of real third-party scenes: $OQBENCH_SCENES, else ../shared/scenes beside the checkout.
inline std::filesystem::path shared_scenes_dir() {
  if (const char* env = std::getenv("OQBENCH_SCENES"); env && *env) return env;
  return OQ_SHARED_SCENES_DIR;
}

inline std::filesystem::path source_dir() { return OQ_SOURCE_DIR; }
inline std::filesystem::path test_data_dir() { return OQ_TEST_DATA_DIR; }

}  // namespace oqbench::test

// Skips the test when a real scene file is not there (tests must pass without ../shared).
#define OQ_REQUIRE_FILE(p)                                                 \
  do {                                                                     \
    if (!std::filesystem::exists(p)) GTEST_SKIP() << "not found: " << (p); \
  } while (0)
