#pragma once
// The closing table of a pipeline run: stage, time, CPU time and peak memory of its tasks, key
// figures, artefacts.
#include <string>
#include <vector>

#include "cli/runner/stage_executor.hpp"

namespace texgrid::cli {

std::string pipeline_table(const std::string& pipeline_name, const std::vector<pipeline::StageOutcome>& outcomes);

}  // namespace texgrid::cli
