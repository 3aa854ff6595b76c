#include "testing/data_paths.hpp"

namespace texgrid::testing {

std::filesystem::path shared_data(const std::filesystem::path& relative) {
  return std::filesystem::path(TEXGRID_SHARED_DATA) / relative;
}

std::filesystem::path real_data(const std::filesystem::path& relative) { return shared_data("real") / relative; }

std::filesystem::path test_data(const std::filesystem::path& relative) {
  return std::filesystem::path(TEXGRID_TEST_DATA_DIR) / relative;
}

std::filesystem::path sample_data(const std::filesystem::path& relative) {
  return std::filesystem::path(TEXGRID_SAMPLE_DATA) / relative;
}

}  // namespace texgrid::testing
