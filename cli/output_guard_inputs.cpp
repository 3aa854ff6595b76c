// The files each artefact's readers read (output_guard.hpp), apart from the checks themselves so that
// a command that only checks plain files (convert) links no map, scan-set or pipeline code.
#include "cli/output_guard.hpp"

#include "formats/grid2d.hpp"
#include "formats/scan_set.hpp"
#include "pipeline/grid/map_dir.hpp"
#include "cli/runner/pipeline_spec.hpp"
#include "cli/runner/stage_plan.hpp"

namespace texgrid::cli {

namespace fs = std::filesystem;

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
