#include "cli/runner/stage_executor.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <condition_variable>
#include <deque>
#include <mutex>
#include <optional>
#include <thread>

#include "cli/runner/executor_dag.hpp"
#include "cli/runner/stage_folder.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

using Clock = std::chrono::steady_clock;

enum class StageState { waiting, running, done, failed, blocked };
enum class TaskState { pending, running, done, failed, blocked };

struct StageRun {
  StageState state = StageState::waiting;
  nlohmann::json key;
  std::vector<TaskState> tasks;
  std::vector<std::vector<std::size_t>> task_deps;
  std::optional<Clock::time_point> start;  // when its first task started (not when it became ready)
  std::vector<std::string> errors;
  StageOutcome outcome;
};

struct Finished {
  std::size_t stage, task;
  Status status;
};

/// Finished tasks, handed from the worker threads to the scheduling thread.
class FinishedQueue {
 public:
  void push(Finished f) {
    {
      std::lock_guard lock(mutex_);
      queue_.push_back(std::move(f));
    }
    cv_.notify_one();
  }
  Finished pop() {
    std::unique_lock lock(mutex_);
    cv_.wait(lock, [&] { return !queue_.empty(); });
    Finished f = std::move(queue_.front());
    queue_.pop_front();
    return f;
  }

 private:
  std::mutex mutex_;
  std::condition_variable cv_;
  std::deque<Finished> queue_;
};

}  // namespace

Result<std::size_t> first_forced_stage(const std::vector<StagePlan>& stages, const RunOptions& options) {
  if (options.force) return std::size_t{0};
  if (options.from_stage.empty()) return stages.size();
  for (std::size_t i = 0; i < stages.size(); ++i)
    if (stages[i].name == options.from_stage) return i;
  return Error{ErrorCode::kUsage, fmt::format("--from {}: no such stage in this pipeline", options.from_stage)};
}

