# Poses, scan sets, camera config, map_server grids and robot logs (formats/).
texgrid_test(trajectory_test trajectory_test.cpp LIBS texgrid::formats)
texgrid_test(scan_set_test scan_set_test.cpp LIBS texgrid::formats yaml-cpp)
texgrid_test(scan_folder_test scan_folder_test.cpp LIBS texgrid::formats)
texgrid_test(camera_config_test camera_config_test.cpp LIBS texgrid::formats)
texgrid_test(grid2d_test grid2d_test.cpp LIBS texgrid::formats texgrid::formats_image opencv_core opencv_imgcodecs yaml-cpp)
texgrid_test(robot_log_test robot_log_test.cpp LIBS texgrid::formats ZLIB::ZLIB)
