# texgrid::floorline: the floor-boundary monocular pseudo-laser (image -> range-bearing scan) and
# its particle-filter sensor model (a likelihood field with per-beam sigma).
add_library(texgrid_floorline
  floor_projection.cpp
  floorline.cpp
  floorline_debug.cpp
  floorline_sensor_model.cpp
)
add_library(texgrid::floorline ALIAS texgrid_floorline)
target_include_directories(texgrid_floorline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_floorline
  PUBLIC texgrid::formats texgrid::localize texgrid::laser_model Eigen3::Eigen opencv_core opencv_imgproc
  PRIVATE opencv_imgcodecs spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_floorline)
