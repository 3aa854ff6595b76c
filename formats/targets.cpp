#include "formats/targets.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include "formats/yaml_fields.hpp"

namespace texgrid::formats {

Result<TargetSet> read_targets(const std::filesystem::path& path) {
  auto root = yaml::load_file(path);
  if (!root) return root.error();
  const std::string file = path.string();
  const YAML::Node scans = (*root)["scans"];
  if (!scans.IsDefined() || !scans.IsMap())
    return BadInput(fmt::format("{} ({}): expected a mapping 'scans: {{scan_id: {{target: [x, y, z]}}}}'", file,
                                yaml::line_of(*root)));
  TargetSet set;
  for (const auto& scan : scans) {
    const auto id_text = yaml::key_text(scan.first, file);
    if (!id_text) return id_text.error();
    const std::string& id = *id_text;
    if (!scan.second.IsMap())
      return BadInput(fmt::format("{}: scan '{}' ({}): expected a mapping of target name -> [x, y, z]", file, id,
                                  yaml::line_of(scan.second)));
    auto& targets = set.scans[id];
    for (const auto& target : scan.second) {
      const auto name_text = yaml::key_text(target.first, fmt::format("{}: scan '{}'", file, id));
      if (!name_text) return name_text.error();
      const std::string& name = *name_text;
      YAML::Node holder;
      holder["xyz"] = target.second;
      double xyz[3];
      if (auto st = yaml::read_numbers(holder, "xyz", xyz, fmt::format("{}: scan '{}' target '{}' ({})", file, id, name,
                                                                       yaml::line_of(target.second)));
          !st)
        return st.error();
      targets[name] = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    }
  }
  return set;
}

}  // namespace texgrid::formats
