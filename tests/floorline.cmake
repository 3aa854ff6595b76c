# Floor-boundary pseudo-laser: each image step, back-projection and eq. (7), the sensor
# model, agreement with the simulated laser, tracking in the simulated lab, and the CLI.
texgrid_test(floor_projection_test floor_projection_test.cpp LIBS texgrid::floorline)
texgrid_test(floorline_test floorline_test.cpp LIBS texgrid::floorline)
texgrid_test(floorline_sensor_model_test floorline_sensor_model_test.cpp LIBS texgrid::floorline)
texgrid_test(floorline_sim_test floorline_sim_test.cpp LIBS texgrid::floorline texgrid::sim)
texgrid_test(floorline_localize_test floorline_localize_test.cpp LIBS texgrid::floorline texgrid::sim texgrid::localize_eval)
texgrid_test(floorline_cli_test floorline_cli_test.cpp
  LIBS texgrid::formats opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(floorline_cli_test texgrid)  # runs the executable
