# texgrid::grid: the textured occupancy grid (interface, FrozenGrid, MAPDIR I/O) with its two
# backends compiled in. OctoMap and OpenVDB stay PRIVATE: no user of texgrid::grid sees them.
add_library(texgrid_grid
  frozen_grid.cpp
  grid_part.cpp
  grid_part_file.cpp
  scan_update.cpp
  textured_grid.cpp
  voxel_surface.cpp
  map_dir.cpp
  octomap/textured_octree.cpp
  octomap/octomap_grid.cpp
  octomap/ot_file_check.cpp
  octomap/ot_surface_section.cpp
  openvdb/openvdb_grid.cpp
  openvdb/vdb_file_check.cpp
)
add_library(texgrid::grid ALIAS texgrid_grid)
target_include_directories(texgrid_grid PUBLIC ${PROJECT_SOURCE_DIR})
target_include_directories(texgrid_grid SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(texgrid_grid
  PUBLIC texgrid::formats Eigen3::Eigen
  PRIVATE ${OCTOMAP_LIBRARIES} OpenVDB::openvdb TBB::tbb yaml-cpp fmt::fmt spdlog::spdlog)
texgrid_warnings(texgrid_grid)
