# texgrid registration vs Open3D point-to-plane ICP (python3-open3d), same clouds, same initial poses;
# the room scans' reference from PCL's NDT tutorial.
texgrid_bench(register_bench register_bench.cpp LIBS texgrid::register texgrid::formats_image texgrid::sim nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog TBB::tbb ${PCL_LIBRARIES})
target_include_directories(register_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(register_bench PRIVATE TEXGRID_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
# Pairs from no guess: texgrid's FPFH + max clique + GNC-TLS + GICP vs Open3D's FPFH + RANSAC + ICP.
texgrid_bench(register_global_bench register_global_bench.cpp LIBS texgrid::register texgrid::formats_image texgrid::sim nlohmann_json::nlohmann_json fmt::fmt spdlog::spdlog)
target_compile_definitions(register_global_bench PRIVATE TEXGRID_BENCH_DIR="${CMAKE_CURRENT_SOURCE_DIR}")
