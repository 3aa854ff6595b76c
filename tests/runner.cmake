texgrid_test(runner_test runner_test.cpp LIBS texgrid::runner)
# The pipeline file: parsing, errors, defaults, the plans.
texgrid_test(pipeline_spec_test pipeline_spec_test.cpp LIBS texgrid::runner)
texgrid_test(runner_e2e_test runner_e2e_test.cpp)
add_dependencies(runner_e2e_test texgrid)
texgrid_test(figures_test figures_test.cpp LIBS texgrid::localize_eval opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
add_dependencies(figures_test texgrid)
# The work-folder lock: held, stale, two `texgrid run`s on one folder.
texgrid_test(runner_lock_test runner_lock_test.cpp LIBS texgrid::runner)
add_dependencies(runner_lock_test texgrid)
# The executors: stage and task order, the local pool, failures and resuming.
texgrid_test(runner_executor_test runner_executor_test.cpp LIBS texgrid::runner)
# The Slurm adapter: command lines and recorded sbatch / squeue / sacct output.
texgrid_test(runner_slurm_test runner_slurm_test.cpp LIBS texgrid::runner)
# The executors end to end: the local pool and a single-node Slurm against the sequential run.
texgrid_test(runner_executor_e2e_test runner_executor_e2e_test.cpp LIBS nlohmann_json::nlohmann_json)
target_compile_definitions(runner_executor_e2e_test PRIVATE TEXGRID_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(runner_executor_e2e_test texgrid)
# The stages' typed options: file -> config -> argv -> the subcommand's own parser -> same config.
texgrid_test(stage_args_test stage_args_test.cpp LIBS texgrid::runner texgrid_cli_parts)
# `texgrid demo` on its real-data pipeline (the room scans), and its options.
texgrid_test(demo_test demo_test.cpp LIBS yaml-cpp)
add_dependencies(demo_test texgrid)
