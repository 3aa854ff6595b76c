#include "cli/runner/executor_dag.hpp"

#include <algorithm>
#include <string>
#include <string_view>

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

/// `text` names `path` or a path inside it (the next character ends the name or is a '/').
bool mentions(std::string_view text, std::string_view path) {
  for (auto pos = text.find(path); pos != std::string_view::npos; pos = text.find(path, pos + 1)) {
    const std::size_t end = pos + path.size();
    if (end == text.size() || text[end] == '/') return true;
  }
  return false;
}

/// The paths inside the stage folder that a command names (its outputs and same-stage inputs).
std::vector<std::string> out_paths(const StageCommand& command) {
  std::vector<std::string> paths;
  for (const auto& a : command.args)
    if (a.find(kStageOut) != std::string::npos) paths.push_back(a.substr(a.find(kStageOut)));
  if (!command.stdout_file.empty()) paths.push_back(std::string(kStageOut) + "/" + command.stdout_file);
  return paths;
}

}  // namespace

std::vector<std::vector<std::size_t>> stage_dependencies(const std::vector<StagePlan>& stages, const fs::path& workdir) {
  const fs::path root = fs::absolute(workdir);
  std::vector<std::vector<std::size_t>> deps(stages.size());
  for (std::size_t i = 0; i < stages.size(); ++i) {
    std::vector<std::string> refs;
    for (const auto& in : stages[i].inputs) refs.push_back(fs::absolute(in).string());
    if (!stages[i].link_from.empty()) refs.push_back(fs::absolute(stages[i].link_from).string());
    for (const auto& c : stages[i].commands) refs.insert(refs.end(), c.args.begin(), c.args.end());
    for (std::size_t j = 0; j < i; ++j) {
      const std::string folder = (root / stages[j].name).string();
      if (std::any_of(refs.begin(), refs.end(), [&](const std::string& r) { return mentions(r, folder); }))
        deps[i].push_back(j);
    }
  }
  return deps;
}

std::vector<std::vector<std::size_t>> task_dependencies(const StagePlan& stage) {
  const std::size_t n = stage.commands.size();
  std::vector<std::vector<std::string>> paths(n);
  for (std::size_t i = 0; i < n; ++i) paths[i] = out_paths(stage.commands[i]);
  std::vector<std::vector<std::size_t>> deps(n);
  for (std::size_t k = 0; k < n; ++k)
    for (std::size_t j = 0; j < k; ++j) {
      const bool overlaps = std::any_of(paths[k].begin(), paths[k].end(), [&](const std::string& a) {
        return std::any_of(paths[j].begin(), paths[j].end(),
                           [&](const std::string& b) { return mentions(a, b) || mentions(b, a); });
      });
      if (overlaps) deps[k].push_back(j);
    }
  return deps;
}

std::vector<std::size_t> task_levels(const std::vector<std::vector<std::size_t>>& dependencies) {
  std::vector<std::size_t> level(dependencies.size(), 0);
  for (std::size_t k = 0; k < dependencies.size(); ++k)
    for (const std::size_t j : dependencies[k]) level[k] = std::max(level[k], level[j] + 1);
  return level;
}

}  // namespace texgrid::pipeline
