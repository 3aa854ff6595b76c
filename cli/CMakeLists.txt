# The `texgrid` programs: one file per subcommand, no algorithms.
#  - texgrid (the front): parses the command line, prints help and version, runs the light
#    subcommands itself (command_table.cpp) and execs the others. Linked --as-needed against the
#    static formats archive, it loads no PCL, VTK, OpenVDB, Embree or OpenCV image codecs.
#  - libexec/texgrid/texgrid-NAME: one executable per other subcommand, linking only what it needs
#    (PCL's registration stack only into what registers). Found relative to the front, in the build
#    tree (build/libexec/texgrid/) as after `cmake --install` (<prefix>/libexec/texgrid/).
add_subdirectory(runner)  # texgrid::runner: the staged pipeline `run` and `demo` drive
include(GNUInstallDirs)
file(RELATIVE_PATH TEXGRID_LIBEXEC_RELATIVE "${CMAKE_INSTALL_FULL_BINDIR}" "${CMAKE_INSTALL_FULL_LIBEXECDIR}/texgrid")
file(RELATIVE_PATH TEXGRID_LIB_FROM_LIBEXEC "${CMAKE_INSTALL_FULL_LIBEXECDIR}/texgrid" "${CMAKE_INSTALL_FULL_LIBDIR}/texgrid")
get_filename_component(TEXGRID_LIBEXEC_BUILD_DIR "${CMAKE_CURRENT_BINARY_DIR}/${TEXGRID_LIBEXEC_RELATIVE}" ABSOLUTE)

# What every texgrid program shares: the app, the command table, finding the subcommand programs.
add_library(texgrid_cli_base STATIC app.cpp command_table.cpp subcommand_exec.cpp progress.cpp)
target_compile_definitions(texgrid_cli_base PRIVATE TEXGRID_VERSION="${PROJECT_VERSION}"
  TEXGRID_LIBEXEC_RELATIVE="${TEXGRID_LIBEXEC_RELATIVE}")
target_include_directories(texgrid_cli_base PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_cli_base PUBLIC CLI11::CLI11 spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_cli_base)

# Helpers several subcommands share (bag options, output guards, the runner's subprocess, ...).
add_library(texgrid_cli_parts STATIC
  bag_input.cpp
  bag_options.cpp
  floor_options.cpp
  ingest_rosbag.cpp
  ingest_scans.cpp
  scanner_info.cpp
  localize_options.cpp
  localize_outputs.cpp
  output_guard.cpp
  output_guard_inputs.cpp
  pipeline_table.cpp
  register_options.cpp
  subprocess.cpp
)
target_link_libraries(texgrid_cli_parts
  PUBLIC texgrid_cli_base texgrid::formats texgrid::rosbag texgrid::runner texgrid::grid texgrid::localize texgrid::localize_eval texgrid::sensors
         texgrid::camera_model texgrid::floorline texgrid::floor
         nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp)  # output_guard: the image a floor.yaml names
texgrid_warnings(texgrid_cli_parts)

