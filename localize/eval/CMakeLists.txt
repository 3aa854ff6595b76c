# texgrid::localize_eval: what a localization run is judged and shown by: trajectory errors against a
# reference, sensor disagreement (the seed paper's Fig. 3), the run's own quality, map and trajectory
# plots and charts (PNG, the only image I/O of localize/).
add_library(texgrid_localize_eval
  eval.cpp
  disagreement.cpp
  run_quality.cpp
  plots.cpp
  charts.cpp
  run_quality_plot.cpp
  motion_fit_plot.cpp
)
add_library(texgrid::localize_eval ALIAS texgrid_localize_eval)
target_include_directories(texgrid_localize_eval PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_localize_eval
  PUBLIC texgrid::formats texgrid::localize texgrid::laser_model Eigen3::Eigen opencv_core
  PRIVATE opencv_imgproc opencv_imgcodecs spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_localize_eval)
