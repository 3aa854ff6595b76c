# End-to-end tests of the `texgrid` executable: exit codes, stdout/stderr, files it writes.
texgrid_test(cli_test cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_test texgrid)
# Inputs are never overwritten: the guard itself, and every writing subcommand.
texgrid_test(cli_output_guard_test cli_output_guard_test.cpp
  ${PROJECT_SOURCE_DIR}/cli/output_guard.cpp ${PROJECT_SOURCE_DIR}/cli/output_guard_inputs.cpp
  LIBS texgrid::grid texgrid::formats texgrid::sensors yaml-cpp fmt::fmt)
texgrid_test(cli_inputs_kept_test cli_inputs_kept_test.cpp LIBS opencv_core opencv_imgcodecs)
add_dependencies(cli_inputs_kept_test texgrid)
# The scanner formats (E57, LAS, PTX) through info, convert, ingest and build.
texgrid_test(cli_scanner_test cli_scanner_test.cpp LIBS texgrid::formats nlohmann_json::nlohmann_json fmt::fmt)
add_dependencies(cli_scanner_test texgrid)
# A folder of scans without poses: ingest scans, register without a guess, --strict, build refused.
texgrid_test(cli_unposed_test cli_unposed_test.cpp LIBS texgrid::formats)
add_dependencies(cli_unposed_test texgrid)
# The README's walk-through runs as written; its command reference names only real options.
texgrid_test(readme_test readme_test.cpp)
add_dependencies(readme_test texgrid)
# The front program: --help, --version, info without heavy libraries; the subcommand programs.
texgrid_test(cli_startup_test cli_startup_test.cpp)
add_dependencies(cli_startup_test texgrid)