add_executable(texgrid main.cpp info_command.cpp bag_input.cpp scanner_info.cpp)
target_link_libraries(texgrid PRIVATE texgrid_cli_base texgrid_formats_static nlohmann_json::nlohmann_json)
target_link_options(texgrid PRIVATE -Wl,--as-needed)
texgrid_warnings(texgrid)
install(TARGETS texgrid RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# texgrid_subcommand(NAME ADDER SOURCES src... LIBS lib...): libexec/texgrid/texgrid-NAME.
function(texgrid_subcommand name adder)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  set(target texgrid-${name})
  add_executable(${target} subcommand_main.cpp ${ARG_SOURCES})
  target_compile_definitions(${target} PRIVATE TEXGRID_COMMAND_ADDER=${adder} TEXGRID_VERSION="${PROJECT_VERSION}"
    TEXGRID_SAMPLE_DATA_DIR="${PROJECT_SOURCE_DIR}/sample_data" TEXGRID_VENDOR_DIR="${TEXGRID_VENDOR_DIR}")
  target_link_libraries(${target} PRIVATE texgrid_cli_parts ${ARG_LIBS})
  target_link_options(${target} PRIVATE -Wl,--as-needed)
  set_target_properties(${target} PROPERTIES RUNTIME_OUTPUT_DIRECTORY "${TEXGRID_LIBEXEC_BUILD_DIR}"
    INSTALL_RPATH "$ORIGIN/${TEXGRID_LIB_FROM_LIBEXEC}")
  texgrid_warnings(${target})
  install(TARGETS ${target} RUNTIME DESTINATION ${CMAKE_INSTALL_LIBEXECDIR}/texgrid)
  add_dependencies(texgrid ${target})  # building `texgrid` builds every program it may exec
endfunction()

texgrid_subcommand(build add_build_command SOURCES build_command.cpp LIBS texgrid::grid)
texgrid_subcommand(calibrate-motion add_calibrate_motion_command SOURCES calibrate_motion_command.cpp LIBS texgrid::localize_eval texgrid::formats_image)
texgrid_subcommand(convert add_convert_command SOURCES convert_command.cpp)
texgrid_subcommand(demo add_demo_command SOURCES demo_command.cpp LIBS texgrid::report)
texgrid_subcommand(disagreement add_disagreement_command SOURCES disagreement_command.cpp LIBS texgrid::localize_eval)
texgrid_subcommand(eval add_eval_command SOURCES eval_command.cpp LIBS texgrid::localize_eval)
texgrid_subcommand(floor add_floor_command SOURCES floor_command.cpp LIBS texgrid::floor texgrid::grid texgrid::localize_eval)
texgrid_subcommand(floorline add_floorline_command SOURCES floorline_command.cpp LIBS texgrid::floorline opencv_imgcodecs)
# ingest: the point-cloud modes with the formats library alone; rgbd and rosbag (images, PCL) are
# handed to texgrid-ingest-images, which parses the same options (cli/ingest_modes.hpp).
texgrid_subcommand(ingest add_ingest_command SOURCES ingest_command.cpp ingest_modes.cpp)
texgrid_subcommand(ingest-images add_ingest_command SOURCES ingest_images_command.cpp ingest_modes.cpp
  LIBS texgrid::register texgrid::rosbag texgrid::formats_image)
texgrid_subcommand(localize add_localize_command SOURCES localize_command.cpp
  LIBS texgrid::localize_eval texgrid::sensors texgrid::formats_image)
texgrid_subcommand(merge add_merge_command SOURCES merge_command.cpp LIBS texgrid::grid)
texgrid_subcommand(mesh add_mesh_command SOURCES mesh_command.cpp LIBS texgrid::grid texgrid::mesh)
texgrid_subcommand(plot add_plot_command SOURCES plot_command.cpp LIBS texgrid::localize_eval texgrid::formats_image)
texgrid_subcommand(register add_register_command SOURCES register_command.cpp register_pair_tasks.cpp LIBS texgrid::register)
texgrid_subcommand(render add_render_command SOURCES render_command.cpp LIBS texgrid::camera_model texgrid::localize_eval opencv_imgcodecs)
texgrid_subcommand(run add_run_command SOURCES run_command.cpp LIBS texgrid::runner)
texgrid_subcommand(simulate add_simulate_command SOURCES simulate_command.cpp LIBS texgrid::sim texgrid::rosbag)

# Installed, the subcommand programs find texgrid's own shared libraries in <prefix>/lib/texgrid.
set(TEXGRID_LIBRARIES texgrid_formats texgrid_formats_image texgrid_rosbag texgrid_render texgrid_grid texgrid_register texgrid_floor
    texgrid_mesh texgrid_localize texgrid_laser_model texgrid_localize_eval texgrid_camera_model texgrid_floorline texgrid_sensors texgrid_sim texgrid_runner texgrid_report)
install(TARGETS ${TEXGRID_LIBRARIES}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/texgrid ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}/texgrid)
set_target_properties(${TEXGRID_LIBRARIES} PROPERTIES INSTALL_RPATH "$ORIGIN")