Result<std::vector<StageOutcome>> run_stages(const std::vector<StagePlan>& stages, const fs::path& workdir,
                                             const RunOptions& options, const CommandRunner& run_command,
                                             const std::function<void(const StageOutcome&)>& on_stage_done,
                                             int jobs) {
  auto start = start_run(stages, workdir, options);
  if (!start) return start.error();
  const std::size_t forced_from = start->forced_from;
  const auto& deps = start->dependencies;
  std::error_code ec;
  std::vector<StageRun> runs(stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    runs[i].outcome = {stages[i].name, stages[i].kind, false, 0.0, {}, workdir / stages[i].name, {}};
    runs[i].task_deps = task_dependencies(stages[i]);
  }
  const std::size_t slots = static_cast<std::size_t>(std::max(1, jobs));
  FinishedQueue finished;
  std::vector<std::thread> workers;
  std::size_t active = 0;

  auto fail_stage = [&](std::size_t i, std::string error) {
    runs[i].state = StageState::failed;
    runs[i].errors.push_back(std::move(error));
  };
  // Stages whose dependencies are all done start (or are skipped); those after a failure are blocked.
  auto start_ready_stages = [&] {
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t i = 0; i < stages.size(); ++i) {
        auto& run = runs[i];
        if (run.state != StageState::waiting) continue;
        const bool blocked = std::any_of(deps[i].begin(), deps[i].end(), [&](std::size_t d) {
          return runs[d].state == StageState::failed || runs[d].state == StageState::blocked;
        });
        if (blocked) {
          run.state = StageState::blocked;
          changed = true;
          continue;
        }
        if (!std::all_of(deps[i].begin(), deps[i].end(), [&](std::size_t d) { return runs[d].state == StageState::done; }))
          continue;
        changed = true;
        auto key = stage_key(stages[i], options.version);
        if (!key) {
          fail_stage(i, key.error().message);
          continue;
        }
        run.key = *key;
        nlohmann::json record;
        if (i < forced_from && record_matches(run.outcome.folder, run.key, record)) {
          run.outcome.skipped = true;
          run.outcome.seconds = record.value("seconds", 0.0);
          run.outcome.summary = record.value("summary", nlohmann::json::object());
          run.outcome.tasks = recorded_tasks(record);
          run.state = StageState::done;
          spdlog::info("stage {}: unchanged, skipped", stages[i].name);
          if (on_stage_done) on_stage_done(run.outcome);
          continue;
        }
        if (i >= forced_from) fs::remove_all(resume_folder(workdir, stages[i]), ec);  // forced: nothing reused
        spdlog::info("stage {}: running", stages[i].name);
        auto done = open_partial(stages[i], workdir, run.key);
        if (!done) {
          fail_stage(i, done.error().message);
          continue;
        }
        run.state = StageState::running;
        run.tasks.assign(stages[i].commands.size(), TaskState::pending);
        for (std::size_t t = 0; t < run.tasks.size(); ++t)
          if ((*done)[t]) run.tasks[t] = TaskState::done;
      }
    }
  };
  // A running stage whose tasks have all ended is finished (or kept for resuming when some failed).
  auto close_stage = [&](std::size_t i) {
    auto& run = runs[i];
    if (run.state != StageState::running) return;
    // tasks waiting for a failed or blocked task can never run
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t t = 0; t < run.tasks.size(); ++t)
        if (run.tasks[t] == TaskState::pending &&
            std::any_of(run.task_deps[t].begin(), run.task_deps[t].end(), [&](std::size_t d) {
              return run.tasks[d] == TaskState::failed || run.tasks[d] == TaskState::blocked;
            })) {
          run.tasks[t] = TaskState::blocked;
          changed = true;
        }
    }
    if (std::any_of(run.tasks.begin(), run.tasks.end(),
                    [](TaskState s) { return s == TaskState::pending || s == TaskState::running; }))
      return;
    if (!run.errors.empty()) {
      keep_for_resume(stages[i], workdir);
      run.state = StageState::failed;
      return;
    }
    const double seconds = run.start ? std::chrono::duration<double>(Clock::now() - *run.start).count() : 0.0;
    if (auto st = finish_stage(stages[i], workdir, run.key, seconds, run.outcome); !st) {
      fail_stage(i, st.error().message);
      return;
    }
    run.state = StageState::done;
    if (on_stage_done) on_stage_done(run.outcome);
  };
  // The next task free to start: the first in plan order whose stage runs and whose tasks it waits for are done.
  auto next_task = [&]() -> std::optional<std::pair<std::size_t, std::size_t>> {
    for (std::size_t i = 0; i < stages.size(); ++i) {
      if (runs[i].state != StageState::running) continue;
      for (std::size_t t = 0; t < runs[i].tasks.size(); ++t)
        if (runs[i].tasks[t] == TaskState::pending &&
            std::all_of(runs[i].task_deps[t].begin(), runs[i].task_deps[t].end(),
                        [&](std::size_t d) { return runs[i].tasks[d] == TaskState::done; }))
          return std::pair{i, t};
    }
    return std::nullopt;
  };

  for (;;) {
    // start what is ready, close stages with nothing left to run, until neither changes anything
    for (std::size_t round = 0; round <= stages.size(); ++round) {
      start_ready_stages();
      for (std::size_t i = 0; i < stages.size(); ++i) close_stage(i);
    }
    while (active < slots) {
      const auto next = next_task();
      if (!next) break;
      const auto [i, t] = *next;
      runs[i].tasks[t] = TaskState::running;
      if (!runs[i].start) runs[i].start = Clock::now();
      ++active;
      workers.emplace_back([&, i = i, t = t] { finished.push({i, t, run_task(stages[i], t, workdir, run_command)}); });
    }
    if (active == 0) break;
    Finished f = finished.pop();
    --active;
    auto& run = runs[f.stage];
    if (f.status.ok()) {
      run.tasks[f.task] = TaskState::done;
    } else {
      run.tasks[f.task] = TaskState::failed;
      run.errors.push_back(f.status.error().message);
    }
    close_stage(f.stage);
  }
  for (auto& w : workers) w.join();

  std::vector<std::string> failures, not_run;
  std::vector<StageOutcome> outcomes;
  for (std::size_t i = 0; i < stages.size(); ++i) {
    if (runs[i].state == StageState::failed)
      failures.insert(failures.end(), runs[i].errors.begin(), runs[i].errors.end());
    else if (runs[i].state != StageState::done)
      not_run.push_back(stages[i].name);
    outcomes.push_back(runs[i].outcome);
  }
  return run_result(std::move(outcomes), failures, not_run);
}

}  // namespace texgrid::pipeline
