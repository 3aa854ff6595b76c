// register_without_poses (unposed_registration.hpp).
#include "pipeline/register/global/unposed_registration.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <tbb/parallel_for.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <set>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/color_agreement.hpp"
#include "pipeline/register/global/pair_graph.hpp"

namespace texgrid::pipeline::global {
namespace {

using formats::Pose3;

/// The median of the scans' feature voxels: one scale for every scan, so that features compare;
/// never finer than the clouds were preprocessed to (`floor_m`).
double site_voxel(const std::vector<formats::ColorCloud>& clouds, const std::vector<bool>& usable,
                  const GlobalPairConfig& config, double floor_m) {
  if (config.voxel_m > 0.0) return config.voxel_m;
  std::vector<double> v(clouds.size(), 0.0);
  tbb::parallel_for(std::size_t{0}, clouds.size(), [&](std::size_t k) {
    if (usable[k]) v[k] = std::max(floor_m, feature_voxel(clouds[k], config.target_points));
  });
  std::vector<double> used;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (usable[k]) used.push_back(v[k]);
  if (used.empty()) return 0.0;
  std::sort(used.begin(), used.end());
  return used[used.size() / 2];
}

/// Every pair of usable scans, or for more than all_pairs_up_to of them the Scan Context shortlist
/// and every pair of known poses.
std::vector<std::pair<std::size_t, std::size_t>> candidate_pairs(const std::vector<formats::ColorCloud>& clouds,
                                                                 const std::vector<bool>& usable,
                                                                 const std::vector<std::optional<Pose3>>& known,
                                                                 const UnposedConfig& config) {
  std::vector<std::size_t> used;
  for (std::size_t k = 0; k < clouds.size(); ++k)
    if (usable[k]) used.push_back(k);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  if (used.size() <= config.all_pairs_up_to) {
    for (std::size_t a = 0; a < used.size(); ++a)
      for (std::size_t b = a + 1; b < used.size(); ++b) out.emplace_back(used[a], used[b]);
    return out;
  }
  std::vector<ScanContext> contexts(used.size());
  tbb::parallel_for(std::size_t{0}, used.size(),
                    [&](std::size_t u) { contexts[u] = scan_context(clouds[used[u]].points, config.shortlist); });
  std::set<std::pair<std::size_t, std::size_t>> chosen;
  for (const auto& [a, b] : shortlist_pairs(contexts, config.shortlist_partners)) chosen.insert({used[a], used[b]});
  for (std::size_t a = 0; a < used.size(); ++a)
    for (std::size_t b = a + 1; b < used.size(); ++b)
      if (known[used[a]] && known[used[b]]) chosen.insert({used[a], used[b]});
  spdlog::info("registration without poses: {} scans, {} candidate pairs from the Scan Context shortlist", used.size(),
               chosen.size());
  return {chosen.begin(), chosen.end()};
}

/// Drops the refined pairs whose color disagrees far more than the site's pairs do (UnposedConfig::color_factor).
void drop_color_disagreeing(std::vector<CandidatePair>& candidates, const std::vector<formats::ColorCloud>& pre,
                            const PairConfig& pair, const UnposedConfig& unposed) {
  if (unposed.color_factor <= 0.0) return;
  const double voxel_m = pair.levels_m.empty() ? 0.05 : pair.levels_m[finest_level_index(pair)];
  std::vector<double> d(candidates.size(), -1.0);
  tbb::parallel_for(std::size_t{0}, candidates.size(), [&](std::size_t c) {
    const auto& p = candidates[c];
    if (!p.refined.ok()) return;
    d[c] = color_disagreement(pre[p.target], pre[p.source], p.refined.T_target_source, pair.inlier_factor * voxel_m,
                              source_stride(pre[p.source].size(), pair));
  });
  std::vector<double> measured;
  for (const double v : d)
    if (v >= 0.0) measured.push_back(v);
  if (measured.size() < 3) return;  // too few colored pairs to tell the site's agreement
  std::nth_element(measured.begin(), measured.begin() + static_cast<std::ptrdiff_t>(measured.size() / 2), measured.end());
  const double limit = std::max(unposed.color_floor, unposed.color_factor * measured[measured.size() / 2]);
  for (std::size_t c = 0; c < candidates.size(); ++c) {
    if (d[c] <= limit) continue;
    candidates[c].refined.failure = fmt::format("color disagrees ({:.1f} > {:.1f})", d[c], limit);
    spdlog::debug("pair {} -> {}: {}", candidates[c].source, candidates[c].target, candidates[c].refined.failure);
  }
}

/// A known scan placed by its pairs because its stated pose disagrees with the other known poses:
/// its move is measured from the stated pose, and it is suspect.
void flag_overruled(ScanOutcome& out, const Pose3& stated, const ScanInput& in, const RegistrationConfig& config,
                    const std::string& why) {
  const Pose3 d = stated.inverse() * out.T_world_scanner;
  out.moved_m = d.translation().norm();
  out.moved_rad = Eigen::AngleAxisd(d.linear()).angle();
  const double sigma_m = in.sigma_m > 0.0 ? in.sigma_m : config.default_sigma_m;
  const double sigma_rad = in.sigma_rad > 0.0 ? in.sigma_rad : config.default_sigma_rad;
  out.move_sigmas = std::max(out.moved_m / std::max(sigma_m, 1e-9), out.moved_rad / std::max(sigma_rad, 1e-12));
  const std::string reason = fmt::format("{}: placed there; moved {:.2f} m / {:.1f} deg = {:.1f} sigma from its initial pose",
                                         why, out.moved_m, out.moved_rad * 180.0 / M_PI, out.move_sigmas);
  out.suspect_reason = out.suspect ? reason + "; " + out.suspect_reason : reason;
  out.suspect = true;
  spdlog::warn("scan {} is suspect: {}", out.id, out.suspect_reason);
}

}  // namespace

Eigen::Matrix3d levelling_of(const Pose3& T_world_scanner) {
  const Eigen::Matrix3d R = T_world_scanner.linear();
  return Eigen::AngleAxisd(-std::atan2(R(1, 0), R(0, 0)), Eigen::Vector3d::UnitZ()).toRotationMatrix() * R;
}

Result<UnposedReport> register_without_poses(const std::vector<ScanInput>& scans,
                                             const std::vector<std::optional<Pose3>>& known,
                                             const RegistrationConfig& config, const UnposedConfig& unposed,
                                             const formats::ProgressFn& progress,
                                             const std::vector<Eigen::Matrix3d>& levelling) {
  if (scans.empty()) return StageFailed("no scans to register");
  const std::size_t n = scans.size();
  const bool levelled = levelling.size() == n;
  GlobalPairConfig features_config = unposed.features;
  if (levelled) features_config.upright = true;
  std::vector<Pose3> level(n, Pose3::Identity());  // scanner -> levelled frame
  for (std::size_t k = 0; levelled && k < n; ++k) level[k].linear() = levelling[k];
  UnposedReport out;
  PreprocessConfig preprocess = config.preprocess;
  preprocess.normal_neighbors = 0;  // the levels and the features estimate their own normals
  std::vector<formats::ColorCloud> pre(n);
  std::vector<std::string> failed(n);
  std::vector<PreparedCloud> prepared(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
    auto p = preprocess_scan(scans[k].cloud, preprocess, scans[k].id);
    if (!p) {
      failed[k] = p.error().message;
      return;
    }
    pre[k] = std::move(p).value();
    prepared[k] = prepare_cloud(pre[k], config.pair);
  });
  std::vector<bool> usable(n);
  for (std::size_t k = 0; k < n; ++k) usable[k] = failed[k].empty();
  out.feature_voxel_m = site_voxel(pre, usable, unposed.features, config.preprocess.voxel_m);
  const bool retry = unposed.retry_voxel_factor > 0.0;
  std::vector<ScanFeatures> features(n), coarse_features(n);  // at the site's voxel, and at the retry's
  std::vector<ImageFeatures> image(n);
  tbb::parallel_for(std::size_t{0}, n, [&](std::size_t k) {
    if (!usable[k]) return;
    formats::ColorCloud levelled_cloud;
    if (levelled) levelled_cloud.points = formats::transformed(pre[k], level[k]).points;
    const auto& cloud = levelled ? levelled_cloud : pre[k];
    features[k] = scan_features(cloud, out.feature_voxel_m, features_config);
    if (retry) coarse_features[k] = scan_features(cloud, unposed.retry_voxel_factor * out.feature_voxel_m, features_config);
    if (unposed.image_keypoints) {  // from the scan as given: the thinned cloud is too coarse an image
      image[k] = image_features(scans[k].cloud, unposed.image);
      if (levelled)
        for (auto& p : image[k].points) p = (level[k].linear().cast<float>() * p).eval();
    }
  });
  spdlog::info("registration without poses: features at {:.3f} m voxels ({} scans){}", out.feature_voxel_m, n,
               levelled ? ", verticals known: x, y, z, yaw search" : features_config.upright ? ", upright" : "");
  if (progress) progress(0.1);
  for (const auto& [i, j] : candidate_pairs(pre, usable, known, unposed)) out.candidates.push_back({i, j, {}, {}, false, {}});
  tbb::parallel_for(std::size_t{0}, out.candidates.size(), [&](std::size_t c) {
    auto& p = out.candidates[c];
    if (known[p.target] && known[p.source]) {  // both given: their poses are the guess
      p.estimate.T_target_source = known[p.target]->inverse() * *known[p.source];
      p.refined = align_prepared(prepared[p.target], prepared[p.source], p.estimate.T_target_source, config.pair);
      if (p.refined.ok()) return;  // else one of the poses may be wrong: the features may still find the pair
    }
    const auto attempt = [&](const auto& estimate_of, GlobalEstimate& estimate, RegistrationResult& refined) {
      estimate = estimate_of();
      // From the levelled frames back to the scanners' (identity without levelling).
      estimate.T_target_source = level[p.target].inverse() * estimate.T_target_source * level[p.source];
      if (!estimate.ok()) {
        refined.failure = "no estimate: " + estimate.failure;
        return;
      }
      refined = align_prepared(prepared[p.target], prepared[p.source], estimate.T_target_source, config.pair);
    };
    const auto from = [&](const std::vector<ScanFeatures>& f) {
      return [&] { return estimate_from_features(f[p.target], f[p.source], features_config); };
    };
    const std::string from_poses = p.refined.failure.empty() ? "" : "from the known poses: " + p.refined.failure + "; ";
    attempt(from(features), p.estimate, p.refined);
    if (!p.refined.ok()) p.refined.failure = from_poses + p.refined.failure;
    // The retries: features at the coarser voxel, then the colour keypoints.
    const auto retry_with = [&](const auto& estimate_of, const std::string& what) {
      if (p.refined.ok()) return;
      GlobalEstimate estimate;
      RegistrationResult refined;
      attempt(estimate_of, estimate, refined);
      if (refined.ok()) {
        p.estimate = estimate;
        p.refined = refined;
      } else {
        p.refined.failure += fmt::format("; with {}: {}", what, refined.failure);
      }
    };
    if (retry) retry_with(from(coarse_features), fmt::format("{:.3f} m features", unposed.retry_voxel_factor * out.feature_voxel_m));
    if (!image[p.target].empty() && !image[p.source].empty())
      retry_with([&] { return estimate_from_image_features(image[p.target], image[p.source], features_config,
                                                           unposed.image.ratio, out.feature_voxel_m); },
                 "colour keypoints");
  });
  if (progress) progress(0.5);
  drop_color_disagreeing(out.candidates, pre, config.pair, unposed);
  std::vector<PairEdge> edges;
  for (const auto& p : out.candidates)
    edges.push_back({p.target, p.source, p.refined.T_target_source, p.refined.fitness, p.refined.ok(), p.refined.failure});
  reject_inconsistent_cycles(edges, n, unposed.cycle_shift_m, unposed.cycle_turn_rad);
  for (std::size_t c = 0; c < edges.size(); ++c) {
    out.candidates[c].kept = edges[c].kept;
    out.candidates[c].why = edges[c].why;
    const auto& p = out.candidates[c];
    spdlog::debug("pair {} -> {}: {} matches, {} inliers, fitness {:.3f}, overlap {:.3f}: {}", scans[p.source].id,
                  scans[p.target].id, p.estimate.matches, p.estimate.inliers, p.refined.fitness, p.refined.overlap,
                  p.kept ? "kept" : p.why);
  }
  std::vector<std::optional<Pose3>> known_usable = known;
  for (std::size_t k = 0; k < n; ++k)
    if (!usable[k]) known_usable[k].reset();
  KnownPoseAgreement agreement{unposed.cycle_shift_m, unposed.cycle_turn_rad, config.trust_sigmas, {}, {}};
  for (const auto& in : scans) {  // the trust region's sigmas: a pose is not overruled within them
    agreement.sigma_m.push_back(in.sigma_m > 0.0 ? in.sigma_m : config.default_sigma_m);
    agreement.sigma_rad.push_back(in.sigma_rad > 0.0 ? in.sigma_rad : config.default_sigma_rad);
  }
  const Placement placement = place_scans(edges, known_usable, agreement);
  // register_scans over the placed scans, in placement order (the first is the anchor).
  std::vector<ScanInput> placed;
  // A known pose keeps its stated uncertainty (the trust region's and the pose graph prior's),
  // unless it was overruled by the other known poses: then it is placed by its pairs, no prior.
  for (const auto k : placement.order)
    if (usable[k]) {
      const bool prior = known[k] && !placement.overruled[k];
      placed.push_back({scans[k].id, scans[k].cloud, *placement.T_world_scanner[k], prior ? scans[k].sigma_m : 0.0,
                        prior ? scans[k].sigma_rad : 0.0});
    }
  auto& report = out.registration;
  report.method = config.pair.method;
  for (std::size_t k = 0; k < n; ++k) {
    ScanOutcome s;
    s.id = scans[k].id;
    s.T_world_scanner = known[k] ? *known[k] : Pose3::Identity();
    s.failure = !usable[k] ? failed[k] : placement.why_not[k];
    out.registration.scans.push_back(std::move(s));
  }
  if (placed.empty()) return StageFailed("registration without poses: no scan could be placed");
  RegistrationConfig refine = config;
  refine.allow_partial = true;  // a placed scan the map rejects is left out, as unplaced ones are
  // The first known scan is the frame, as with poses given; when the other known poses overruled
  // it, the frame is held by the priors of those that agree, not by one of them.
  for (std::size_t k = 0; k < n; ++k)
    if (known_usable[k]) {
      refine.anchor_by_priors = refine.anchor_by_priors || placement.overruled[k];
      break;
    }
  auto result = register_scans(placed, refine, [&](double f) {
    if (progress) progress(0.5 + 0.5 * f);
  });
  if (!result) return result.error();
  std::vector<std::size_t> input_of;  // placed index -> input index
  for (const auto k : placement.order)
    if (usable[k]) input_of.push_back(k);
  for (std::size_t p = 0; p < placed.size(); ++p) report.scans[input_of[p]] = result->scans[p];
  for (const auto o : result->order) report.order.push_back(input_of[o]);
  for (auto pair : result->pairs) {
    pair.source = input_of[pair.source];
    pair.target = input_of[pair.target];
    report.pairs.push_back(pair);
  }
  report.preprocess_seconds = result->preprocess_seconds;
  if (unposed.colored_refinement) {
    ColoredRefinementConfig colored = unposed.colored;
    const double finest = config.pair.levels_m.empty() ? config.preprocess.voxel_m : config.pair.levels_m[finest_level_index(config.pair)];
    colored.icp.levels_m = {2.0 * finest, finest};
    std::vector<bool> fixed(n);
    for (std::size_t k = 0; k < n; ++k) fixed[k] = known[k].has_value();
    const auto moved = refine_with_color(pre, fixed, report, colored);
    if (moved > 0) spdlog::info("registration without poses: {} scans refined by colored ICP", moved);
  }
  for (std::size_t k = 0; k < n; ++k)
    if (placement.overruled[k] && report.scans[k].registered) flag_overruled(report.scans[k], *known[k], scans[k], config,
                                                                             placement.why_overruled[k]);
  for (const auto& s : report.scans)
    if (!s.registered) spdlog::warn("scan {}: not placed: {}", s.id, s.failure);
  return out;
}

}  // namespace texgrid::pipeline::global
