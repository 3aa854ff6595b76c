#include "cli/runner/stage_folder.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>

#include "formats/atomic_file.hpp"
#include "cli/runner/content_hash.hpp"
#include "cli/runner/executor_dag.hpp"
#include "cli/runner/stage_summary.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

constexpr const char* kKeyFile = ".key.json";   // the key the partial folder is built for
constexpr const char* kTaskFolder = ".tasks";   // <index>.done per finished task: its arguments

std::vector<std::string> substitute(const std::vector<std::string>& args, const fs::path& out) {
  std::vector<std::string> result;
  for (std::string a : args) {
    for (auto pos = a.find(kStageOut); pos != std::string::npos; pos = a.find(kStageOut))
      a.replace(pos, std::string(kStageOut).size(), out.string());
    result.push_back(std::move(a));
  }
  return result;
}

Status link_files(const fs::path& from, const fs::path& to) {
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(from, ec)) {
    const auto name = entry.path().filename().string();
    if (!entry.is_regular_file() || name.starts_with(".") || name == kStageRecord) continue;
    fs::create_hard_link(entry.path(), to / name, ec);
    if (ec) fs::copy_file(entry.path(), to / name, ec);
    if (ec) return StageFailed(fmt::format("cannot copy {} into {}: {}", entry.path().string(), to.string(), ec.message()));
  }
  return ec ? Status(StageFailed(fmt::format("cannot list {}: {}", from.string(), ec.message()))) : Status();
}

std::string now_iso8601() {
  const std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  if (!in) return {};
  try {
    return nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return {};
  }
}

Status write_json(const fs::path& file, const nlohmann::json& value) {
  return formats::write_file_atomic(file, [&](std::ostream& o) {
    o << value.dump(2) << "\n";
    return Status();
  });
}

fs::path task_marker(const fs::path& partial, std::size_t index) {
  return partial / kTaskFolder / fmt::format("{}.done", index);
}

/// The files a task writes, other than the whole stage folder: its `-o` value and its stdout file.
std::vector<fs::path> task_outputs(const StageCommand& command, const fs::path& partial) {
  std::vector<fs::path> outputs;
  const auto args = substitute(command.args, partial);
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if ((args[i] == "-o" || args[i] == "--output") && fs::path(args[i + 1]) != partial) outputs.emplace_back(args[i + 1]);
  if (!command.stdout_file.empty()) outputs.push_back(partial / command.stdout_file);
  return outputs;
}

}  // namespace

