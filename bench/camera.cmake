# Camera sensor-model throughput: updates/s at 100 and 1,000 particles, time shares.
texgrid_bench(camera_update_bench camera_update_bench.cpp LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid TBB::tbb fmt::fmt)
