#include "cli/runner/executor_slurm.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>
#include <map>
#include <thread>

#include "cli/runner/executor_dag.hpp"
#include "cli/runner/executor_slurm_accounting.hpp"
#include "cli/runner/stage_folder.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

constexpr const char* kStartedFile = ".started";  // seconds since the epoch when the stage was prepared

enum class SlurmStage { skipped, submitted, done, failed, blocked };

struct StageJobs {
  SlurmStage state = SlurmStage::blocked;
  std::vector<std::string> job_ids;                       // prepare, task arrays, finish
  std::map<std::string, std::vector<std::size_t>> tasks;  // task array job id -> its task indices
  std::string prepare, finish;
  std::vector<std::string> errors;
  StageOutcome outcome;
};

std::string step_name(StageStep step) {
  switch (step) {
    case StageStep::prepare: return "prepare";
    case StageStep::task: return "task";
    case StageStep::finish: return "finish";
  }
  return "task";
}

std::int64_t now_seconds() { return static_cast<std::int64_t>(std::time(nullptr)); }

/// Submits one job; its id, or an error quoting sbatch.
Result<std::string> submit(const SlurmOptions& options, const SlurmJob& job, const ProgramRunner& run_program) {
  const auto argv = sbatch_command(options, job);
  std::string output;
  const int code = run_program(argv, output);
  const auto id = parse_sbatch_job_id(output);
  if (code != 0 || !id)
    return StageFailed(fmt::format("sbatch for {} failed (exit {}): {}", job.name, code, output.empty() ? "no output" : output));
  spdlog::debug("submitted {} as job {}", job.name, *id);
  return *id;
}

/// Why the tasks of a failed stage did not finish, from sacct where the cluster keeps accounting.
std::string failure_report(const StagePlan& stage, const StageJobs& jobs, const fs::path& workdir,
                           const ProgramRunner& run_program) {
  std::string sacct_output;
  std::map<std::pair<std::string, std::size_t>, SlurmTaskState> states;
  std::map<std::string, SlurmTaskState> single_states;
  if (run_program(sacct_command(jobs.job_ids), sacct_output) == 0)
    for (const auto& s : parse_sacct(sacct_output)) {
      if (s.array_task) states[{s.job_id, *s.array_task}] = s;
      else single_states[s.job_id] = s;
    }
  auto describe = [&](const std::optional<SlurmTaskState>& s) {
    if (!s) return std::string("no accounting record");
    return s->signal ? fmt::format("{}, signal {}", s->state, s->signal) : fmt::format("{}, exit {}", s->state, s->exit_code);
  };
  const fs::path logs = slurm_log_folder(workdir, stage.name);
  std::vector<std::string> parts;
  const fs::path partial = partial_folder(workdir, stage);
  if (!fs::exists(partial)) {
    const auto s = single_states.count(jobs.prepare) ? std::optional(single_states.at(jobs.prepare)) : std::nullopt;
    return fmt::format("stage {} failed: its prepare job {} did not run through ({}), log {}", stage.name, jobs.prepare,
                       describe(s), (logs / "prepare.log").string());
  }
  const auto done = finished_tasks(stage, partial);
  for (const auto& [job, tasks] : jobs.tasks)
    for (const std::size_t t : tasks) {
      if (done[t]) continue;
      const fs::path log = logs / fmt::format("task-{}.log", t);
      if (!fs::exists(log)) continue;  // never started: it waited for a failed task
      const auto it = states.find({job, t});
      parts.push_back(fmt::format("task {} `texgrid {}` ({}), log {}", t, task_command_line(stage, t, workdir / stage.name),
                                  describe(it == states.end() ? std::nullopt : std::optional(it->second)), log.string()));
    }
  if (parts.empty()) {
    const auto s = single_states.count(jobs.finish) ? std::optional(single_states.at(jobs.finish)) : std::nullopt;
    return fmt::format("stage {} failed: its finish job {} did not run through ({}), log {}", stage.name, jobs.finish,
                       describe(s), (logs / "finish.log").string());
  }
  return fmt::format("stage {} failed: {}", stage.name, fmt::join(parts, "; "));
}

}  // namespace

