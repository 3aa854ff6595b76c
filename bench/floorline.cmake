# Floorline pseudo-laser throughput: images per second through steps 1-5.
texgrid_bench(floorline_bench floorline_bench.cpp LIBS texgrid::floorline)
