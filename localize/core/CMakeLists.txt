# texgrid::localize: the particle filter (section V of the seed paper), KLD sampling, augmented MCL,
# motion models and their calibration, odometry degradation, and a localization run over a log. No
# sensor model of its own (localize/laser/, camera/, floorline/) and no image I/O (localize/eval/).
add_library(texgrid_localize
  motion_model.cpp
  motion_noise.cpp
  motion_fit.cpp
  motion_em.cpp
  kld.cpp
  free_space.cpp
  particle_filter.cpp
  pose_refine.cpp
  resample.cpp
  localization_run.cpp
  path_smoother.cpp
  particle_spread.cpp
  particle_clusters.cpp
  sensor_kind.cpp
  odometry_noise.cpp
  odometry_degradation.cpp
)
add_library(texgrid::localize ALIAS texgrid_localize)
target_include_directories(texgrid_localize PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_localize
  PUBLIC texgrid::formats Eigen3::Eigen
  PRIVATE TBB::tbb spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_localize)
