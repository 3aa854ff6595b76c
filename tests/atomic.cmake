texgrid_test(atomic_file_test atomic_file_test.cpp LIBS texgrid::formats)
texgrid_test(grid_file_guard_test grid_file_guard_test.cpp LIBS texgrid::grid)

# Hardening: each fuzz target replays its corpus -- seeds and the regression cases kept
# from fuzzing -- as a plain test, so a crash libFuzzer once found stays fixed in the Release and the
# ASan/UBSan build alike (scripts/fuzz.sh does the fuzzing itself, with clang).
add_library(texgrid_fuzz_replay_main OBJECT fuzz/replay_main.cpp)
function(texgrid_fuzz_replay reader)
  cmake_parse_arguments(ARG "" "" "LIBS" ${ARGN})
  add_executable(${reader}_fuzz_replay fuzz/${reader}_fuzz.cpp)
  target_link_libraries(${reader}_fuzz_replay PRIVATE texgrid_fuzz_replay_main ${ARG_LIBS})
  add_test(NAME ${reader}_fuzz_replay COMMAND ${reader}_fuzz_replay ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/corpus/${reader})
  set_tests_properties(${reader}_fuzz_replay PROPERTIES LABELS fuzz_replay TIMEOUT 300)
endfunction()
foreach(reader ply pcd xyz tum kitti carmen scan_set camera_yaml e57 las ptx)
  texgrid_fuzz_replay(${reader} LIBS texgrid::formats)
endforeach()
foreach(reader map_yaml map_pgm)  # the map reader decodes its PGM/PNG through formats_image
  texgrid_fuzz_replay(${reader} LIBS texgrid::formats_image)
endforeach()
texgrid_fuzz_replay(world LIBS texgrid::sim)
texgrid_fuzz_replay(motion_yaml LIBS texgrid::localize)
texgrid_fuzz_replay(grid_vdb LIBS texgrid::grid)
texgrid_fuzz_replay(grid_ot LIBS texgrid::grid)
texgrid_fuzz_replay(grid_part LIBS texgrid::grid)
foreach(reader mcap ros1_bag rosbag2_sqlite ros_messages)
  texgrid_fuzz_replay(${reader} LIBS texgrid::rosbag)
endforeach()
