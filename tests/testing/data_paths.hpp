#pragma once
// Where tests and benchmarks find data: the real sensor data beside the project (../shared/data,
// or the TEXGRID_SHARED_DATA the build is given), which may be absent, and the project's own
// sample_data/ and tests/data/.
#include <filesystem>

namespace texgrid::testing {

/// TEXGRID_SHARED_DATA / relative (real sensor data recorded by others; may not exist).
std::filesystem::path shared_data(const std::filesystem::path& relative = {});
/// TEXGRID_SHARED_DATA / "real" / relative.
std::filesystem::path real_data(const std::filesystem::path& relative = {});
/// The tests' own fixture files: tests/data / relative.
std::filesystem::path test_data(const std::filesystem::path& relative = {});
/// The project's sample_data / relative.
std::filesystem::path sample_data(const std::filesystem::path& relative = {});

}  // namespace texgrid::testing

/// In a GoogleTest body: skip the test, saying what is missing, when `path` does not exist.
#define TEXGRID_SKIP_UNLESS_EXISTS(path)                                              \
  do {                                                                                \
    if (!std::filesystem::exists(path)) GTEST_SKIP() << (path) << " is absent";       \
  } while (false)
