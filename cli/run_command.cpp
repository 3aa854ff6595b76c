// texgrid run PIPELINE.yaml -o WORKDIR [--from STAGE] [--force]: the staged pipeline.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <iostream>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/pipeline_table.hpp"
#include "cli/subprocess.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/work_folder_lock.hpp"

namespace texgrid::cli {

int run_pipeline_file(const std::filesystem::path& pipeline, const std::filesystem::path& workdir,
                      const pipeline::RunOptions& options, const GlobalOptions& global) {
  auto spec = pipeline::read_pipeline_spec(pipeline);
  if (!spec) return report(spec.error());
  const auto stages = pipeline::plan_pipeline(*spec, workdir);
  if (auto st = refuse_overwriting_inputs_in(workdir, pipeline_written(stages), pipeline_input_files(*spec)); !st)
    return report(st);
  auto lock = pipeline::lock_work_folder(workdir);  // held until this run ends, however it ends
  if (!lock) return report(lock.error());
  std::size_t done = 0;
  auto runner = [&](const std::vector<std::string>& args, const std::filesystem::path& out) {
    std::vector<std::string> a = args;
    if (global.quiet) a.push_back("--quiet");
    return run_self(a, out);
  };
  auto on_done = [&](const pipeline::StageOutcome& o) {
    ++done;
    if (!global.quiet)
      std::cerr << fmt::format("[{}/{}] {} {} ({:.1f} s)\n", done, stages.size(), o.name,
                               o.skipped ? "skipped (unchanged)" : "done", o.seconds);
  };
  auto outcomes = pipeline::run_stages(stages, workdir, options, runner, on_done);
  if (!outcomes) return report(outcomes.error());
  std::cout << pipeline_table(spec->name, *outcomes);
  return 0;
}

Command add_run_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("run", describe_command("run"));
  struct Options {
    std::string pipeline, workdir;
    std::string from;
    bool force = false;
  };
  auto opts = std::make_shared<Options>();
  sub->add_option("PIPELINE", opts->pipeline, "Pipeline file (see sample_data/pipelines/)")->required();
  sub->add_option("-o,--output", opts->workdir, "Work folder: one sub-folder per stage")->required();
  sub->add_option("--from", opts->from, "Re-run this stage and every stage after it");
  sub->add_flag("--force", opts->force, "Re-run every stage");
  return {sub, [opts, &global] {
            pipeline::RunOptions options{opts->force, opts->from, TEXGRID_VERSION};
            return run_pipeline_file(opts->pipeline, opts->workdir, options, global);
          }};
}

}  // namespace texgrid::cli
