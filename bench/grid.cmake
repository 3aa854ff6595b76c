# Textured grid insertion: OctoMap at its best settings vs texgrid's OpenVDB and OctoMap backends,
# in one process (grid_insert_bench) and as whole processes (grid_insert_bench_process).
texgrid_bench(grid_insert_bench grid_insert_bench.cpp LIBS texgrid::grid texgrid::register texgrid::formats_image texgrid::sim TBB::tbb ${OCTOMAP_LIBRARIES})
target_include_directories(grid_insert_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
texgrid_bench(grid_insert_bench_process grid_insert_bench_process.cpp LIBS texgrid::formats texgrid::formats_image texgrid::register texgrid::sim fmt::fmt ${OCTOMAP_LIBRARIES})
target_include_directories(grid_insert_bench_process SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(grid_insert_bench_process PRIVATE TEXGRID_CLI="$<TARGET_FILE:texgrid>")
add_dependencies(grid_insert_bench_process texgrid)
