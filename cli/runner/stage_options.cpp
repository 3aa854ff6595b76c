#include "cli/runner/stage_options.hpp"

#include <algorithm>

namespace texgrid::pipeline {
namespace fs = std::filesystem;
using spec_detail::field_error;
using spec_detail::get;
using spec_detail::read_field;

namespace {

const std::vector<std::string_view> kLocalizeOptions = {
    "min_particles", "max_particles", "kld", "recovery", "global_candidates", "update_min_d", "update_min_a", "max_scans",
    "threads", "model", "beams", "max_range", "camera_ess", "floorline_scale", "floorline_z_rand"};

std::vector<std::string_view> with_localize_options(std::vector<std::string_view> keys) {
  keys.insert(keys.end(), kLocalizeOptions.begin(), kLocalizeOptions.end());
  return keys;
}

/// A count that must be at least `min`: read as a signed number so that -1 is refused, not wrapped.
template <class T>
Status read_count(const fs::path& file, const YAML::Node& node, const std::string& key, T& value, long long min) {
  long long n = static_cast<long long>(value);
  if (auto st = read_field(file, node, key, n); !st) return st;
  if (n < min) return field_error(file, node[key], fmt::format("field '{}' must be at least {}", key, min));
  value = static_cast<T>(n);
  return {};
}

}  // namespace

namespace spec_detail {

Status known_fields(const fs::path& file, const YAML::Node& node, std::string_view block,
                    const std::vector<std::string_view>& known) {
  if (!node.IsMap()) return {};
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.as<std::string>("");
    if (std::find(known.begin(), known.end(), key) != known.end()) continue;
    std::string names;
    for (const auto k : known) names += (names.empty() ? "" : ", ") + std::string(k);
    return field_error(file, it->first, fmt::format("{}: unknown field '{}' (known: {})", block, key, names));
  }
  return {};
}

}  // namespace spec_detail

std::vector<std::string_view> register_fields() {
  return {"method", "level", "voxel", "graph_partners", "source_points", "allow_partial", "ignore_poses", "upright", "strict",
          "tasks", "args"};
}

std::vector<std::string_view> floor_fields() {
  return {"z_min", "z_max", "floor_z", "resolution", "slice_z", "local_floor_rise", "spill_sigmas", "close_gap", "fill_gap",
          "storey", "args"};
}

std::vector<std::string_view> localize_run_fields() {
  return with_localize_options({"sensor", "particles", "global", "seed", "name", "args"});
}

std::vector<std::string_view> sweep_fields() {
  return with_localize_options({"sensors", "reference", "particles", "seeds", "args"});
}

Status read_register_options(const fs::path& file, const YAML::Node& node, cli::RegisterOptions& o) {
  if (auto st = read_field(file, node, "method", o.method); !st) return st;
  if (!parse_registration_method(o.method))
    return field_error(file, node["method"], fmt::format("register: 'method' must be gicp, ndt or icp, not '{}'", o.method));
  std::string level = o.level ? "auto" : "off";
  if (auto st = read_field(file, node, "level", level); !st) return st;
  if (level != "auto" && level != "off")
    return field_error(file, node["level"], fmt::format("register: 'level' must be auto or off, not '{}'", level));
  o.level = level == "auto";
  if (auto st = read_field(file, node, "voxel", o.voxel_m); !st) return st;
  if (!(o.voxel_m > 0.0)) return field_error(file, node["voxel"], "register: 'voxel' must be positive");
  if (auto st = read_count(file, node, "graph_partners", o.graph_partners, 0); !st) return st;
  if (auto st = read_count(file, node, "source_points", o.source_points, 0); !st) return st;
  for (const auto& [key, flag] : {std::pair<const char*, bool*>{"allow_partial", &o.allow_partial},
                                  {"ignore_poses", &o.ignore_poses}, {"upright", &o.upright}, {"strict", &o.strict}})
    if (auto st = read_field(file, node, key, *flag); !st) return st;
  return {};
}

