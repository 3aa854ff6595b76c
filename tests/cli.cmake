# End-to-end tests of the `texgrid` executable: exit codes, stdout/stderr, files it writes.
texgrid_test(cli_test cli_test.cpp LIBS nlohmann_json::nlohmann_json)
add_dependencies(cli_test texgrid)
