texgrid_test(runner_test runner_test.cpp LIBS texgrid::runner)
texgrid_test(runner_e2e_test runner_e2e_test.cpp)
add_dependencies(runner_e2e_test texgrid)
