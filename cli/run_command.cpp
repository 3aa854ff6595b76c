// texgrid run PIPELINE.yaml -o WORKDIR [--from STAGE] [--force] [--executor local|slurm] [-j N]:
// the staged pipeline, on this machine's processes or as Slurm jobs.
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <csignal>
#include <iostream>
#include <optional>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/pipeline_table.hpp"
#include "cli/subcommand_exec.hpp"
#include "cli/subprocess.hpp"
#include "cli/runner/executor_slurm.hpp"
#include "cli/runner/executor_slurm_options.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_executor.hpp"
#include "cli/runner/work_folder_lock.hpp"

namespace texgrid::cli {
namespace fs = std::filesystem;

namespace {

struct RunCommandOptions {
  std::string pipeline, workdir;
  std::string from;
  bool force = false;
  std::string executor = "local";
  int jobs = 1;
  std::string partition, time_limit, memory;
  int cpus_per_task = 0;
  // a step of one stage, as a Slurm job runs it (internal)
  std::string step, stage;
  std::size_t task = 0;
};

volatile std::sig_atomic_t g_stop_signal = 0;

extern "C" void remember_stop_signal(int signal) { g_stop_signal = signal; }

/// While a Slurm run follows its jobs, SIGINT and SIGTERM ask it to cancel them and stop (instead
/// of ending the process with the jobs still queued). The previous handlers come back afterwards.
class StopSignals {
 public:
  StopSignals() {
    struct sigaction action {};
    action.sa_handler = remember_stop_signal;
    sigemptyset(&action.sa_mask);
    ::sigaction(SIGINT, &action, &old_int_);
    ::sigaction(SIGTERM, &action, &old_term_);
  }
  ~StopSignals() {
    ::sigaction(SIGINT, &old_int_, nullptr);
    ::sigaction(SIGTERM, &old_term_, nullptr);
  }
  StopSignals(const StopSignals&) = delete;
  StopSignals& operator=(const StopSignals&) = delete;

