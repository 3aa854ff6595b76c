# Accuracy experiments: whole simulated or real runs printed beside the papers' figures and the
# project's targets (what each reproduces: experiments/README.md). Built with the benchmarks
# (TEXGRID_BUILD_BENCH), run by hand, never by ctest.

# texgrid_experiment(NAME src... LIBS lib...): one table-printing program in build/experiments/.
function(texgrid_experiment name)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${name} ${ARG_UNPARSED_ARGUMENTS})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} texgrid::testing)
  texgrid_warnings(${name})
endfunction()

# The camera paper's section VI: Fig. 3 particle counts x seeds, kidnapped robot, new hallway;
# the kidnapped run taken apart per update (camera_kidnapped).
texgrid_experiment(camera_paper_bench camera_paper_bench.cpp camera_kidnapped.cpp
  LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid fmt::fmt)
# The score landscape around the true lab poses: bias of the minimum, model vs mesh renders;
# the scene variants and mixed scenes (camera_scene_variants), the filter on each (camera_track).
texgrid_experiment(camera_landscape_bench camera_landscape_bench.cpp camera_landscape.cpp camera_scene_variants.cpp camera_track.cpp
  LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid opencv_imgproc opencv_imgcodecs TBB::tbb fmt::fmt)
# Laser localization: the tracking and global-localization targets on whole simulated loops (lab, hallway).
texgrid_experiment(localization_targets_bench localization_targets_bench.cpp LIBS texgrid::localize_eval texgrid::sim)
# Laser localization: the five CARMEN buildings, independent maps, three odometry degradation levels.
texgrid_experiment(carmen_degradation_bench carmen_degradation_bench.cpp LIBS texgrid::localize_eval)
# Laser localization: global starts in the five CARMEN buildings, per update.
texgrid_experiment(carmen_global_bench carmen_global_bench.cpp LIBS texgrid::localize_eval)
# The camera filter's tracking error taken apart (along, across, yaw; best lineage and weighted
# mean) per filter variant: motion spreads, temperature, resampling threshold (tuning seeds).
texgrid_experiment(camera_error_trace camera_error_trace.cpp
  LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid fmt::fmt)
# The floor-boundary pseudo-scan at the true poses of a run: beams per image, distances to the
# wall against eq. 7's sigma, neighbouring beams' correlation, log-likelihood fall-off vs the laser.
texgrid_experiment(floorline_residuals floorline_residuals.cpp LIBS texgrid::floorline texgrid::laser_model texgrid::formats_image fmt::fmt)
