// The trust region around the initial poses and the suspect verdict (see trust_region.hpp).
#include "pipeline/register/trust_region.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <algorithm>

#include "pipeline/register/cloud_metrics.hpp"

namespace texgrid::pipeline::multi_scan {
namespace {

constexpr double kDeg = M_PI / 180.0;
/// A move of more than this many sigmas with degenerate directions left is suspect: the data did
/// not pin the pose down, and it still went far.
constexpr double kDegenerateMoveSigmas = 1.0;
/// Pose graph edges whose robust weight ends below this are reported as down-weighted.
constexpr double kDownWeighted = 0.5;

}  // namespace

Move move_between(const formats::Pose3& from, const formats::Pose3& to, double sigma_m, double sigma_rad) {
  const formats::Pose3 d = from.inverse() * to;
  Move m;
  m.translation_m = d.translation().norm();
  m.rotation_rad = Eigen::AngleAxisd(d.linear()).angle();
  m.sigmas = std::max(m.translation_m / std::max(sigma_m, 1e-9), m.rotation_rad / std::max(sigma_rad, 1e-12));
  return m;
}

Move sigma_of(const Stage& s, std::size_t k) {
  const auto& in = s.inputs[k];
  return {in.sigma_m > 0.0 ? in.sigma_m : s.config.default_sigma_m,
          in.sigma_rad > 0.0 ? in.sigma_rad : s.config.default_sigma_rad, 1.0};
}

void apply_trust_region(const Stage& s, const PreparedCloud& map, std::size_t k, ScanOutcome& out) {
  if (s.config.trust_sigmas <= 0.0) return;
  const formats::Pose3& initial = s.inputs[k].T_world_scanner;
  const Move sigma = sigma_of(s, k);
  const Move move = move_between(initial, out.T_world_scanner, sigma.translation_m, sigma.rotation_rad);
  if (move.sigmas <= s.config.trust_sigmas) return;
  // Overwhelming evidence: the new pose fits far more of the scan than the initial one, and the
  // alignment constrained every direction it moved in.
  const auto& pair = s.config.pair;
  const double inlier_m = pair.inlier_factor * (pair.levels_m.empty() ? 0.05 : pair.levels_m[finest_level_index(pair)]);
  const auto& cloud = s.clouds[k].cloud;
  const double fit_initial =
      map.figures ? detail::measure_pair(*map.figures, cloud, initial, inlier_m, 2.0 * inlier_m,
                                         source_stride(cloud.size(), pair)).fitness
                  : 0.0;
  const bool evidence = out.to_map.fitness - fit_initial >= s.config.trust_evidence && out.to_map.degenerate_directions == 0;
  spdlog::info("scan {}: moved {:.3f} m / {:.2f} deg = {:.1f} sigma from its initial pose (trust region {} sigma); "
               "fitness {:.3f} there against {:.3f} at the initial pose, {} degenerate directions: {}",
               out.id, move.translation_m, move.rotation_rad / kDeg, move.sigmas, s.config.trust_sigmas,
               out.to_map.fitness, fit_initial, out.to_map.degenerate_directions, evidence ? "accepted" : "refused");
  if (evidence) return;
  out.T_world_scanner = initial;
  out.refused = true;
}

void judge_scans(Stage& s) {
  const std::size_t anchor = s.report.order.empty() ? s.inputs.size() : s.report.order.front();
  for (std::size_t k = 0; k < s.report.scans.size(); ++k) {
    auto& out = s.report.scans[k];
    if (!out.registered) continue;
    const Move sigma = sigma_of(s, k);
    const Move move = move_between(s.inputs[k].T_world_scanner, out.T_world_scanner, sigma.translation_m, sigma.rotation_rad);
    out.moved_m = move.translation_m;
    out.moved_rad = move.rotation_rad;
    out.move_sigmas = move.sigmas;
    if (k == anchor || !s.config.refine) continue;
    std::vector<std::string> why;
    if (out.refused)
      why.push_back(fmt::format("its alignment to the map moved it beyond {} sigma of its initial pose without overwhelming "
                                "evidence (kept there)", s.config.trust_sigmas));
    else if (s.config.trust_sigmas > 0.0 && move.sigmas > s.config.trust_sigmas)
      why.push_back(fmt::format("moved {:.2f} m / {:.1f} deg = {:.1f} sigma from its initial pose", move.translation_m,
                                move.rotation_rad / kDeg, move.sigmas));
    if (out.to_map.degenerate_directions > 0 && move.sigmas > kDegenerateMoveSigmas)
      why.push_back(fmt::format("moved {:.1f} sigma although its alignment leaves {} direction(s) weakly constrained ({})",
                                move.sigmas, out.to_map.degenerate_directions, out.to_map.degenerate));
    // One pair that disagrees may be that pair's fault; most of a scan's pairs disagreeing is the scan's.
    std::size_t edges = 0;
    std::vector<std::string> disagreeing;
    for (const auto& p : s.report.pairs) {
      if (!p.used_in_graph || (p.source != k && p.target != k)) continue;
      ++edges;
      if (p.weight < kDownWeighted)
        disagreeing.push_back(fmt::format("{} by {:.3f} m", s.report.scans[p.source == k ? p.target : p.source].id,
                                          p.disagreement_m));
    }
    if (disagreeing.size() >= 2 && 2 * disagreeing.size() >= edges)
      why.push_back(fmt::format("{} of its {} pairs disagree with the pose graph (down-weighted): {}", disagreeing.size(),
                                edges, fmt::join(disagreeing, ", ")));
    out.suspect = !why.empty();
    out.suspect_reason.clear();
    for (const auto& w : why) out.suspect_reason += (out.suspect_reason.empty() ? "" : "; ") + w;
    if (out.suspect) spdlog::warn("scan {} is suspect: {}", out.id, out.suspect_reason);
  }
}

}  // namespace texgrid::pipeline::multi_scan