int run_program(const std::vector<std::string>& argv, std::string& output) {
  output.clear();
  if (argv.empty()) return 127;
  int fds[2];
  if (::pipe2(fds, O_CLOEXEC) != 0) return 127;
  std::vector<std::string> storage = argv;
  std::vector<char*> args;
  for (auto& a : storage) args.push_back(a.data());
  args.push_back(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    return 127;
  }
  if (pid == 0) {
    ::dup2(fds[1], STDOUT_FILENO);
    ::dup2(fds[1], STDERR_FILENO);
    ::execvp(args[0], args.data());
    ::_exit(127);
  }
  ::close(fds[1]);
  char buf[4096];
  for (ssize_t n; (n = ::read(fds[0], buf, sizeof buf)) != 0;) {
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) break;
    output.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0)
    if (errno != EINTR) return 127;
  return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
}

fs::path slurm_log_folder(const fs::path& workdir, const std::string& stage) { return workdir / ".slurm" / stage; }

Status run_stage_step(const std::vector<StagePlan>& stages, const fs::path& workdir, const RunOptions& options,
                      const std::string& stage_name, StageStep step, std::size_t task, const CommandRunner& run_command) {
  const auto it = std::find_if(stages.begin(), stages.end(), [&](const StagePlan& s) { return s.name == stage_name; });
  if (it == stages.end()) return Error{ErrorCode::kUsage, fmt::format("--stage {}: no such stage in this pipeline", stage_name)};
  const StagePlan& stage = *it;
  const fs::path partial = partial_folder(workdir, stage);
  if (step == StageStep::task) {
    if (task >= stage.commands.size())
      return Error{ErrorCode::kUsage, fmt::format("--task {}: stage {} has {} tasks", task, stage.name, stage.commands.size())};
    if (!fs::exists(partial)) return StageFailed(fmt::format("stage {}: {} does not exist (its prepare job did not run)", stage.name, partial.string()));
    if (finished_tasks(stage, partial)[task]) {
      spdlog::info("stage {}: task {} already finished", stage.name, task);
      return {};
    }
    return run_task(stage, task, workdir, run_command);
  }
  auto key = stage_key(stage, options.version);
  if (!key) return key.error();
  if (step == StageStep::prepare) {
    auto done = open_partial(stage, workdir, *key);
    if (!done) return done.error();
    std::ofstream(partial / kStartedFile) << now_seconds() << "\n";
    return {};
  }
  const auto done = finished_tasks(stage, partial);
  if (!fs::exists(partial) || std::find(done.begin(), done.end(), false) != done.end())
    return StageFailed(fmt::format("stage {}: not every task finished in {}", stage.name, partial.string()));
  std::int64_t started = now_seconds();
  std::ifstream(partial / kStartedFile) >> started;
  std::error_code ec;
  fs::remove(partial / kStartedFile, ec);
  StageOutcome outcome{stage.name, stage.kind, false, 0.0, {}, workdir / stage.name, {}};
  return finish_stage(stage, workdir, *key, static_cast<double>(now_seconds() - started), outcome);
}

