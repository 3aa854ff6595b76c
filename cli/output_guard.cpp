#include "cli/output_guard.hpp"

#include <fmt/format.h>
#include <fnmatch.h>

#include "formats/grid2d.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_plan.hpp"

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

std::vector<fs::path> map_dir_files(const fs::path& mapdir) {
  std::vector<fs::path> files = {mapdir / pipeline::kMapYaml, mapdir / pipeline::kVoxelsPly};
  if (auto info = pipeline::read_map_info(mapdir))
    for (const auto& name : info->files) files.push_back(mapdir / name);
  return files;
}

std::vector<fs::path> floor_map_files(const fs::path& yaml_or_dir) {
  const fs::path yaml = formats::floor_yaml(yaml_or_dir);
  std::vector<fs::path> files = {yaml};
  if (auto image = formats::map_server_image(yaml)) files.push_back(*image);  // unreadable: the map reader reports it
  return files;
}

std::vector<fs::path> scan_set_files(const fs::path& yaml, const formats::ScanSet& set) {
  std::vector<fs::path> files = {yaml};
  for (const auto& scan : set.scans) files.push_back(set.resolve(scan));
  return files;
}

std::vector<fs::path> pipeline_input_files(const pipeline::PipelineSpec& spec) {
  std::vector<fs::path> files = {spec.source, spec.robot, spec.rgbd};
  if (spec.simulate) files.push_back(spec.simulate->world);
  if (!spec.scans.empty()) {
    auto set = formats::read_scan_set(spec.scans);
    const auto scans = set ? scan_set_files(spec.scans, *set) : std::vector<fs::path>{spec.scans};
    files.insert(files.end(), scans.begin(), scans.end());
  }
  return files;
}

std::vector<std::string> pipeline_written(const std::vector<pipeline::StagePlan>& stages) {
  std::vector<std::string> written;
  for (const auto& stage : stages) written.insert(written.end(), {stage.name + "/", "." + stage.name + ".partial/"});
  return written;
}

}  // namespace texgrid::cli
