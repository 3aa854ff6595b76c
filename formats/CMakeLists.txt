# texgrid::formats: types that cross stage boundaries and their file formats.
add_library(texgrid_formats
  atomic_file.cpp
  file_digest.cpp  # FNV-1a 64 of file contents (map.yaml, the runner)
  color_cloud.cpp
  targets.cpp      # targets.yaml (register)
  # poses, scan sets, maps and robot logs (poses)
  trajectory.cpp
  scan_set.cpp
  scan_folder.cpp  # a folder of point-cloud files as a scan set
  camera_config.cpp
  pgm.cpp
  grid2d.cpp
  carmen.cpp
  robot_log.cpp
  motion_yaml.cpp  # motion.yaml (localize)
  # point clouds: shared decoding, then one reader/writer pair per format
  input_file.cpp
  text_scanner.cpp
  point_decoder.cpp
  lzf.cpp
  ply_header.cpp
  ply_reader.cpp
  ply_writer.cpp
  record_writer.cpp
  pcd_header.cpp
  pcd_reader.cpp
  pcd_writer.cpp
  xyz.cpp
  # scanner formats: E57 (pages, XML, compressed vectors, writer), LAS, PTX
  crc32c.cpp
  e57_pages.cpp
  e57_xml.cpp
  e57_vector.cpp
  e57_scan_decoder.cpp
  e57_reader.cpp
  e57_xml_writer.cpp
  e57_writer.cpp
  las_header.cpp
  las_reader.cpp
  las_writer.cpp
  ptx_reader.cpp
  cloud_io.cpp
  cloud_ops.cpp
)
add_library(texgrid::formats ALIAS texgrid_formats)
target_include_directories(texgrid_formats PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_formats
  PUBLIC Eigen3::Eigen
  PRIVATE yaml-cpp ZLIB::ZLIB pugixml::pugixml spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_formats)

# texgrid::formats_image: image files through OpenCV's codecs (image_file.hpp: gray images;
# map_server_reader.hpp; RGB-D frame folders). Linked only by what reads images: OpenCV's codecs load
# about 140 shared objects (GDAL and its dependencies), which every other program is spared.
add_library(texgrid_formats_image
  image_file.cpp
  map_server_reader.cpp  # read_map_server: a map_server YAML and its PGM or PNG
  rgbd_frames.cpp  # RGB-D frame folders (ingest rgbd, register's real-data tests)
)
add_library(texgrid::formats_image ALIAS texgrid_formats_image)
target_link_libraries(texgrid_formats_image
  PUBLIC texgrid_formats
  PRIVATE opencv_core opencv_imgcodecs fmt::fmt)
texgrid_warnings(texgrid_formats_image)

# ROS bags (rosbag2 sqlite3 / MCAP folders, ROS 1 bags): containers, wire formats, message decoders.
find_package(SQLite3 REQUIRED)
find_package(BZip2 REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(ZSTD REQUIRED IMPORTED_TARGET libzstd)
pkg_check_modules(LZ4 REQUIRED IMPORTED_TARGET liblz4)
add_library(texgrid_rosbag
  rosbag/wire.cpp
  rosbag/messages.cpp
  rosbag/decompress.cpp
  rosbag/buffered_bag.cpp
  rosbag/sqlite_bag.cpp
  rosbag/mcap_bag.cpp
  rosbag/ros1_bag.cpp
  rosbag/rosbag2_folder.cpp
  # bags as robot runs: transform tree, scans, odometry, camera frames
  rosbag/tf_tree.cpp
  rosbag/scan_conversion.cpp
  rosbag/bag_log.cpp
  rosbag/bag_image.cpp
  rosbag/rosbag2_writer.cpp  # robot runs and estimates out again
  rosbag/log_bag.cpp
)
add_library(texgrid::rosbag ALIAS texgrid_rosbag)
target_link_libraries(texgrid_rosbag
  PUBLIC texgrid_formats
  PRIVATE SQLite::SQLite3 BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4 ZLIB::ZLIB yaml-cpp fmt::fmt
          opencv_core opencv_imgproc opencv_imgcodecs)
texgrid_warnings(texgrid_rosbag)

# The same objects as one static archive for the `texgrid` front program: linked --as-needed, it
# takes only the readers `info` uses, so OpenCV's image codecs (~140 libraries with GDAL) stay out.
add_library(texgrid_formats_static STATIC $<TARGET_OBJECTS:texgrid_formats> $<TARGET_OBJECTS:texgrid_rosbag>)
target_include_directories(texgrid_formats_static PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_formats_static
  PUBLIC Eigen3::Eigen yaml-cpp ZLIB::ZLIB pugixml::pugixml opencv_core opencv_imgproc opencv_imgcodecs spdlog::spdlog
         fmt::fmt SQLite::SQLite3 BZip2::BZip2 PkgConfig::ZSTD PkgConfig::LZ4)
