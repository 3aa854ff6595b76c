# The `texgrid` executable: one file per subcommand, no algorithms.
add_executable(texgrid
  main.cpp
  progress.cpp
  convert_command.cpp
  info_command.cpp
)
target_compile_definitions(texgrid PRIVATE TEXGRID_VERSION="${PROJECT_VERSION}")
target_link_libraries(texgrid PRIVATE texgrid::formats CLI11::CLI11 spdlog::spdlog fmt::fmt nlohmann_json::nlohmann_json)
texgrid_warnings(texgrid)
