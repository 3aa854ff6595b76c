# texgrid::sim: synthetic worlds (YAML) and sensor simulators (terrestrial scanner, robot run).
add_library(texgrid_sim
  mesh_export.cpp
  motion_noise.cpp
  obstacles.cpp
  robot_sim.cpp
  scanner_sim.cpp
  simulate.cpp
  wall_pieces.cpp
  world_mesh.cpp
  world_yaml.cpp
)
add_library(texgrid::sim ALIAS texgrid_sim)
target_include_directories(texgrid_sim PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_sim
  PUBLIC texgrid::render texgrid::formats opencv_core
  PRIVATE opencv_imgcodecs yaml-cpp assimp::assimp TBB::tbb fmt::fmt)
texgrid_warnings(texgrid_sim)
