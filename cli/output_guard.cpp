#include "cli/output_guard.hpp"

#include <fmt/format.h>
#include <fnmatch.h>


namespace texgrid::cli {
namespace {

namespace fs = std::filesystem;

bool same_file(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  return fs::equivalent(a, b, ec) && !ec;  // false when either does not exist
}

/// `p` as a directory entry: absolute, its folder resolved, its own name kept (a symlink stays a link).
fs::path entry_of(const fs::path& p) {
  std::error_code ec;
  fs::path q = fs::absolute(p, ec).lexically_normal();
  if (!q.has_filename()) q = q.parent_path();  // "dir/"
  return fs::weakly_canonical(q.parent_path(), ec) / q.filename();
}

bool inside(const fs::path& p, const fs::path& dir) {
  const fs::path rel = p.lexically_relative(dir);
  return !rel.empty() && *rel.begin() != "..";
}

Error refusal(std::string_view flag, const fs::path& out, const fs::path& input) {
  return BadInput(fmt::format("{} {} would overwrite the input {}; choose another output", flag, out.string(),
                              input.string()));
}

/// The existing entries of `dir` whose name matches the fnmatch pattern `leaf`, or `dir/leaf`.
std::vector<fs::path> candidates(const fs::path& dir, const std::string& leaf) {
  if (leaf.find_first_of("*?[") == std::string::npos) return {dir / leaf};
  std::vector<fs::path> found;
  std::error_code ec;
  for (const auto& e : fs::directory_iterator(dir, ec))
    if (::fnmatch(leaf.c_str(), e.path().filename().c_str(), 0) == 0) found.push_back(e.path());
  return found;
}

/// The first input that lies in `folder` (as a directory entry or resolved), or nullptr.
const fs::path* input_inside(const fs::path& folder, std::span<const fs::path> inputs) {
  for (const auto& input : inputs) {
    std::error_code ec;
    if (fs::exists(input, ec) && (inside(entry_of(input), folder) || inside(fs::weakly_canonical(input, ec), folder)))
      return &input;
  }
  return nullptr;
}

}  // namespace

Status refuse_overwriting_inputs(const fs::path& out, std::span<const fs::path> inputs, std::string_view flag) {
  for (const auto& input : inputs)
    if (same_file(out, input)) return refusal(flag, out, input);
  return {};
}

Status refuse_overwriting_inputs_in(const fs::path& out_dir, std::span<const std::string> written,
                                    std::span<const fs::path> inputs, std::string_view flag) {
  std::error_code ec;
  for (const auto& input : inputs)
    if (!fs::is_directory(input, ec) && same_file(out_dir, input)) return refusal(flag, out_dir, input);
  for (const auto& name : written) {
    if (name.ends_with('/')) {  // a folder the command fills or replaces whole
      const fs::path folder = fs::weakly_canonical(fs::absolute(out_dir, ec) / name, ec);
      if (const fs::path* input = input_inside(folder, inputs)) return refusal(flag, out_dir, *input);
      continue;
    }
    const fs::path rel(name);
    for (const auto& file : candidates(out_dir / rel.parent_path(), rel.filename().string()))
      for (const auto& input : inputs)
        if (same_file(file, input)) return refusal(flag, out_dir, input);
  }
  return {};
}

}  // namespace texgrid::cli
