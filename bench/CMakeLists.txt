find_package(benchmark REQUIRED)

# texgrid_bench(NAME src... LIBS lib...): a benchmark executable (run by hand, never by ctest).
function(texgrid_bench name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} texgrid::testing benchmark::benchmark)
  target_compile_definitions(${name} PRIVATE
    TEXGRID_SAMPLE_DATA="${PROJECT_SOURCE_DIR}/sample_data")
  texgrid_warnings(${name})
endfunction()

include(formats.cmake OPTIONAL)
include(render.cmake OPTIONAL)
include(grid.cmake OPTIONAL)
include(register.cmake OPTIONAL)
include(floor_mesh.cmake OPTIONAL)
include(localize.cmake OPTIONAL)
include(camera.cmake OPTIONAL)
include(floorline.cmake OPTIONAL)
include(startup.cmake OPTIONAL)
