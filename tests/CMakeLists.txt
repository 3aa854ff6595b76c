include(GoogleTest)
find_package(GTest REQUIRED)

# Fixture folders reach the tests as compile definitions, never through the working directory.
set(TEXGRID_TEST_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# texgrid_test(NAME src... LIBS lib...): one GoogleTest executable, discovered by ctest.
function(texgrid_test name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} texgrid::testing GTest::gtest GTest::gtest_main GTest::gmock)
  target_compile_definitions(${name} PRIVATE
    TEXGRID_TEST_DATA_DIR="${TEXGRID_TEST_DATA_DIR}"
    TEXGRID_SAMPLE_DATA="${PROJECT_SOURCE_DIR}/sample_data"
    TEXGRID_BINARY="$<TARGET_FILE:texgrid>")
  texgrid_warnings(${name})
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 NO_PRETTY_VALUES PROPERTIES TIMEOUT 600)
endfunction()

# One file per area, so that parallel work on areas never edits the same list.
include(formats.cmake OPTIONAL)
include(poses.cmake OPTIONAL)
include(cli.cmake OPTIONAL)
include(render.cmake OPTIONAL)
include(sim.cmake OPTIONAL)
include(grid.cmake OPTIONAL)
include(register.cmake OPTIONAL)
include(register_robust.cmake OPTIONAL)
include(floor_mesh.cmake OPTIONAL)
include(storeys.cmake OPTIONAL)
include(localize.cmake OPTIONAL)
include(camera.cmake OPTIONAL)
include(floorline.cmake OPTIONAL)
include(runner.cmake OPTIONAL)
include(atomic.cmake OPTIONAL)
include(report.cmake OPTIONAL)
include(rosbag.cmake OPTIONAL)