Status read_floor_options(const fs::path& file, const YAML::Node& node, cli::FloorOptions& o) {
  auto& f = o.floor;
  for (const auto& [key, value] : {std::pair<const char*, double*>{"z_min", &f.z_min}, {"z_max", &f.z_max},
                                   {"local_floor_rise", &f.local_floor.max_rise_m}, {"spill_sigmas", &f.spill_sigmas},
                                   {"close_gap", &f.close_gap_m}, {"fill_gap", &f.fill_free_gap_m}})
    if (auto st = read_field(file, node, key, *value); !st) return st;
  if (!(f.z_max > f.z_min)) return field_error(file, node, fmt::format("floor: z_max {} must be above z_min {}", f.z_max, f.z_min));
  o.band_by_hand = node["z_min"] || node["z_max"];
  if (const auto z = node["floor_z"]) {
    if (z.IsScalar() && z.Scalar() == "auto") {
      f.floor_z.reset();
    } else {
      if (auto st = read_field(file, node, "floor_z", f.floor_z); !st) return st;
      o.band_by_hand = true;
      o.floor_z = fmt::format("{}", *f.floor_z);
    }
  }
  if (auto st = read_field(file, node, "resolution", f.resolution); !st) return st;
  if (f.resolution && !(*f.resolution > 0.0)) return field_error(file, node["resolution"], "floor: 'resolution' must be positive");
  if (f.resolution) o.log_map.resolution = *f.resolution;
  if (auto st = read_field(file, node, "slice_z", f.slice_z); !st) return st;
  o.slice_z = f.slice_z;
  if (auto st = read_field(file, node, "storey", o.storey); !st) return st;
  if (o.storey && *o.storey < 0) return field_error(file, node["storey"], "floor: 'storey' must be 0 or more");
  return {};
}

Status read_localize_options(const fs::path& file, const YAML::Node& node, localize::LocalizerConfig& config,
                             localize::SensorConfig& models) {
  auto& count = config.filter.particles;
  if (auto st = read_count(file, node, "min_particles", count.min, 1); !st) return st;
  if (node["max_particles"]) {
    std::size_t max = count.max_count();
    if (auto st = read_count(file, node, "max_particles", max, 1); !st) return st;
    count.max = max;
  }
  if (auto st = read_field(file, node, "kld", config.filter.kld.enabled); !st) return st;
  if (auto st = read_field(file, node, "recovery", config.filter.recovery.enabled); !st) return st;
  if (node["global_candidates"]) {
    std::size_t n = 1;
    if (auto st = read_count(file, node, "global_candidates", n, 1); !st) return st;
    config.global_candidates = n;
  }
  if (auto st = read_field(file, node, "update_min_d", config.update_min_translation); !st) return st;
  if (auto st = read_field(file, node, "update_min_a", config.update_min_rotation); !st) return st;
  if (auto st = read_count(file, node, "max_scans", config.max_scans, 0); !st) return st;
  if (auto st = read_count(file, node, "threads", config.filter.threads, 0); !st) return st;
  std::string model = localize::laser_model_name(models.laser_model);
  if (auto st = read_field(file, node, "model", model); !st) return st;
  const auto model_kind = localize::parse_laser_model(model);
  if (!model_kind)
    return field_error(file, node["model"],
                       fmt::format("field 'model': unknown laser model '{}' ({})", model, localize::laser_model_names()));
  models.laser_model = *model_kind;
  if (auto st = read_count(file, node, "beams", models.laser.beams, 1); !st) return st;
  if (auto st = read_field(file, node, "max_range", models.laser.max_range); !st) return st;
  if (models.laser.max_range < 0.0) return field_error(file, node["max_range"], "field 'max_range' must not be negative");
  auto& ess = models.camera.score.target_ess_fraction;
  if (auto st = read_field(file, node, "camera_ess", ess); !st) return st;
  if (!(ess >= 0.01 && ess <= 1.0)) return field_error(file, node["camera_ess"], "field 'camera_ess' must be in 0.01..1");
  if (auto st = read_field(file, node, "floorline_scale", models.floorline.likelihood_scale); !st) return st;
  if (auto st = read_field(file, node, "floorline_z_rand", models.floorline.z_rand); !st) return st;
  return {};
}

}  // namespace texgrid::pipeline