Result<std::vector<StageOutcome>> run_stages_on_slurm(const std::vector<StagePlan>& stages, const fs::path& workdir,
                                                      const RunOptions& options, const SlurmRun& run,
                                                      const ProgramRunner& run_program,
                                                      const std::function<void(const StageOutcome&)>& on_stage_done) {
  auto start = start_run(stages, workdir, options);
  if (!start) return start.error();
  const std::size_t forced_from = start->forced_from;
  const auto& deps = start->dependencies;
  std::error_code ec;
  std::vector<StageJobs> jobs(stages.size());
  std::vector<std::string> all_jobs;
  auto cancel_all = [&] {
    std::string ignored;
    if (!all_jobs.empty()) run_program(scancel_command(all_jobs), ignored);
  };
  auto interrupted = [&] { return run.interrupted ? run.interrupted() : 0; };
  // Stopped by a signal: cancel every job, wait (a bounded time) until none is queued or running,
  // keep what finished for the next run.
  auto stop = [&](int signal) -> Error {
    cancel_all();
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(60);
    for (std::string output; !all_jobs.empty() && std::chrono::steady_clock::now() < give_up;) {
      if (run_program(squeue_command(), output) == 0) {
        const auto active = parse_squeue_active(output);
        if (std::none_of(all_jobs.begin(), all_jobs.end(), [&](const std::string& id) { return active.count(id) > 0; })) break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(200));
    }
    for (std::size_t i = 0; i < stages.size(); ++i) {
      if (jobs[i].state != SlurmStage::submitted) continue;
      const fs::path partial = partial_folder(workdir, stages[i]);
      if (!fs::exists(partial)) continue;
      if (auto key = stage_key(stages[i], options.version)) (void)set_folder_key(partial, *key);
      keep_for_resume(stages[i], workdir);
    }
    spdlog::warn("run: signal {}: cancelled jobs {}", signal, fmt::join(all_jobs, ","));
    return StageFailed(fmt::format("interrupted by signal {}: cancelled {} Slurm job(s); finished tasks are kept for the next run",
                                   signal, all_jobs.size()));
  };
  // Sleeps one poll interval, or less when a signal arrives.
  auto wait_one_poll = [&] {
    const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(run.slurm.poll_seconds);
    while (!interrupted() && std::chrono::steady_clock::now() < until) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  };
  auto step_command = [&](const StagePlan& stage, StageStep step) {
    std::vector<std::string> command = run.self_command;
    for (const auto& a : {std::string("--stage-step"), step_name(step), std::string("--stage"), stage.name}) command.push_back(a);
    if (step == StageStep::task) for (const auto& a : {"--task", "$SLURM_ARRAY_TASK_ID"}) command.push_back(a);
    return command;
  };

  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (const int signal = interrupted()) return stop(signal);
    const StagePlan& stage = stages[i];
    auto& sj = jobs[i];
    sj.outcome = {stage.name, stage.kind, false, 0.0, {}, workdir / stage.name, {}};
    if (std::any_of(deps[i].begin(), deps[i].end(), [&](std::size_t d) {
          return jobs[d].state == SlurmStage::failed || jobs[d].state == SlurmStage::blocked;
        })) {
      sj.state = SlurmStage::blocked;
      continue;
    }
    const bool inputs_final = std::all_of(deps[i].begin(), deps[i].end(), [&](std::size_t d) { return jobs[d].state == SlurmStage::skipped; });
    std::vector<bool> done(stage.commands.size(), false);
    if (i >= forced_from) fs::remove_all(resume_folder(workdir, stage), ec);  // forced: nothing reused
    if (inputs_final) {  // the inputs exist now: skip the stage, or resume it, as the local executor does
      auto key = stage_key(stage, options.version);
      if (!key) {
        sj.state = SlurmStage::failed;
        sj.errors.push_back(key.error().message);
        continue;
      }
      nlohmann::json record;
      if (i < forced_from && record_matches(sj.outcome.folder, *key, record)) {
        sj.state = SlurmStage::skipped;
        sj.outcome.skipped = true;
        sj.outcome.seconds = record.value("seconds", 0.0);
        sj.outcome.summary = record.value("summary", nlohmann::json::object());
        sj.outcome.tasks = recorded_tasks(record);
        spdlog::info("stage {}: unchanged, skipped", stage.name);
        if (on_stage_done) on_stage_done(sj.outcome);
        continue;
      }
      if (folder_key(resume_folder(workdir, stage)) == *key) done = finished_tasks(stage, resume_folder(workdir, stage));
    }
    const fs::path logs = slurm_log_folder(workdir, stage.name);
    fs::remove_all(logs, ec);
    fs::create_directories(logs, ec);
    if (ec) {
      cancel_all();
      return BadInput(fmt::format("{}: cannot create: {}", logs.string(), ec.message()));
    }
    std::vector<std::string> after;
    for (const std::size_t d : deps[i])
      if (jobs[d].state == SlurmStage::submitted) after.push_back(jobs[d].finish);
    auto add = [&](const SlurmJob& job) -> Status {
      auto id = submit(run.slurm, job, run_program);
      if (!id) return id.error();
      sj.job_ids.push_back(*id);
      all_jobs.push_back(*id);
      after = {*id};
      return {};
    };
    Status st = add({"texgrid-" + stage.name + "-prepare", {}, after, logs / "prepare.log", step_command(stage, StageStep::prepare)});
    sj.prepare = st ? sj.job_ids.back() : "";
    const auto levels = task_levels(task_dependencies(stage));
    const std::size_t top = levels.empty() ? 0 : *std::max_element(levels.begin(), levels.end());
    for (std::size_t level = 0; st && !levels.empty() && level <= top; ++level) {
      std::vector<std::size_t> tasks;
      for (std::size_t t = 0; t < levels.size(); ++t)
        if (levels[t] == level && !done[t]) tasks.push_back(t);
      if (tasks.empty()) continue;
      st = add({"texgrid-" + stage.name, tasks, after, logs / "task-%a.log", step_command(stage, StageStep::task)});
      if (st) sj.tasks[sj.job_ids.back()] = tasks;
    }
    if (st) st = add({"texgrid-" + stage.name + "-finish", {}, after, logs / "finish.log", step_command(stage, StageStep::finish)});
    if (!st) {
      cancel_all();
      return st.error();
    }
    sj.finish = sj.job_ids.back();
    sj.state = SlurmStage::submitted;
    spdlog::info("stage {}: submitted as jobs {}", stage.name, fmt::join(sj.job_ids, ","));
  }

  // Follow the jobs: a stage is over when none of its jobs is queued or running any more.
  int squeue_failures = 0;
  for (;;) {
    if (const int signal = interrupted()) return stop(signal);
    std::string output;
    if (run_program(squeue_command(), output) != 0) {
      if (++squeue_failures >= 10) {
        cancel_all();
        return StageFailed(fmt::format("squeue keeps failing: {}", output));
      }
      wait_one_poll();
      continue;
    }
    squeue_failures = 0;
    const auto active = parse_squeue_active(output);
    bool pending = false;
    for (std::size_t i = 0; i < stages.size(); ++i) {
      auto& sj = jobs[i];
      if (sj.state != SlurmStage::submitted) continue;
      if (std::any_of(sj.job_ids.begin(), sj.job_ids.end(), [&](const std::string& id) { return active.count(id) > 0; })) {
        pending = true;
        continue;
      }
      const bool after_failure = std::any_of(deps[i].begin(), deps[i].end(), [&](std::size_t d) {
        return jobs[d].state == SlurmStage::failed || jobs[d].state == SlurmStage::blocked;
      });
      auto key = stage_key(stages[i], options.version);
      nlohmann::json record;
      if (key && record_matches(sj.outcome.folder, *key, record) && !fs::exists(partial_folder(workdir, stages[i]))) {
        sj.state = SlurmStage::done;
        sj.outcome.seconds = record.value("seconds", 0.0);
        sj.outcome.summary = record.value("summary", nlohmann::json::object());
        sj.outcome.tasks = recorded_tasks(record);
        if (on_stage_done) on_stage_done(sj.outcome);
        continue;
      }
      if (after_failure) {
        sj.state = SlurmStage::blocked;
      } else {
        sj.state = SlurmStage::failed;
        sj.errors.push_back(failure_report(stages[i], sj, workdir, run_program));
      }
      const fs::path partial = partial_folder(workdir, stages[i]);
      if (fs::exists(partial)) {
        if (key) (void)set_folder_key(partial, *key);  // so that the next run resumes its finished tasks
        keep_for_resume(stages[i], workdir);
      }
    }
    if (!pending) break;
    wait_one_poll();
  }

  std::vector<std::string> failures, not_run;
  std::vector<StageOutcome> outcomes;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (jobs[i].state == SlurmStage::failed) failures.insert(failures.end(), jobs[i].errors.begin(), jobs[i].errors.end());
    else if (jobs[i].state == SlurmStage::blocked) not_run.push_back(stages[i].name);
    outcomes.push_back(jobs[i].outcome);
  }
  return run_result(std::move(outcomes), failures, not_run);
}

}  // namespace texgrid::pipeline
