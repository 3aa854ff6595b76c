# Textured grid insertion: plain OctoMap ColorOcTree vs texgrid's OctoMap and OpenVDB backends.
texgrid_bench(grid_insert_bench grid_insert_bench.cpp LIBS texgrid::grid ${OCTOMAP_LIBRARIES})
target_include_directories(grid_insert_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