 private:
  struct sigaction old_int_ {}, old_term_ {};
};

pipeline::CommandRunner self_runner(const GlobalOptions& global) {
  return [&global](const std::vector<std::string>& args, const fs::path& out) {
    std::vector<std::string> a = args;
    if (global.quiet) a.push_back("--quiet");
    ChildUsage used;
    const int code = run_self(a, out, &used);
    return pipeline::CommandResult(code, pipeline::TaskUsage{used.cpu_seconds, used.max_rss_mib});
  };
}

/// One stage step on a Slurm node: only while the submitting `texgrid run` holds the folder's lock.
int run_stage_step(const RunCommandOptions& o, const std::vector<pipeline::StagePlan>& stages,
                   const pipeline::RunOptions& options, const GlobalOptions& global) {
  if (auto lock = pipeline::lock_work_folder(o.workdir))
    return report(BadInput(fmt::format("{}: --stage-step runs inside a `texgrid run --executor slurm` that holds this "
                                       "folder; none does", o.workdir)));
  const auto step = o.step == "prepare" ? pipeline::StageStep::prepare
                    : o.step == "finish" ? pipeline::StageStep::finish
                                         : pipeline::StageStep::task;
  if (auto st = pipeline::run_stage_step(stages, fs::absolute(o.workdir), options, o.stage, step, o.task, self_runner(global)); !st)
    return report(st);
  return 0;
}

}  // namespace

int run_pipeline_file(const RunCommandOptions& o, const pipeline::RunOptions& options, const GlobalOptions& global) {
  const fs::path workdir = fs::absolute(o.workdir);
  auto spec = pipeline::read_pipeline_spec(o.pipeline);
  if (!spec) return report(spec.error());
  const auto stages = pipeline::plan_pipeline(*spec, workdir);
  if (!o.step.empty()) return run_stage_step(o, stages, options, global);
  if (auto st = refuse_overwriting_inputs_in(workdir, pipeline_written(stages), pipeline_input_files(*spec)); !st)
    return report(st);
  pipeline::SlurmRun slurm;
  if (o.executor == "slurm") {
    auto file_options = pipeline::read_slurm_options(o.pipeline);
    if (!file_options) return report(file_options.error());
    slurm.slurm = *file_options;
    if (!o.partition.empty()) slurm.slurm.partition = o.partition;
    if (!o.time_limit.empty()) slurm.slurm.time_limit = o.time_limit;
    if (!o.memory.empty()) slurm.slurm.memory = o.memory;
    if (o.cpus_per_task > 0) slurm.slurm.cpus_per_task = o.cpus_per_task;
    slurm.self_command = {front_executable().string(), "run", fs::absolute(o.pipeline).string(), "-o", workdir.string()};
    if (global.quiet) slurm.self_command.push_back("--quiet");
    slurm.interrupted = [] { return static_cast<int>(g_stop_signal); };
  }
  auto lock = pipeline::lock_work_folder(workdir);  // held until this run ends, however it ends
  if (!lock) return report(lock.error());
  std::size_t done = 0;
  auto on_done = [&](const pipeline::StageOutcome& outcome) {
    ++done;
    if (!global.quiet)
      std::cerr << fmt::format("[{}/{}] {} {} ({:.1f} s)\n", done, stages.size(), outcome.name,
                               outcome.skipped ? "skipped (unchanged)" : "done", outcome.seconds);
  };
  std::optional<StopSignals> stop_signals;
  if (o.executor == "slurm") stop_signals.emplace();
  auto outcomes = o.executor == "slurm"
                      ? pipeline::run_stages_on_slurm(stages, workdir, options, slurm, pipeline::run_program, on_done)
                      : pipeline::run_stages(stages, workdir, options, self_runner(global), on_done, o.jobs);
  if (!outcomes) {
    const int code = report(outcomes.error());
    return g_stop_signal ? 128 + static_cast<int>(g_stop_signal) : code;  // the shell's code for a signal
  }
  std::cout << pipeline_table(spec->name, *outcomes);
  return 0;
}

Command add_run_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("run", describe_command("run"));
  auto opts = std::make_shared<RunCommandOptions>();
  sub->add_option("PIPELINE", opts->pipeline, "Pipeline file (see sample_data/pipelines/)")->required();
  sub->add_option("-o,--output", opts->workdir, "Work folder: one sub-folder per stage")->required();
  sub->add_option("--from", opts->from, "Re-run this stage and every stage after it");
  sub->add_flag("--force", opts->force, "Re-run every stage");
  sub->add_option("--executor", opts->executor,
                  "local: processes on this machine; slurm: one job array per stage (sbatch)")
      ->check(CLI::IsMember({"local", "slurm"}));
  sub->add_option("-j,--jobs", opts->jobs, "Local executor: how many independent tasks run at once")
      ->check(CLI::PositiveNumber);
  sub->add_option("--partition", opts->partition, "Slurm partition (default: the pipeline's slurm: block, then the cluster's)");
  sub->add_option("--time", opts->time_limit, "Slurm time limit per task, e.g. 30:00");
  sub->add_option("--mem", opts->memory, "Slurm memory per task, e.g. 4G");
  sub->add_option("--cpus-per-task", opts->cpus_per_task, "Slurm CPUs per task")->check(CLI::PositiveNumber);
  // what a Slurm job runs on its node; not for users
  sub->add_option("--stage-step", opts->step, "")->check(CLI::IsMember({"prepare", "task", "finish"}))->group("");
  sub->add_option("--stage", opts->stage, "")->group("");
  sub->add_option("--task", opts->task, "")->group("");
  return {sub, [opts, &global] {
            pipeline::RunOptions options{opts->force, opts->from, TEXGRID_VERSION};
            return run_pipeline_file(*opts, options, global);
          }};
}

}  // namespace texgrid::cli
