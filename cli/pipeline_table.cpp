#include "cli/pipeline_table.hpp"

#include <fmt/format.h>

#include <algorithm>

#include "cli/runner/stage_summary.hpp"

namespace texgrid::cli {

namespace {

/// CPU seconds summed over a stage's tasks and the largest task's peak memory, as table cells;
/// "-" where no task was measured.
std::pair<std::string, std::string> usage_cells(const pipeline::StageOutcome& o) {
  double cpu = 0.0, peak = 0.0;
  bool measured = false;
  for (const auto& t : o.tasks)
    if (t.usage) {
      measured = true;
      cpu += t.usage->cpu_seconds;
      peak = std::max(peak, t.usage->max_rss_mib);
    }
  if (!measured) return {"-", "-"};
  return {fmt::format("{:.1f}", cpu), fmt::format("{:.0f}", peak)};
}

}  // namespace

std::string pipeline_table(const std::string& name, const std::vector<pipeline::StageOutcome>& outcomes) {
  std::string table = fmt::format("\npipeline {}\n{:<22} {:>9} {:>8} {:>9}  {:<8} {}\n", name, "stage", "time [s]", "CPU [s]",
                                  "peak MiB", "status", "key figures");
  double total = 0.0;
  for (const auto& o : outcomes) {
    total += o.skipped ? 0.0 : o.seconds;
    const auto [cpu, peak] = usage_cells(o);
    table += fmt::format("{:<22} {:>9.1f} {:>8} {:>9}  {:<8} {}\n", o.name, o.seconds, cpu, peak, o.skipped ? "skipped" : "ran",
                         pipeline::summary_line(o.kind, o.summary));
  }
  table += fmt::format("{:<22} {:>9.1f}\n", "total (this run)", total);
  if (!outcomes.empty()) table += fmt::format("artefacts in {}\n", outcomes.front().folder.parent_path().string());
  table += "CPU: user + system seconds over the stage's tasks; peak MiB: its largest task's resident set "
           "(per task in STAGE/stage.json)\n";
  return table;
}

}  // namespace texgrid::cli
