# texgrid::render: Embree scenes built from triangle meshes; camera and laser ray casting; shading.
add_library(texgrid_render
  camera.cpp
  material.cpp
  shading.cpp
  triangle_mesh.cpp
  triangle_scene.cpp
  voxel_quads.cpp
  voxel_scene.cpp
  voxel_render.cpp
)
add_library(texgrid::render ALIAS texgrid_render)
target_include_directories(texgrid_render PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_render
  PUBLIC texgrid::formats Eigen3::Eigen opencv_core
  PRIVATE embree TBB::tbb fmt::fmt)
texgrid_warnings(texgrid_render)
