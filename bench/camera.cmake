# Camera sensor-model throughput (issue 8): updates/s at 100 and 1,000 particles, time shares.
texgrid_bench(camera_update_bench camera_update_bench.cpp LIBS texgrid::camera_model TBB::tbb fmt::fmt)
