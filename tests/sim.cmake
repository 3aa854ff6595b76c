# texgrid::sim: worlds and sensor simulators.
texgrid_test(sim_world_test sim_world_test.cpp LIBS texgrid::sim)
texgrid_test(sim_sensors_test sim_sensors_test.cpp LIBS texgrid::sim)
texgrid_test(sim_simulate_test sim_simulate_test.cpp LIBS texgrid::sim texgrid::formats)
