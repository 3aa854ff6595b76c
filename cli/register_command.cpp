// texgrid register SCANS.yaml -o REGISTERED.yaml [--method gicp|ndt|icp] [--targets T.yaml]
//   [--targets-only] [--allow-partial]: scans aligned into one frame, with a registration report.
//   Scans without a pose (or all, with --ignore-poses) are registered without a guess
//   [--upright] [--strict] (pipeline/register/global/unposed_registration.hpp); a scan placed by
//   targets counts as posed (its pose a prior of the targets' uncertainty). --grow, --pairs I/N and
//   --solve run the same registration as independent tasks (register_pair_tasks.hpp).
#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fmt/ranges.h>
#include <filesystem>
#include <optional>

#include "cli/command.hpp"
#include "cli/command_table.hpp"
#include "cli/output_guard.hpp"
#include "cli/progress.hpp"
#include "cli/register_pair_tasks.hpp"
#include "cli/register_options.hpp"
#include "formats/cloud_io.hpp"
#include "formats/cloud_ops.hpp"
#include "formats/scan_set.hpp"
#include "formats/targets.hpp"
#include "pipeline/register/global/unposed_registration.hpp"
#include "pipeline/register/level_frame.hpp"
#include "pipeline/register/registration.hpp"
#include "pipeline/register/target_align.hpp"

