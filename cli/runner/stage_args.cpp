#include "cli/runner/stage_args.hpp"

#include <fmt/format.h>

namespace texgrid::pipeline {
namespace fs = std::filesystem;

namespace {

void append(std::vector<std::string>& to, std::initializer_list<std::string> from) { to.insert(to.end(), from); }

template <class T>
void option_unless_default(std::vector<std::string>& args, const char* flag, const T& value, const T& fallback) {
  if (value != fallback) append(args, {flag, fmt::format("{}", value)});
}

}  // namespace

std::vector<std::string> simulate_args(const SimulateSpec& sim, const std::string& out) {
  return {"simulate", sim.world.string(), "-o", out, "--seed", std::to_string(sim.seed), "--preset", sim.preset};
}

std::vector<std::string> register_args(const cli::RegisterOptions& o) {
  const cli::RegisterOptions d;
  std::vector<std::string> args = {"register", o.scans, "-o", o.out, "--method", o.method};
  if (!o.targets.empty()) append(args, {"--targets", o.targets});
  if (o.targets_only) args.push_back("--targets-only");
  if (o.allow_partial) args.push_back("--allow-partial");
  if (o.ignore_poses) args.push_back("--ignore-poses");
  if (o.upright) args.push_back("--upright");
  if (o.strict) args.push_back("--strict");
  option_unless_default(args, "--voxel", o.voxel_m, d.voxel_m);
  option_unless_default(args, "--graph-partners", o.graph_partners, d.graph_partners);
  option_unless_default(args, "--source-points", o.source_points, d.source_points);
  if (o.grow) args.push_back("--grow");
  if (!o.pairs.empty()) append(args, {"--pairs", o.pairs});
  if (!o.grown.empty()) append(args, {"--grown", o.grown});
  if (!o.solve.empty()) {
    args.push_back("--solve");
    args.insert(args.end(), o.solve.begin(), o.solve.end());
  }
  if (o.level) args.push_back("--level");
  return args;
}

std::vector<std::string> build_args(const GridConfig& grid, const std::string& backend, const fs::path& scans,
                                    const std::string& out) {
  std::vector<std::string> args = {"build", scans.string(), "-o", out, "--backend", backend,
                                   "--resolution", fmt::format("{}", grid.resolution)};
  if (grid.max_range > 0.0) append(args, {"--max-range", fmt::format("{}", grid.max_range)});
  return args;
}

std::vector<std::string> floor_args(const cli::FloorOptions& o) {
  const pipeline::FloorConfig d;
  const auto& f = o.floor;
  std::vector<std::string> args = {"floor", o.map_dir};
  if (o.band_by_hand) append(args, {"--z-min", fmt::format("{}", f.z_min), "--z-max", fmt::format("{}", f.z_max)});
  if (f.floor_z) append(args, {"--floor-z", fmt::format("{}", *f.floor_z)});
  if (f.resolution) append(args, {"--resolution", fmt::format("{}", *f.resolution)});
  option_unless_default(args, "--local-floor-rise", f.local_floor.max_rise_m, d.local_floor.max_rise_m);
  option_unless_default(args, "--spill-sigmas", f.spill_sigmas, d.spill_sigmas);
  option_unless_default(args, "--close-gap", f.close_gap_m, d.close_gap_m);
  option_unless_default(args, "--fill-gap", f.fill_free_gap_m, d.fill_free_gap_m);
  if (o.storey) append(args, {"--storey", std::to_string(*o.storey)});
  if (f.slice_z) append(args, {"--slice-z", fmt::format("{}", *f.slice_z)});
  return args;
}

std::vector<std::string> mesh_args(const fs::path& map, const std::string& out, const std::string& style) {
  return {"mesh", map.string(), "-o", out, "--style", style};
}

std::vector<std::string> localize_args(const LocalizeRunArgs& run) {
  static const localize::LocalizerConfig kDefaultConfig;
  static const localize::SensorConfig kDefaultModels;
  const auto& c = run.config ? *run.config : kDefaultConfig;
  const auto& m = run.models ? *run.models : kDefaultModels;
  const auto& dc = kDefaultConfig;
  const auto& dm = kDefaultModels;
  std::vector<std::string> args = {"localize", run.map.string(), run.robot.string(), "--sensor",
                                   localize::sensor_kind_name(run.sensor)};
  const auto& count = c.filter.particles;
  // left unset, the count is not passed: `texgrid localize` then keeps its KLD bounds
  if (count.initial) append(args, {"--particles", std::to_string(*count.initial)});
  append(args, {"--seed", std::to_string(run.seed)});
  if (!run.plots) args.push_back("--no-plots");
  append(args, {"-o", run.out});
  if (run.storey) append(args, {"--storey", std::to_string(*run.storey)});
  if (c.global) args.push_back("--global");
  option_unless_default(args, "--min-particles", count.min, dc.filter.particles.min);
  if (count.max) append(args, {"--max-particles", std::to_string(*count.max)});
  if (!c.filter.kld.enabled) args.push_back("--no-kld");
  if (!c.filter.recovery.enabled) args.push_back("--no-recovery");
  if (c.global_candidates) append(args, {"--global-candidates", std::to_string(*c.global_candidates)});
  option_unless_default(args, "--update-min-d", c.update_min_translation, dc.update_min_translation);
  option_unless_default(args, "--update-min-a", c.update_min_rotation, dc.update_min_rotation);
  option_unless_default(args, "--max-scans", c.max_scans, dc.max_scans);
  option_unless_default(args, "--threads", c.filter.threads, dc.filter.threads);
  if (m.laser_model != dm.laser_model) append(args, {"--model", localize::laser_model_name(m.laser_model)});
  option_unless_default(args, "--beams", m.laser.beams, dm.laser.beams);
  option_unless_default(args, "--max-range", m.laser.max_range, dm.laser.max_range);
  option_unless_default(args, "--camera-ess", m.camera.score.target_ess_fraction, dm.camera.score.target_ess_fraction);
  option_unless_default(args, "--floorline-scale", m.floorline.likelihood_scale, dm.floorline.likelihood_scale);
  option_unless_default(args, "--floorline-z-rand", m.floorline.z_rand, dm.floorline.z_rand);
  return args;
}

}  // namespace texgrid::pipeline
