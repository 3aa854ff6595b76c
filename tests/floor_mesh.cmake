# Floor maps and voxel meshes.
texgrid_test(floor_map_test floor_map_test.cpp
  LIBS texgrid::floor texgrid::grid texgrid::formats texgrid::formats_image yaml-cpp opencv_core opencv_imgcodecs)
texgrid_test(floor_refine_test floor_refine_test.cpp
  LIBS texgrid::floor texgrid::grid texgrid::formats)
texgrid_test(voxel_mesh_test voxel_mesh_test.cpp
  LIBS texgrid::mesh texgrid::grid texgrid::formats assimp::assimp)
texgrid_test(floor_mesh_cli_test floor_mesh_cli_test.cpp
  LIBS texgrid::grid texgrid::formats texgrid::formats_image assimp::assimp)
add_dependencies(floor_mesh_cli_test texgrid)
texgrid_test(floor_mesh_lab_test floor_mesh_lab_test.cpp
  LIBS texgrid::sim texgrid::render texgrid::formats texgrid::formats_image Eigen3::Eigen)
add_dependencies(floor_mesh_lab_test texgrid)
# The floor pictures for people (colour scales, legends).
texgrid_test(floor_views_test floor_views_test.cpp LIBS texgrid::floor opencv_core opencv_imgproc)
# The dense top view of the floor pictures (the scan pattern's empty columns filled).
texgrid_test(floor_top_fill_test floor_top_fill_test.cpp LIBS texgrid::floor texgrid::formats)
