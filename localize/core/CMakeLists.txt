# texgrid::localize: particle filter (section V of the seed paper), KLD sampling, augmented MCL,
# motion models, laser sensor models on a 2D grid, maps from laser logs, evaluation and plots.
add_library(texgrid_localize
  motion_model.cpp
  motion_noise.cpp
  motion_fit.cpp
  motion_em.cpp
  motion_fit_plot.cpp
  kld.cpp
  free_space.cpp
  particle_filter.cpp
  resample.cpp
  laser_beams.cpp
  likelihood_field_model.cpp
  beam_model.cpp
  propagation_model.cpp
  localization_run.cpp
  particle_spread.cpp
  particle_clusters.cpp
  run_quality.cpp
  run_quality_plot.cpp
  odometry_noise.cpp
  odometry_degradation.cpp
  log_map.cpp
  eval.cpp
  disagreement.cpp
  plots.cpp
  charts.cpp
)
add_library(texgrid::localize ALIAS texgrid_localize)
target_include_directories(texgrid_localize PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_localize
  PUBLIC texgrid::formats Eigen3::Eigen
  PRIVATE TBB::tbb opencv_core opencv_imgproc opencv_imgcodecs spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_localize)
