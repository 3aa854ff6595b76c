# Textured occupancy grid: ray insertion, faces, both backends, MAPDIR files.
texgrid_test(grid_test grid_test.cpp LIBS texgrid::grid TBB::tbb)
texgrid_test(grid_backends_test grid_backends_test.cpp LIBS texgrid::grid TBB::tbb)
texgrid_test(grid_build_cli_test grid_build_cli_test.cpp LIBS texgrid::grid yaml-cpp)
add_dependencies(grid_build_cli_test texgrid)
# Real SUN3D RGB-D frames through the RGB-D ingest (skips without ../shared/data).
texgrid_test(grid_real_test grid_real_test.cpp LIBS texgrid::grid texgrid::register texgrid::formats_image)
# The simulated lab (small preset, true poses) against the world's true surfaces at 5 cm.
texgrid_test(grid_lab_test grid_lab_test.cpp LIBS texgrid::grid texgrid::sim)
# Surfaces inside voxels: position moments, plane fits, round trips, older files, bad sections.
texgrid_test(grid_surface_test grid_surface_test.cpp LIBS texgrid::grid TBB::tbb OpenVDB::openvdb)
# Sharded builds: parts merged equal the whole build byte for byte (both backends, tiles), bad parts.
texgrid_test(grid_shard_test grid_shard_test.cpp LIBS texgrid::grid TBB::tbb fmt::fmt)
add_dependencies(grid_shard_test texgrid)
