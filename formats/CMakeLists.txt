# texgrid::formats: types that cross stage boundaries and their file formats.
add_library(texgrid_formats
  atomic_file.cpp
  color_cloud.cpp
)
add_library(texgrid::formats ALIAS texgrid_formats)
target_include_directories(texgrid_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_formats
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp ZLIB::ZLIB opencv_core opencv_imgcodecs spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_formats)
