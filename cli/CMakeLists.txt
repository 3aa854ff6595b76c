# The `texgrid` executable: one file per subcommand, no algorithms.
add_subdirectory(runner)  # texgrid::runner: the staged pipeline `run` and `demo` drive
add_executable(texgrid
  main.cpp
  progress.cpp
  build_command.cpp
  calibrate_motion_command.cpp
  convert_command.cpp
  demo_command.cpp
  disagreement_command.cpp
  eval_command.cpp
  floor_command.cpp
  floorline_command.cpp
  info_command.cpp
  bag_input.cpp
  ingest_rosbag.cpp
  ingest_command.cpp
  ingest_scans.cpp
  scanner_info.cpp
  localize_command.cpp
  localize_options.cpp
  localize_outputs.cpp
  mesh_command.cpp
  output_guard.cpp
  plot_command.cpp
  pipeline_table.cpp
  register_command.cpp
  render_command.cpp
  run_command.cpp
  simulate_command.cpp
  subprocess.cpp
)
target_compile_definitions(texgrid PRIVATE TEXGRID_VERSION="${PROJECT_VERSION}"
  TEXGRID_SAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/sample_data" TEXGRID_VENDOR_DIR="${TEXGRID_VENDOR_DIR}")
target_link_libraries(texgrid PRIVATE texgrid::formats texgrid::rosbag CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
texgrid_warnings(texgrid)
target_link_libraries(texgrid PRIVATE texgrid::runner)
target_link_libraries(texgrid PRIVATE texgrid::floorline opencv_imgcodecs)
target_link_libraries(texgrid PRIVATE texgrid::sim)
target_link_libraries(texgrid PRIVATE texgrid::localize)
target_link_libraries(texgrid PRIVATE texgrid::grid)
target_link_libraries(texgrid PRIVATE texgrid::floor texgrid::mesh)
target_link_libraries(texgrid PRIVATE texgrid::register)
target_link_libraries(texgrid PRIVATE texgrid::camera_model)
target_link_libraries(texgrid PRIVATE yaml-cpp)  # output_guard: the image a floor.yaml names
