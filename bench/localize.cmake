# Localization: time per sensor update, each laser model, 1,000 / 10,000 particles x 60 beams.
texgrid_bench(sensor_update_bench sensor_update_bench.cpp LIBS texgrid::localize_eval TBB::tbb)
# Localization: the tracking and global-localization targets on whole simulated loops (lab, hallway).
texgrid_bench(localization_targets_bench localization_targets_bench.cpp LIBS texgrid::localize_eval texgrid::sim)
# Localization: the five CARMEN buildings, independent maps, three odometry degradation levels.
texgrid_bench(carmen_degradation_bench carmen_degradation_bench.cpp LIBS texgrid::localize_eval)
