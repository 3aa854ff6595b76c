# texgrid::runner: the staged pipeline (spec, plan, content hashes, stage records, execution).
add_library(texgrid_runner
  content_hash.cpp
  report.cpp
  pipeline_spec.cpp
  stage_executor.cpp
  stage_plan.cpp
  stage_summary.cpp
)
add_library(texgrid::runner ALIAS texgrid_runner)
target_include_directories(texgrid_runner PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(texgrid_runner
  PUBLIC texgrid::formats nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp spdlog::spdlog fmt::fmt)
texgrid_warnings(texgrid_runner)
