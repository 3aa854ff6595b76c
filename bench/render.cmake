# Ray caster throughput on the lab world (run by hand: build-*/bench/ray_cast_bench).
texgrid_bench(ray_cast_bench ray_cast_bench.cpp LIBS texgrid::render texgrid::sim TBB::tbb fmt::fmt)
