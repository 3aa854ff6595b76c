# Camera sensor-model throughput: updates/s at 100 and 1,000 particles, time shares.
texgrid_bench(camera_update_bench camera_update_bench.cpp LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid TBB::tbb fmt::fmt)
# The paper's experiment table: Fig. 3 particle counts x seeds, kidnapped robot, new hallway;
# the kidnapped run taken apart per update (camera_kidnapped).
texgrid_bench(camera_paper_bench camera_paper_bench.cpp camera_kidnapped.cpp LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid fmt::fmt)
# The score landscape around the true lab poses: bias of the minimum, model vs mesh renders;
# the scene variants and mixed scenes (camera_scene_variants), the filter on each (camera_track).
texgrid_bench(camera_landscape_bench camera_landscape_bench.cpp camera_landscape.cpp camera_scene_variants.cpp camera_track.cpp
  LIBS texgrid::camera_model texgrid::sim texgrid::floor texgrid::grid opencv_imgproc opencv_imgcodecs TBB::tbb fmt::fmt)
