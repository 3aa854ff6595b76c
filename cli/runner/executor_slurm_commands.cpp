#include "cli/runner/executor_slurm_commands.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace texgrid::pipeline {

std::string shell_word(const std::string& word) {
  if (word == "$SLURM_ARRAY_TASK_ID") return "\"$SLURM_ARRAY_TASK_ID\"";
  std::string quoted = "'";
  for (const char c : word) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

std::string array_spec(const std::vector<std::size_t>& tasks_in) {
  std::vector<std::size_t> tasks = tasks_in;
  std::sort(tasks.begin(), tasks.end());
  tasks.erase(std::unique(tasks.begin(), tasks.end()), tasks.end());
  std::string spec;
  for (std::size_t i = 0; i < tasks.size();) {
    std::size_t j = i;
    while (j + 1 < tasks.size() && tasks[j + 1] == tasks[j] + 1) ++j;
    if (!spec.empty()) spec += ",";
    spec += j == i ? fmt::format("{}", tasks[i]) : fmt::format("{}-{}", tasks[i], tasks[j]);
    i = j + 1;
  }
  return spec;
}

std::vector<std::string> sbatch_command(const SlurmOptions& options, const SlurmJob& job) {
  std::vector<std::string> args = {"sbatch", "--parsable", "--job-name=" + job.name, "--output=" + job.log.string()};
  if (!job.array_tasks.empty()) args.push_back("--array=" + array_spec(job.array_tasks));
  if (!job.after_ok.empty()) {
    args.push_back(fmt::format("--dependency=afterok:{}", fmt::join(job.after_ok, ":")));
    args.push_back("--kill-on-invalid-dep=yes");
  }
  if (!options.partition.empty()) args.push_back("--partition=" + options.partition);
  if (!options.time_limit.empty()) args.push_back("--time=" + options.time_limit);
  if (!options.memory.empty()) args.push_back("--mem=" + options.memory);
  if (options.cpus_per_task > 0) args.push_back(fmt::format("--cpus-per-task={}", options.cpus_per_task));
  args.insert(args.end(), options.sbatch_args.begin(), options.sbatch_args.end());
  std::string wrap;
  for (const auto& word : job.command) wrap += (wrap.empty() ? "exec " : " ") + shell_word(word);
  args.push_back("--wrap=" + wrap);
  return args;
}

std::optional<std::string> parse_sbatch_job_id(const std::string& output) {
  std::optional<std::string> id;  // the last line that is a job id: warnings may come before it
  std::size_t start = 0;
  while (start < output.size()) {
    std::size_t end = output.find('\n', start);
    if (end == std::string::npos) end = output.size();
    std::string line = output.substr(start, end - start);
    line = line.substr(0, line.find(';'));
    while (!line.empty() && (line.back() == '\r' || line.back() == ' ')) line.pop_back();
    if (!line.empty() && std::all_of(line.begin(), line.end(), [](char c) { return c >= '0' && c <= '9'; })) id = line;
    start = end + 1;
  }
  return id;
}

std::vector<std::string> squeue_command() { return {"squeue", "--me", "--noheader", "--array", "--format=%F|%T"}; }

std::vector<std::string> sacct_command(const std::vector<std::string>& job_ids) {
  return {"sacct", "--noheader", "--parsable2", "--format=JobID,State,ExitCode", "--jobs=" + fmt::format("{}", fmt::join(job_ids, ","))};
}

std::vector<std::string> scancel_command(const std::vector<std::string>& job_ids) {
  std::vector<std::string> args = {"scancel"};
  args.insert(args.end(), job_ids.begin(), job_ids.end());
  return args;
}

}  // namespace texgrid::pipeline
