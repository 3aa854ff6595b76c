# texgrid::mesh: blocky (greedy) and smooth (OpenVDB) meshes of the occupied voxels, written with assimp.
add_library(texgrid_mesh
  colored_mesh.cpp
  block_mesher.cpp
  smooth_mesher.cpp
  mesh_io.cpp
  mesh_grid.cpp
)
add_library(texgrid::mesh ALIAS texgrid_mesh)
target_include_directories(texgrid_mesh PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_mesh
  PUBLIC texgrid::grid texgrid::formats Eigen3::Eigen
  PRIVATE OpenVDB::openvdb assimp::assimp TBB::tbb fmt::fmt spdlog::spdlog)
texgrid_warnings(texgrid_mesh)
