# texgrid::runner: the staged pipeline (stage kinds, spec, plan, content hashes, stage records,
# execution, report). It drives the `texgrid` subcommands, so it sits at the cli level and reads the
# stages' own config types (the subcommands' option structs, GridConfig, FloorConfig, LocalizerConfig,
# SensorConfig) for their defaults.
add_library(texgrid_runner
  content_hash.cpp
  executor_dag.cpp
  executor_slurm.cpp
  executor_slurm_accounting.cpp
  executor_slurm_commands.cpp
  executor_slurm_options.cpp
  report.cpp
  report_fig3.cpp
  pipeline_spec.cpp
  stage_args.cpp
  stage_executor.cpp
  stage_folder.cpp
  stage_kind.cpp
  stage_options.cpp
  stage_plan.cpp
  stage_summary.cpp
  work_folder_lock.cpp
)
add_library(texgrid::runner ALIAS texgrid_runner)
target_include_directories(texgrid_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_runner
  PUBLIC texgrid::formats texgrid::grid texgrid::localize texgrid::sensors CLI11::CLI11 nlohmann_json::nlohmann_json
  PRIVATE texgrid::localize_eval yaml-cpp spdlog::spdlog fmt::fmt opencv_imgcodecs)
texgrid_warnings(texgrid_runner)
