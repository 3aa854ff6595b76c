# texgrid::runner: the staged pipeline (stage kinds, spec, plan, content hashes, stage records,
# execution; the report is texgrid::report below). It drives the `texgrid` subcommands, so it sits at the cli level and reads the
# stages' own config types (the subcommands' option structs, GridConfig, FloorConfig, LocalizerConfig,
# SensorConfig) for their defaults.
add_library(texgrid_runner
  content_hash.cpp
  executor_dag.cpp
  executor_slurm.cpp
  executor_slurm_accounting.cpp
  executor_slurm_commands.cpp
  executor_slurm_options.cpp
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
  PRIVATE yaml-cpp spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_runner)

# texgrid::report: report.html from the runs' folders (its Fig. 3 charts are drawn here, so the image
# codecs stay out of `run` and the subcommands that link the runner)
add_library(texgrid_report report.cpp report_fig3.cpp)
add_library(texgrid::report ALIAS texgrid_report)
target_link_libraries(texgrid_report
  PUBLIC texgrid::runner
  PRIVATE texgrid::localize_eval yaml-cpp spdlog::spdlog fmt::fmt opencv_core opencv_imgcodecs)
texgrid_warnings(texgrid_report)
