# Localization: time per sensor update, each laser model, 1,000 / 10,000 particles x 60 beams.
texgrid_bench(sensor_update_bench sensor_update_bench.cpp LIBS texgrid::localize_eval TBB::tbb)
