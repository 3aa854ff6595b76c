#include "cli/runner/executor_slurm_options.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <set>

namespace texgrid::pipeline {

Result<SlurmOptions> read_slurm_options(const std::filesystem::path& file) {
  SlurmOptions options;
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    return BadInput(fmt::format("{}: line {}: {}", file.string(), e.mark.line + 1, e.msg));
  }
  const YAML::Node block = root.IsMap() ? root["slurm"] : YAML::Node();
  if (!block) return options;
  auto error = [&](const YAML::Node& node, const std::string& what) {
    return BadInput(fmt::format("{}: line {}: slurm: {}", file.string(), node.Mark().line + 1, what));
  };
  if (!block.IsMap()) return error(block, "must be a map of partition, time, mem, cpus_per_task, sbatch_args, poll_seconds");
  const std::set<std::string> known = {"partition", "time", "mem", "cpus_per_task", "sbatch_args", "poll_seconds"};
  for (const auto& item : block) {
    const auto key = item.first.as<std::string>();
    if (!known.count(key)) return error(item.first, fmt::format("unknown field '{}'", key));
    try {
      if (key == "partition") options.partition = item.second.as<std::string>();
      if (key == "time") options.time_limit = item.second.as<std::string>();
      if (key == "mem") options.memory = item.second.as<std::string>();
      if (key == "cpus_per_task") options.cpus_per_task = item.second.as<int>();
      if (key == "sbatch_args") options.sbatch_args = item.second.as<std::vector<std::string>>();
      if (key == "poll_seconds") options.poll_seconds = item.second.as<double>();
    } catch (const YAML::Exception&) {
      return error(item.second, fmt::format("field '{}' has the wrong type", key));
    }
    if (key == "cpus_per_task" && options.cpus_per_task < 1) return error(item.second, "field 'cpus_per_task' must be at least 1");
    if (key == "poll_seconds" && !(options.poll_seconds > 0.0 && options.poll_seconds <= 600.0))
      return error(item.second, "field 'poll_seconds' must be in (0, 600]");
  }
  return options;
}

}  // namespace texgrid::pipeline
