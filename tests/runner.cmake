texgrid_test(runner_test runner_test.cpp LIBS texgrid::runner)