namespace texgrid::cli {
namespace {
namespace fs = std::filesystem;

/// Default uncertainty of a pose from targets ([m], [rad]): their centres are found to millimetres.
constexpr double kTargetSigmaM = 0.05;
constexpr double kTargetSigmaRad = 1.0 * M_PI / 180.0;

/// The scans as registration inputs; `folded` gets each scan's local origin, which
/// read_scan_cloud folded into its pose (registered_set takes it out again).
Result<std::vector<pipeline::ScanInput>> read_scans(const formats::ScanSet& set, bool quiet, std::vector<Eigen::Vector3d>& folded) {
  std::vector<pipeline::ScanInput> inputs;
  for (const auto& entry : set.scans) {
    ProgressBar bar("reading " + entry.id, quiet);
    auto read = formats::read_scan_cloud(set, entry, [&](double f) { bar.update(f); });
    bar.finish();
    if (!read) return read.error();
    if (read->info.dropped_nonfinite > 0)
      spdlog::warn("scan {}: {} non-finite points dropped", entry.id, read->info.dropped_nonfinite);
    inputs.push_back({entry.id, std::move(read->cloud), read->T_world_cloud, entry.sigma_m.value_or(0.0),
                      entry.sigma_deg.value_or(0.0) * M_PI / 180.0});
    folded.push_back(read->folded_origin);
  }
  return inputs;
}

/// The scan whose pose ties the targets to the world: of the scans of known pose with targets, the
/// one whose pose the targets carry to the most other known poses (the first on a tie: a wrong
/// first known pose does not move the frame), or, when no scan's pose is known, the first with
/// targets (its frame becomes the world's).
Result<std::size_t> target_anchor(const formats::ScanSet& set, const std::vector<pipeline::ScanTargets>& targets,
                                  const std::vector<formats::Pose3>& initial, const std::string& targets_path) {
  const auto has = [&](std::size_t k) { return !targets[k].empty(); };
  bool any_known = false;
  std::vector<std::size_t> posed;
  for (std::size_t k = 0; k < targets.size(); ++k) {
    any_known = any_known || set.scans[k].pose_known;
    if (set.scans[k].pose_known && has(k)) posed.push_back(k);
  }
  if (!posed.empty()) return pipeline::consensus_target_anchor(targets, initial, posed);
  if (any_known)
    return BadInput(fmt::format("{}: no scan of known pose has targets: nothing ties them to the scans.yaml frame",
                                targets_path));
  for (std::size_t k = 0; k < targets.size(); ++k)
    if (has(k)) return k;
  return BadInput(fmt::format("{}: names none of the scans", targets_path));
}

/// Initial poses from targets (in scanner coordinates, so each scan's folded origin is taken out
/// and put back); a scan placed by them counts as of known pose (a prior of the targets' sigma,
/// also where scans.yaml gave it no pose). With --targets-only, scans without three shared targets
/// fail, or are dropped from `set`, `inputs` and `folded` with --allow-partial.
Status apply_targets(const RegisterOptions& o, formats::ScanSet& set, std::vector<pipeline::ScanInput>& inputs,
                     std::vector<Eigen::Vector3d>& folded) {
  auto targets_file = formats::read_targets(o.targets);
  if (!targets_file) return targets_file.error();
  std::vector<pipeline::ScanTargets> targets;
  std::vector<formats::Pose3> initial;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    const auto it = targets_file->scans.find(inputs[k].id);
    targets.push_back(it == targets_file->scans.end() ? pipeline::ScanTargets{} : it->second);
    initial.push_back(inputs[k].T_world_scanner * Eigen::Translation3d(-folded[k]));
  }
  const auto anchor = target_anchor(set, targets, initial, o.targets);
  if (!anchor) return anchor.error();
  const auto aligned = pipeline::align_by_targets(targets, initial, *anchor);
  for (std::size_t k = inputs.size(); k-- > 0;) {
    if (aligned.aligned[k]) {
      if (set.scans[k].pose_known && k != *anchor) {
        const formats::Pose3 d = initial[k].inverse() * aligned.T_world_scanner[k];
        const double moved_deg = Eigen::AngleAxisd(d.linear()).angle() * 180.0 / M_PI;
        if (d.translation().norm() >= 0.25 || moved_deg >= 3.0)
          spdlog::warn("scan {}: its pose in {} is {:.2f} m / {:.1f} deg from where the targets put it; the targets' pose is used",
                       inputs[k].id, o.scans, d.translation().norm(), moved_deg);
      }
      inputs[k].T_world_scanner = aligned.T_world_scanner[k] * Eigen::Translation3d(folded[k]);
      set.scans[k].pose_known = true;
      // A pose from targets is known to about their residual: the trust region is that tight
      // unless scans.yaml states otherwise.
      if (inputs[k].sigma_m <= 0.0) inputs[k].sigma_m = std::max(kTargetSigmaM, 3.0 * aligned.rmse_m[k]);
      if (inputs[k].sigma_rad <= 0.0) inputs[k].sigma_rad = kTargetSigmaRad;
      if (k != *anchor)
        spdlog::info("scan {}: aligned on {} targets, rmse {:.4f} m", inputs[k].id, aligned.shared_targets[k],
                     aligned.rmse_m[k]);
      continue;
    }
    const auto why = fmt::format("scan {}: shares fewer than 3 well-spread targets with the aligned scans", inputs[k].id);
    if (!o.targets_only) {
      spdlog::info("{}; {}", why, set.scans[k].pose_known ? "ICP starts from its initial pose" : "registered without a guess");
      continue;
    }
    if (!o.allow_partial) return StageFailed(why + " (--targets-only)");
    spdlog::warn("{}; left out (--allow-partial)", why);
    inputs.erase(inputs.begin() + static_cast<std::ptrdiff_t>(k));
    set.scans.erase(set.scans.begin() + static_cast<std::ptrdiff_t>(k));
    folded.erase(folded.begin() + static_cast<std::ptrdiff_t>(k));
  }
  return {};
}

formats::ScanSet registered_set(const formats::ScanSet& in, const pipeline::RegistrationReport& report,
                                const std::vector<Eigen::Vector3d>& folded, const fs::path& out_path, bool targets_only) {
  formats::ScanSet out;
  out.frame = in.frame;
  out.origin = in.origin;
  const fs::path out_dir = fs::absolute(out_path).parent_path();
  for (std::size_t k = 0; k < in.scans.size(); ++k) {
    if (!report.scans[k].registered) continue;
    formats::ScanEntry e = in.scans[k];
    e.file = fs::proximate(fs::absolute(in.resolve(in.scans[k])), out_dir);
    e.T_world_scanner = report.scans[k].T_world_scanner * Eigen::Translation3d(-folded[k]);
    e.pose_known = true;
    out.scans.push_back(e);
  }
  out.registration = pipeline::to_registration_block(report);
  if (targets_only) out.registration->method = "targets";
  for (const auto& s : report.scans)
    if (!s.registered) out.registration->left_out.push_back(s.id + ": " + s.failure);
  return out;
}

/// Registration without (all) initial poses; the tried pairs go to `candidates`. With
/// --ignore-poses and every pose given, the poses' verticals level the scans (an upright search).
Result<pipeline::RegistrationReport> register_unposed(const RegisterOptions& o, const formats::ScanSet& set,
                                                      const std::vector<pipeline::ScanInput>& inputs,
                                                      const pipeline::RegistrationConfig& config, bool quiet,
                                                      std::vector<formats::CandidatePairRegistration>& candidates) {
  std::vector<std::optional<formats::Pose3>> known;
  for (std::size_t k = 0; k < inputs.size(); ++k)
    known.push_back(set.scans[k].pose_known && !o.ignore_poses ? std::optional(inputs[k].T_world_scanner) : std::nullopt);
  pipeline::global::UnposedConfig unposed;
  unposed.features.upright = o.upright;
  std::vector<Eigen::Matrix3d> levelling;
  if (std::all_of(set.scans.begin(), set.scans.end(), [](const auto& e) { return e.pose_known; }))
    for (const auto& in : inputs) levelling.push_back(pipeline::global::levelling_of(in.T_world_scanner));
  ProgressBar bar(fmt::format("registering {} scans without initial poses", inputs.size()), quiet);
  auto result = pipeline::global::register_without_poses(inputs, known, config, unposed, [&](double f) { bar.update(f); },
                                                         levelling);
  bar.finish();
  if (!result) return result.error();
  for (const auto& p : result->candidates) {
    candidates.push_back({inputs[p.source].id, inputs[p.target].id, p.estimate.matches, p.estimate.inliers,
                          p.refined.fitness, p.refined.overlap, p.kept, p.why});
    spdlog::info("pair {} -> {}: {} matches, {} inliers, fitness {:.3f}, overlap {:.3f}: {}", inputs[p.source].id,
                 inputs[p.target].id, p.estimate.matches, p.estimate.inliers, p.refined.fitness, p.refined.overlap,
                 p.kept ? "kept" : "dropped (" + p.why + ")");
  }
  return std::move(result->registration);
}

/// --level: the registered map rotated so that its floor is z = 0 (level_frame.hpp), every pose
/// moved with it and the transform recorded in `out.level`.
Status level_scan_set(formats::ScanSet& out, const std::vector<pipeline::ScanInput>& inputs,
                      const pipeline::RegistrationReport& report, const std::vector<Eigen::Vector3d>& folded) {
  const pipeline::LevelConfig config;
  formats::ColorCloud map;
  std::vector<formats::Pose3> sensors;
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    if (!report.scans[k].registered) continue;
    const auto thin = formats::transformed(formats::voxel_downsample(inputs[k].cloud, config.voxel_m),
                                           report.scans[k].T_world_scanner);
    map.points.insert(map.points.end(), thin.points.begin(), thin.points.end());
    sensors.push_back(report.scans[k].T_world_scanner * Eigen::Translation3d(-folded[k]));  // the scanner itself
  }
  const auto level = pipeline::find_level_frame(map, sensors, config);
  if (level.source == "none") return StageFailed("--level: no floor and no sensor pose to level the map on");
  spdlog::info("level: {} ({} points), up ({:.3f}, {:.3f}, {:.3f}) was {:.1f} deg from z", level.source,
               level.floor_points, level.up_world.x(), level.up_world.y(), level.up_world.z(),
               level.tilt_rad * 180.0 / M_PI);
  if (level.source != "floor plane") spdlog::warn("level: no floor plane found; levelled on the sensors' mean up-vector");
  for (auto& e : out.scans) e.T_world_scanner = level.T_levelled_world * e.T_world_scanner;
  out.level = formats::LevelRecord{level.T_levelled_world, level.source, level.tilt_rad * 180.0 / M_PI};
  return {};
}

