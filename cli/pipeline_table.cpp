#include "cli/pipeline_table.hpp"

#include <fmt/format.h>

#include "cli/runner/stage_summary.hpp"

namespace texgrid::cli {

std::string pipeline_table(const std::string& name, const std::vector<pipeline::StageOutcome>& outcomes) {
  std::string table = fmt::format("\npipeline {}\n{:<22} {:>9}  {:<8} {}\n", name, "stage", "time [s]", "status", "key figures");
  double total = 0.0;
  for (const auto& o : outcomes) {
    total += o.skipped ? 0.0 : o.seconds;
    table += fmt::format("{:<22} {:>9.1f}  {:<8} {}\n", o.name, o.seconds, o.skipped ? "skipped" : "ran",
                         pipeline::summary_line(o.kind, o.summary));
  }
  table += fmt::format("{:<22} {:>9.1f}\n", "total (this run)", total);
  if (!outcomes.empty()) table += fmt::format("artefacts in {}\n", outcomes.front().folder.parent_path().string());
  return table;
}

}  // namespace texgrid::cli
