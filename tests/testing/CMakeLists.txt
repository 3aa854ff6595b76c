# texgrid_testing: what tests and benchmarks share -- temp folders, data paths, running the built
# texgrid binary, and the synthetic scenes and fixtures (header-only, beside this file). Consumers
# include them as "testing/NAME.hpp" and link the libraries the fixtures they use call into.
add_library(texgrid_testing STATIC data_paths.cpp texgrid_cli.cpp)
add_library(texgrid::testing ALIAS texgrid_testing)
target_include_directories(texgrid_testing PUBLIC "${PROJECT_SOURCE_DIR}/tests")
target_compile_definitions(texgrid_testing PRIVATE
  TEXGRID_SHARED_DATA="${TEXGRID_SHARED_DATA}"
  TEXGRID_TEST_DATA_DIR="${PROJECT_SOURCE_DIR}/tests/data"
  TEXGRID_SAMPLE_DATA="${PROJECT_SOURCE_DIR}/sample_data"
  TEXGRID_BINARY="$<TARGET_FILE:texgrid>")
texgrid_warnings(texgrid_testing)