int run_register(const RegisterOptions& o, const GlobalOptions& global) {
  const auto method = pipeline::parse_registration_method(o.method);
  if (!method) return report({ErrorCode::kUsage, fmt::format("--method: '{}' is not gicp, ndt or icp", o.method)});
  auto set = formats::read_scan_set(o.scans);
  if (!set) return report(set.error());
  const auto as_task = register_task_mode(o);
  if (!as_task) return report(as_task.error());
  if (o.ignore_poses && !o.targets.empty())
    return report({ErrorCode::kUsage, "--targets and --ignore-poses: targets give poses, --ignore-poses discards them"});
  std::vector<fs::path> read_files = scan_set_files(o.scans, *set);
  if (!o.targets.empty()) read_files.push_back(o.targets);
  if (!o.grown.empty()) read_files.push_back(o.grown);
  read_files.insert(read_files.end(), o.solve.begin(), o.solve.end());
  if (auto st = refuse_overwriting_inputs(o.out, read_files); !st) return report(st);
  std::vector<Eigen::Vector3d> folded;
  auto inputs = read_scans(*set, global.quiet, folded);
  if (!inputs) return report(inputs.error());
  if (!o.targets.empty())
    if (auto st = apply_targets(o, *set, *inputs, folded); !st) return report(st);
  const bool unposed = o.ignore_poses || std::any_of(set->scans.begin(), set->scans.end(), [](const auto& e) { return !e.pose_known; });
  pipeline::RegistrationConfig config;
  config.pair.method = *method;
  config.preprocess.voxel_m = o.voxel_m;
  config.map_voxel_m = o.voxel_m;
  config.pair.levels_m = {8.0 * o.voxel_m, 2.0 * o.voxel_m, o.voxel_m};  // 0.4 -> 0.1 -> 0.05 m by default
  config.allow_partial = o.allow_partial;
  config.graph_partners = o.graph_partners;
  config.pair.max_source_points = o.source_points;
  config.refine = !o.targets_only;
  std::vector<formats::CandidatePairRegistration> candidates;
  Result<pipeline::RegistrationReport> result = pipeline::RegistrationReport{};
  if (*as_task && unposed) return report({ErrorCode::kUsage, "--grow, --pairs, --solve: every scan needs a pose"});
  if (*as_task && o.solve.empty()) return run_register_task(o, *inputs, config, global.quiet);
  if (*as_task) {
    result = solve_from_pair_files(o, *inputs, config);
  } else if (unposed) {
    result = register_unposed(o, *set, *inputs, config, global.quiet, candidates);
  } else {
    ProgressBar bar(fmt::format("registering {} scans ({})", inputs->size(), o.method), global.quiet);
    result = pipeline::register_scans(*inputs, config, [&](double f) { bar.update(f); });
    bar.finish();
  }
  if (!result) return report(result.error());
  for (const auto& s : result->scans) {
    if (!s.registered) spdlog::warn("scan {} left out: {}", s.id, s.failure);
    else spdlog::info("scan {}: fitness {:.3f}, rmse {:.4f} m", s.id, s.final_fitness, s.final_rmse_m);
  }
  std::error_code ec;
  if (const fs::path parent = fs::absolute(o.out).parent_path(); !fs::exists(parent, ec))
    if (fs::create_directories(parent, ec); ec)
      return report(BadInput(fmt::format("{}: cannot create: {}", parent.string(), ec.message())));
  auto out_set = registered_set(*set, *result, folded, o.out, o.targets_only);
  out_set.registration->candidate_pairs = std::move(candidates);
  if (o.level)
    if (auto st = level_scan_set(out_set, *inputs, *result, folded); !st) return report(st);
  if (auto st = formats::write_scan_set(o.out, out_set); !st) return report(st);
  spdlog::info("wrote {}", o.out);
  if (!o.strict) return 0;
  const auto left_out = out_set.registration->left_out.size();
  if (left_out > 0)
    return report(StageFailed(fmt::format("{} of {} scans left out (--strict); {} lists them", left_out,
                                          result->scans.size(), o.out)));
  std::vector<std::string> suspect;
  for (const auto& s : result->scans)
    if (s.registered && s.suspect) suspect.push_back(s.id);
  if (!suspect.empty())
    return report(StageFailed(fmt::format("{} suspect scan(s) (--strict): {} (see their suspect_reason in {})",
                                          suspect.size(), fmt::join(suspect, ", "), o.out)));
  return 0;
}

}  // namespace

Command add_register_command(CLI::App& app, const GlobalOptions& global) {
  auto* sub = app.add_subcommand("register", describe_command("register"));
  auto o = std::make_shared<RegisterOptions>();
  add_register_options(*sub, *o);
  return {sub, [o, &global] { return run_register(*o, global); }};
}

}  // namespace texgrid::cli
