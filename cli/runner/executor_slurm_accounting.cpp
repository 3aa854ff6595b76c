#include "cli/runner/executor_slurm_accounting.hpp"

#include <charconv>
#include <sstream>

namespace texgrid::pipeline {

namespace {

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (std::size_t pos; (pos = line.find(sep, start)) != std::string::npos; start = pos + 1)
    parts.push_back(line.substr(start, pos - start));
  parts.push_back(line.substr(start));
  return parts;
}

std::optional<int> to_int(const std::string& text) {
  int value = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
  if (ec != std::errc() || end != text.data() + text.size()) return std::nullopt;
  return value;
}

std::string trimmed(std::string s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ')) s.pop_back();
  return s;
}

}  // namespace

std::vector<SlurmTaskState> parse_sacct(const std::string& output) {
  std::vector<SlurmTaskState> states;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const auto fields = split(trimmed(line), '|');
    if (fields.size() < 3 || fields[0].empty() || fields[0].find('.') != std::string::npos) continue;
    SlurmTaskState s;
    const auto underscore = fields[0].find('_');
    s.job_id = fields[0].substr(0, underscore);
    if (!to_int(s.job_id)) continue;
    if (underscore != std::string::npos) {
      const auto index = to_int(fields[0].substr(underscore + 1));  // "[2-5]" (pending) stays none
      if (index && *index >= 0) s.array_task = static_cast<std::size_t>(*index);
    }
    s.state = fields[1].substr(0, fields[1].find(' '));
    const auto codes = split(fields[2], ':');
    s.exit_code = to_int(codes[0]).value_or(0);
    if (codes.size() > 1) s.signal = to_int(codes[1]).value_or(0);
    states.push_back(std::move(s));
  }
  return states;
}

std::set<std::string> parse_squeue_active(const std::string& output) {
  std::set<std::string> active;
  std::istringstream in(output);
  for (std::string line; std::getline(in, line);) {
    const auto fields = split(trimmed(line), '|');
    if (fields.empty() || !to_int(fields[0])) continue;
    active.insert(fields[0]);
  }
  return active;
}

}  // namespace texgrid::pipeline
