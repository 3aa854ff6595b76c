#include "pipeline/grid/map_dir.hpp"

#include <fmt/format.h>
#include <yaml-cpp/yaml.h>

#include <fstream>

#include "formats/atomic_file.hpp"
#include "formats/cloud_io.hpp"
#include "formats/file_digest.hpp"
#include "formats/yaml_fields.hpp"

namespace texgrid::pipeline {

Result<std::string> fnv1a64_file(const std::filesystem::path& path) {
  auto digest = formats::fnv1a64_of_file(path);
  if (!digest) return digest.error();
  return formats::digest_hex(*digest);
}

formats::ColorCloud voxel_centres(const FrozenGrid& grid) {
  formats::ColorCloud cloud;
  cloud.points.reserve(grid.occupied().size());
  cloud.colors.reserve(grid.occupied().size());
  for (const OccupiedVoxel& v : grid.occupied()) {
    cloud.points.push_back(grid.center(v.key).cast<float>());
    cloud.colors.push_back(v.mean_color().value_or(formats::Rgb{128, 128, 128}));
  }
  return cloud;
}

namespace {

void emit_map_yaml(YAML::Emitter& out, const TexturedGrid& grid, const FrozenGrid& frozen,
                   const std::vector<MapInput>& inputs) {
  const GridConfig& c = grid.config();
  const GridBounds b = frozen.bounds();
  out << YAML::BeginMap;
  out << YAML::Key << "backend" << YAML::Value << to_string(grid.backend());
  out << YAML::Key << "resolution" << YAML::Value << c.resolution;
  out << YAML::Key << "max_range" << YAML::Value << c.max_range;
  out << YAML::Key << "bounds" << YAML::Value << YAML::BeginMap << YAML::Key << "min" << YAML::Value << YAML::Flow
      << std::vector<double>{b.min.x(), b.min.y(), b.min.z()} << YAML::Key << "max" << YAML::Value << YAML::Flow
      << std::vector<double>{b.max.x(), b.max.y(), b.max.z()} << YAML::EndMap;
  out << YAML::Key << "occupancy" << YAML::Value << YAML::BeginMap;
  out << YAML::Key << "prob_hit" << YAML::Value << c.prob_hit << YAML::Key << "prob_miss" << YAML::Value << c.prob_miss;
  out << YAML::Key << "clamp_min" << YAML::Value << c.clamp_min << YAML::Key << "clamp_max" << YAML::Value << c.clamp_max;
  out << YAML::Key << "occupied_threshold" << YAML::Value << c.occupied_threshold;
  out << YAML::Key << "face_min_cosine" << YAML::Value << c.face_min_cosine << YAML::EndMap;
  out << YAML::Key << "voxels" << YAML::Value << YAML::BeginMap << YAML::Key << "occupied" << YAML::Value
      << frozen.occupied().size() << YAML::Key << "free" << YAML::Value << frozen.free().size() << YAML::Key
      << "colored" << YAML::Value << frozen.colored_count() << YAML::EndMap;
  out << YAML::Key << "files" << YAML::Value << YAML::BeginMap << YAML::Key << "grid" << YAML::Value << YAML::Flow
      << grid.file_names() << YAML::Key << "points" << YAML::Value << kVoxelsPly << YAML::EndMap;
  out << YAML::Key << "inputs" << YAML::Value << YAML::BeginSeq;
  for (const MapInput& in : inputs) {
    out << YAML::Flow << YAML::BeginMap << YAML::Key << "path" << YAML::Value << in.path.string() << YAML::Key
        << "fnv1a64" << YAML::Value << in.fnv1a64 << YAML::EndMap;
  }
  out << YAML::EndSeq << YAML::EndMap;
}

void read_counts_and_inputs(const YAML::Node& root, MapInfo& info) {
  const YAML::Node voxels = root["voxels"];
  if (voxels.IsMap()) {
    info.occupied = voxels["occupied"].as<std::size_t>(0);
    info.free = voxels["free"].as<std::size_t>(0);
    info.colored = voxels["colored"].as<std::size_t>(0);
  }
  for (const auto& in : root["inputs"]) {
    info.inputs.push_back({in["path"].as<std::string>(""), in["fnv1a64"].as<std::string>("")});
  }
}

}  // namespace

Status write_map(const std::filesystem::path& mapdir, const TexturedGrid& grid, const FrozenGrid& frozen,
                 const std::vector<MapInput>& inputs) {
  std::error_code ec;
  std::filesystem::create_directories(mapdir, ec);
  if (ec) return BadInput(mapdir.string() + ": cannot create folder: " + ec.message());
  if (Status s = grid.save(mapdir); !s.ok()) return s;
  if (Status s = formats::write_cloud(mapdir / kVoxelsPly, voxel_centres(frozen)); !s.ok()) return s;
  YAML::Emitter out;
  out.SetDoublePrecision(15);  // 0.05, not 0.050000000000000003
  emit_map_yaml(out, grid, frozen, inputs);
  return formats::write_file_atomic(mapdir / kMapYaml, [&](std::ostream& os) -> Status {
    os << "# texgrid map (design.md): backend files + voxels.ply, built from the inputs below\n"
       << out.c_str() << "\n";
    return {};
  });
}

Result<MapInfo> read_map_info(const std::filesystem::path& mapdir) {
  const auto path = mapdir / kMapYaml;
  auto root = formats::yaml::load_file(path);
  if (!root) return root.error();
  const std::string where = path.string();
  MapInfo info;
  std::string backend;
  GridConfig& c = info.config;
  for (const Status& s : {formats::yaml::read_field(*root, "backend", backend, where),
                          formats::yaml::read_field(*root, "resolution", c.resolution, where),
                          formats::yaml::read_field(*root, "max_range", c.max_range, where, true)}) {
    if (!s.ok()) return s.error();
  }
  auto parsed = parse_backend(backend);
  if (!parsed) return BadInput(where + ": " + parsed.error().message);
  info.backend = *parsed;
  if (!(c.resolution > 0.0)) return BadInput(where + ": field 'resolution' must be positive");
  const YAML::Node occ = (*root)["occupancy"];
  for (const Status& s : {formats::yaml::read_field(occ, "prob_hit", c.prob_hit, where + ": occupancy"),
                          formats::yaml::read_field(occ, "prob_miss", c.prob_miss, where + ": occupancy"),
                          formats::yaml::read_field(occ, "clamp_min", c.clamp_min, where + ": occupancy"),
                          formats::yaml::read_field(occ, "clamp_max", c.clamp_max, where + ": occupancy"),
                          formats::yaml::read_field(occ, "occupied_threshold", c.occupied_threshold,
                                                    where + ": occupancy"),
                          formats::yaml::read_field(occ, "face_min_cosine", c.face_min_cosine,
                                                    where + ": occupancy", true)}) {
    if (!s.ok()) return s.error();
  }
  const YAML::Node files = (*root)["files"];
  if (!files.IsMap() || !files["grid"].IsSequence() || files["grid"].size() == 0) {
    return BadInput(where + ": field 'files.grid' must be a non-empty list of file names");
  }
  try {
    for (const auto& f : files["grid"]) info.files.push_back(f.as<std::string>());
    read_counts_and_inputs(*root, info);
  } catch (const YAML::Exception& e) {
    return BadInput(where + ": " + e.what());
  }
  return info;
}


Result<FrozenGrid> load_map(const std::filesystem::path& mapdir) {
  auto info = read_map_info(mapdir);
  if (!info) return info.error();
  auto grid = load_grid_file(info->backend, mapdir / info->files.front(), info->config);
  if (grid && grid->occupied().size() != info->occupied) {
    return BadInput(fmt::format("{}: map.yaml says {} occupied voxels, {} has {}", mapdir.string(), info->occupied,
                                info->files.front(), grid->occupied().size()));
  }
  return grid;
}

}  // namespace texgrid::pipeline
