#include "cli/runner/stage_executor.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <chrono>
#include <ctime>
#include <fstream>

#include "formats/atomic_file.hpp"
#include "cli/runner/content_hash.hpp"
#include "cli/runner/stage_summary.hpp"

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

std::vector<std::string> substitute(const std::vector<std::string>& args, const fs::path& out) {
  std::vector<std::string> result;
  for (std::string a : args) {
    for (auto pos = a.find(kStageOut); pos != std::string::npos; pos = a.find(kStageOut))
      a.replace(pos, std::string(kStageOut).size(), out.string());
    result.push_back(std::move(a));
  }
  return result;
}

/// The stage's identity: version, commands and the content of every input.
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
  std::ifstream in(folder / kStageRecord);
  if (!in) return false;
  try {
    record = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception&) {
    return false;
  }
  return record.value("key", nlohmann::json()) == key;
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

Status run_one(const StagePlan& stage, const fs::path& workdir, const nlohmann::json& key,
               const CommandRunner& run_command, StageOutcome& outcome) {
  const fs::path partial = workdir / ("." + stage.name + ".partial");
  const fs::path folder = workdir / stage.name;
  std::error_code ec;
  fs::remove_all(partial, ec);  // left by a killed run
  fs::create_directories(partial, ec);
  if (ec) return StageFailed(fmt::format("stage {}: cannot create {}: {}", stage.name, partial.string(), ec.message()));
  if (!stage.link_from.empty())
    if (auto st = link_files(stage.link_from, partial); !st) return st;
  const auto start = std::chrono::steady_clock::now();
  for (const auto& command : stage.commands) {
    const auto args = substitute(command.args, partial);
    const fs::path stdout_file = command.stdout_file.empty() ? fs::path() : partial / command.stdout_file;
    spdlog::debug("stage {}: texgrid {}", stage.name, fmt::join(args, " "));
    if (const int code = run_command(args, stdout_file); code != 0) {
      fs::remove_all(partial, ec);
      return StageFailed(fmt::format("stage {} failed: `texgrid {}` exited with {}", stage.name,
                                     fmt::join(substitute(command.args, folder), " "), code));
    }
  }
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  outcome.summary = summarize_stage(stage.kind, partial);
  const nlohmann::json record = {{"stage", stage.name}, {"kind", stage.kind},      {"key", key},
                                 {"finished", now_iso8601()}, {"seconds", outcome.seconds},
                                 {"summary", outcome.summary}};
  if (auto st = formats::write_file_atomic(partial / kStageRecord, [&](std::ostream& o) {
        o << record.dump(2) << "\n";
        return Status();
      });
      !st)
    return st;
  fs::remove_all(folder, ec);
  fs::rename(partial, folder, ec);
  if (ec) return StageFailed(fmt::format("stage {}: cannot move {} into place: {}", stage.name, partial.string(), ec.message()));
  return {};
}

}  // namespace

Result<std::vector<StageOutcome>> run_stages(const std::vector<StagePlan>& stages, const fs::path& workdir,
                                             const RunOptions& options, const CommandRunner& run_command,
                                             const std::function<void(const StageOutcome&)>& on_stage_done) {
  std::error_code ec;
  fs::create_directories(workdir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create: {}", workdir.string(), ec.message()));
  if (!options.from_stage.empty() &&
      std::none_of(stages.begin(), stages.end(), [&](const StagePlan& s) { return s.name == options.from_stage; }))
    return Error{ErrorCode::kUsage, fmt::format("--from {}: no such stage in this pipeline", options.from_stage)};
  bool forced = options.force;
  std::vector<StageOutcome> outcomes;
  for (const auto& stage : stages) {
    if (stage.name == options.from_stage) forced = true;
    StageOutcome outcome{stage.name, stage.kind, false, 0.0, {}, workdir / stage.name};
    auto key = stage_key(stage, options.version);
    if (!key) return key.error();
    nlohmann::json record;
    if (!forced && record_matches(outcome.folder, *key, record)) {
      outcome.skipped = true;
      outcome.seconds = record.value("seconds", 0.0);
      outcome.summary = record.value("summary", nlohmann::json::object());
      spdlog::info("stage {}: unchanged, skipped", stage.name);
    } else {
      spdlog::info("stage {}: running", stage.name);
      if (auto st = run_one(stage, workdir, *key, run_command, outcome); !st) return st.error();
    }
    if (on_stage_done) on_stage_done(outcome);
    outcomes.push_back(std::move(outcome));
  }
  return outcomes;
}

}  // namespace texgrid::pipeline
