#pragma once
// The pipeline file's `slurm:` block (what each job asks the cluster for):
//   slurm: {partition: batch, time: "30:00", mem: 4G, cpus_per_task: 2, sbatch_args: [--account=x], poll_seconds: 2}
// Every field is optional; `texgrid run` flags override the file.
#include <filesystem>

#include "formats/status.hpp"
#include "cli/runner/executor_slurm_commands.hpp"

namespace texgrid::pipeline {

/// The block's options (defaults when the file has none); errors name the file, line and field.
Result<SlurmOptions> read_slurm_options(const std::filesystem::path& pipeline_file);

}  // namespace texgrid::pipeline