Result<RunStart> start_run(const std::vector<StagePlan>& stages, const fs::path& workdir, const RunOptions& options) {
  std::error_code ec;
  fs::create_directories(workdir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create: {}", workdir.string(), ec.message()));
  auto forced_from = first_forced_stage(stages, options);
  if (!forced_from) return forced_from.error();
  return RunStart{*forced_from, stage_dependencies(stages, workdir)};
}

Result<nlohmann::json> stage_key(const StagePlan& stage, const std::string& version) {
  nlohmann::json key;
  key["version"] = version;
  key["commands"] = nlohmann::json::array();
  for (const auto& c : stage.commands) key["commands"].push_back({{"args", c.args}, {"stdout", c.stdout_file}});
  key["inputs"] = nlohmann::json::object();
  for (const auto& in : stage.inputs) {
    auto h = hash_path(in, {kStageRecord});
    if (!h) return StageFailed(fmt::format("stage {}: input missing: {}", stage.name, h.error().message));
    key["inputs"][in.string()] = *h;
  }
  if (!stage.link_from.empty()) {
    auto h = hash_path(stage.link_from, {kStageRecord});
    if (!h) return StageFailed(fmt::format("stage {}: input missing: {}", stage.name, h.error().message));
    key["link_from"] = {{stage.link_from.string(), *h}};
  }
  return key;
}

bool record_matches(const fs::path& folder, const nlohmann::json& key, nlohmann::json& record) {
  record = read_json(folder / kStageRecord);
  return record.is_object() && record.value("key", nlohmann::json()) == key;
}

fs::path partial_folder(const fs::path& workdir, const StagePlan& stage) { return workdir / ("." + stage.name + ".partial"); }
fs::path resume_folder(const fs::path& workdir, const StagePlan& stage) { return workdir / ("." + stage.name + ".resume"); }

nlohmann::json folder_key(const fs::path& folder) { return read_json(folder / kKeyFile); }

Status set_folder_key(const fs::path& folder, const nlohmann::json& key) { return write_json(folder / kKeyFile, key); }

std::vector<bool> finished_tasks(const StagePlan& stage, const fs::path& partial) {
  std::vector<bool> done(stage.commands.size(), false);
  for (std::size_t i = 0; i < done.size(); ++i) {
    const auto marker = read_json(task_marker(partial, i));
    done[i] = marker.is_object() && marker.value("args", nlohmann::json()) == nlohmann::json(stage.commands[i].args);
  }
  return done;
}

Result<std::vector<bool>> open_partial(const StagePlan& stage, const fs::path& workdir, const nlohmann::json& key) {
  const fs::path partial = partial_folder(workdir, stage);
  const fs::path resume = resume_folder(workdir, stage);
  std::error_code ec;
  fs::remove_all(partial, ec);  // left by a killed run
  bool resumed = false;
  if (fs::exists(resume / kKeyFile) && read_json(resume / kKeyFile) == key) {
    fs::rename(resume, partial, ec);
    resumed = !ec;
  }
  fs::remove_all(resume, ec);
  if (!resumed) {
    fs::create_directories(partial / kTaskFolder, ec);
    if (ec) return StageFailed(fmt::format("stage {}: cannot create {}: {}", stage.name, partial.string(), ec.message()));
    if (!stage.link_from.empty())
      if (auto st = link_files(stage.link_from, partial); !st) return st.error();
    if (auto st = write_json(partial / kKeyFile, key); !st) return st.error();
  }
  auto done = finished_tasks(stage, partial);
  if (resumed)
    spdlog::info("stage {}: resuming, {} of {} tasks already finished", stage.name,
                 std::count(done.begin(), done.end(), true), done.size());
  return done;
}

Status run_task(const StagePlan& stage, std::size_t index, const fs::path& workdir, const CommandRunner& run_command) {
  const fs::path partial = partial_folder(workdir, stage);
  const auto& command = stage.commands.at(index);
  std::error_code ec;
  for (const auto& out : task_outputs(command, partial)) fs::remove_all(out, ec);  // a failed earlier try
  const auto args = substitute(command.args, partial);
  const fs::path stdout_file = command.stdout_file.empty() ? fs::path() : partial / command.stdout_file;
  spdlog::debug("stage {}: texgrid {}", stage.name, fmt::join(args, " "));
  const auto start = std::chrono::steady_clock::now();
  const CommandResult result = run_command(args, stdout_file);
  if (result.code != 0) {
    for (const auto& out : task_outputs(command, partial)) fs::remove_all(out, ec);
    return StageFailed(fmt::format("stage {} failed: `texgrid {}` exited with {}", stage.name,
                                   task_command_line(stage, index, workdir / stage.name), result.code));
  }
  nlohmann::json marker = {{"args", command.args}, {"finished", now_iso8601()},
                           {"seconds", std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count()}};
  if (result.usage) {
    marker["cpu_seconds"] = result.usage->cpu_seconds;
    marker["max_rss_mib"] = result.usage->max_rss_mib;
  }
  fs::create_directories(partial / kTaskFolder, ec);
  return write_json(task_marker(partial, index), marker);
}

std::vector<TaskRecord> recorded_tasks(const nlohmann::json& record) {
  std::vector<TaskRecord> tasks;
  if (!record.is_object() || !record.contains("tasks") || !record["tasks"].is_array()) return tasks;
  for (const auto& t : record["tasks"]) {
    if (!t.is_object()) continue;
    TaskRecord r;
    r.index = t.value("task", std::size_t{0});
    r.seconds = t.value("seconds", 0.0);
    if (t.contains("cpu_seconds")) r.usage = TaskUsage{t.value("cpu_seconds", 0.0), t.value("max_rss_mib", 0.0)};
    tasks.push_back(r);
  }
  return tasks;
}

Status finish_stage(const StagePlan& stage, const fs::path& workdir, const nlohmann::json& key, double seconds,
                    StageOutcome& outcome) {
  const fs::path partial = partial_folder(workdir, stage);
  const fs::path folder = workdir / stage.name;
  std::error_code ec;
  nlohmann::json tasks = nlohmann::json::array();  // from the task markers, before they go
  for (std::size_t i = 0; i < stage.commands.size(); ++i) {
    const auto marker = read_json(task_marker(partial, i));
    nlohmann::json task = {{"task", i}, {"seconds", marker.is_object() ? marker.value("seconds", 0.0) : 0.0}};
    if (marker.is_object() && marker.contains("cpu_seconds")) {
      task["cpu_seconds"] = marker["cpu_seconds"];
      task["max_rss_mib"] = marker["max_rss_mib"];
    }
    tasks.push_back(task);
  }
  fs::remove_all(partial / kTaskFolder, ec);
  fs::remove(partial / kKeyFile, ec);
  outcome.seconds = seconds;
  outcome.summary = summarize_stage(stage.kind, partial);
  const nlohmann::json record = {{"stage", stage.name}, {"kind", stage.kind},      {"key", key},
                                 {"finished", now_iso8601()}, {"seconds", outcome.seconds},
                                 {"summary", outcome.summary}, {"tasks", tasks}};
  outcome.tasks = recorded_tasks(record);
  if (auto st = write_json(partial / kStageRecord, record); !st) return st;
  fs::remove_all(folder, ec);
  fs::rename(partial, folder, ec);
  if (ec) return StageFailed(fmt::format("stage {}: cannot move {} into place: {}", stage.name, partial.string(), ec.message()));
  return {};
}

void keep_for_resume(const StagePlan& stage, const fs::path& workdir) {
  const fs::path partial = partial_folder(workdir, stage);
  const fs::path resume = resume_folder(workdir, stage);
  std::error_code ec;
  fs::remove_all(resume, ec);
  const auto done = finished_tasks(stage, partial);
  if (std::find(done.begin(), done.end(), true) != done.end()) fs::rename(partial, resume, ec);
  fs::remove_all(partial, ec);
}

std::string task_command_line(const StagePlan& stage, std::size_t index, const fs::path& folder) {
  return fmt::format("{}", fmt::join(substitute(stage.commands.at(index).args, folder), " "));
}

Result<std::vector<StageOutcome>> run_result(std::vector<StageOutcome> outcomes, const std::vector<std::string>& failures,
                                             const std::vector<std::string>& not_run) {
  if (failures.empty() && not_run.empty()) return outcomes;
  std::string message = fmt::format("{}", fmt::join(failures, "; "));
  if (!not_run.empty()) message += fmt::format("; not run (they need a failed stage): {}", fmt::join(not_run, ", "));
  return StageFailed(message);
}

}  // namespace texgrid::pipeline
