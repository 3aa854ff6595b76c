#pragma once
// `texgrid register` in independent tasks (pipeline/register/pair_tasks.hpp): the files they pass
// on. --grow writes GROWN.json (the map grown scan by scan and the pose graph's pairs), --pairs I/N
// --grown GROWN.json writes that share's pair alignments, --solve PAIRS... --grown GROWN.json
// solves the graph over every share. JSON, every double written so that it reads back exactly.
#include <filesystem>
#include <string>
#include <vector>

#include "cli/register_options.hpp"
#include "pipeline/register/pair_tasks.hpp"

namespace texgrid::cli {

/// Whether the options ask for one of the three task kinds; kUsage for a combination that cannot be.
Result<bool> register_task_mode(const RegisterOptions& o);

/// --grow or --pairs: runs the task and writes o.out. Returns the exit code.
int run_register_task(const RegisterOptions& o, const std::vector<pipeline::ScanInput>& inputs,
                      const pipeline::RegistrationConfig& config, bool quiet);

/// --solve: the report from GROWN.json and the pair files (every pair once, measured from that file).
Result<pipeline::RegistrationReport> solve_from_pair_files(const RegisterOptions& o,
                                                           const std::vector<pipeline::ScanInput>& inputs,
                                                           const pipeline::RegistrationConfig& config);

}  // namespace texgrid::cli
