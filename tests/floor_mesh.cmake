# Floor maps and voxel meshes (issue 6).
texgrid_test(floor_map_test floor_map_test.cpp
  LIBS texgrid::floor texgrid::grid texgrid::formats yaml-cpp opencv_core opencv_imgcodecs)
texgrid_test(voxel_mesh_test voxel_mesh_test.cpp
  LIBS texgrid::mesh texgrid::grid texgrid::formats assimp::assimp)
