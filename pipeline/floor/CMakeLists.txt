# texgrid::floor: 2D maps on the floor plane (map_server occupancy, probability, slice, top views).
add_library(texgrid_floor
  floor_plane.cpp
  floor_map.cpp
  floor_refine.cpp
  floor_io.cpp
  floor_views.cpp
  top_view_fill.cpp
  storeys.cpp
)
add_library(texgrid::floor ALIAS texgrid_floor)
target_include_directories(texgrid_floor PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_floor
  PUBLIC texgrid::grid texgrid::formats Eigen3::Eigen
  PRIVATE opencv_core opencv_imgproc opencv_imgcodecs yaml-cpp fmt::fmt spdlog::spdlog)
texgrid_warnings(texgrid_floor)
