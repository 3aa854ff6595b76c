texgrid_test(runner_test runner_test.cpp LIBS texgrid::runner)
texgrid_test(runner_e2e_test runner_e2e_test.cpp)
add_dependencies(runner_e2e_test texgrid)
texgrid_test(figures_test figures_test.cpp LIBS texgrid::localize_eval opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(figures_test texgrid)
# The work-folder lock: held, stale, two `texgrid run`s on one folder.
texgrid_test(runner_lock_test runner_lock_test.cpp LIBS texgrid::runner)
add_dependencies(runner_lock_test texgrid)
# `texgrid demo` on its real-data pipeline (the room scans), and its options.
texgrid_test(demo_test demo_test.cpp LIBS yaml-cpp)
add_dependencies(demo_test texgrid)
