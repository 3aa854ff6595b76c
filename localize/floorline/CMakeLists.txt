# texgrid::floorline: the floor-boundary monocular pseudo-laser (image -> range-bearing scan).
add_library(texgrid_floorline
  floor_projection.cpp
  floorline.cpp
  floorline_debug.cpp
)
add_library(texgrid::floorline ALIAS texgrid_floorline)
target_include_directories(texgrid_floorline PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_floorline
  PUBLIC texgrid::formats Eigen3::Eigen opencv_core opencv_imgproc)
texgrid_warnings(texgrid_floorline)
