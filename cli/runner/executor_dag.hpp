#pragma once
// The order the executors must keep: which stages read another stage's folder, and, inside a stage,
// which tasks (commands) read another task's output. Everything else may run at the same time: the
// builds of several backends, a map's floor and mesh, the localization runs, the sweep's runs.
#include <cstddef>
#include <filesystem>
#include <vector>

#include "cli/runner/stage_plan.hpp"

namespace texgrid::pipeline {

/// For every stage, the earlier stages whose folder it reads (through its inputs, its linked
/// folder or a path in its commands).
std::vector<std::vector<std::size_t>> stage_dependencies(const std::vector<StagePlan>& stages,
                                                         const std::filesystem::path& workdir);

/// For every task of the stage, the earlier tasks it waits for: those whose {OUT} paths contain
/// or lie inside one of its own {OUT} paths (a command given the whole stage folder waits for all).
std::vector<std::vector<std::size_t>> task_dependencies(const StagePlan& stage);

/// Each task's level: 0 for tasks that wait for none, else one more than the highest level it waits
/// for. Tasks of one level are independent of each other (one Slurm job array per level).
std::vector<std::size_t> task_levels(const std::vector<std::vector<std::size_t>>& dependencies);

}  // namespace texgrid::pipeline
