# texgrid::laser_model: the laser sensor models on a 2D grid (likelihood field, beam, propagation;
# Thrun, Burgard, Fox ch. 6), the beams they read from a scan, and floor maps made from laser logs.
add_library(texgrid_laser_model
  laser_beams.cpp
  laser_model_kind.cpp
  likelihood_field_model.cpp
  beam_model.cpp
  propagation_model.cpp
  log_map.cpp
)
add_library(texgrid::laser_model ALIAS texgrid_laser_model)
target_include_directories(texgrid_laser_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_laser_model
  PUBLIC texgrid::formats texgrid::localize Eigen3::Eigen
  PRIVATE opencv_core opencv_imgproc spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_laser_model)
