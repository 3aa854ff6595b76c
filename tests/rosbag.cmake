# ROS bags: wire formats and message decoders, the three containers (generated and damaged bags),
# the shared real robot bags (counts, time alignment, laser mount), and the commands that read them.
texgrid_test(rosbag_wire_test rosbag_wire_test.cpp LIBS texgrid::rosbag ZLIB::ZLIB)
texgrid_test(rosbag_containers_test rosbag_containers_test.cpp LIBS texgrid::rosbag ZLIB::ZLIB)
texgrid_test(rosbag_tf_scan_test rosbag_tf_scan_test.cpp LIBS texgrid::rosbag opencv_core opencv_imgcodecs)
texgrid_test(rosbag_real_test rosbag_real_test.cpp LIBS texgrid::rosbag)
texgrid_test(rosbag_cli_test rosbag_cli_test.cpp LIBS texgrid::rosbag texgrid::localize_eval nlohmann_json::nlohmann_json)
add_dependencies(rosbag_cli_test texgrid)
