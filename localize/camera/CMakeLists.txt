# texgrid::camera_model: the monocular camera sensor model (render the textured voxel map, compare
# normalized images, delayed resampling) and its debug comparisons (the seed paper's Fig. 7).
add_library(texgrid_camera_model
  image_score.cpp
  camera_sensor_model.cpp
  camera_compare.cpp
)
add_library(texgrid::camera_model ALIAS texgrid_camera_model)
target_include_directories(texgrid_camera_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_camera_model
  PUBLIC texgrid::formats texgrid::render texgrid::localize texgrid::localize_eval texgrid::grid Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs opencv_photo TBB::tbb spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_camera_model)
