// Colored ICP over the placed scans (colored_refinement.hpp).
#include "pipeline/register/global/colored_refinement.hpp"

#include <spdlog/spdlog.h>

#include <Eigen/Geometry>
#include <set>

#include "formats/cloud_ops.hpp"

namespace texgrid::pipeline::global {

std::size_t refine_with_color(const std::vector<formats::ColorCloud>& clouds, const std::vector<bool>& fixed,
                              RegistrationReport& report, const ColoredRefinementConfig& config) {
  const std::size_t n = report.scans.size();
  if (report.order.size() < 2 || clouds.size() != n) return 0;
  for (const auto k : report.order)
    if (!clouds[k].has_colors()) return 0;
  std::vector<std::set<std::size_t>> partners(n);
  for (const auto& p : report.pairs)
    if (report.scans[p.source].registered && report.scans[p.target].registered) {
      partners[p.source].insert(p.target);
      partners[p.target].insert(p.source);
    }
  std::set<std::size_t> moved;
  for (int round = 0; round < config.rounds; ++round)
    for (std::size_t o = 1; o < report.order.size(); ++o) {
      const std::size_t k = report.order[o];
      if (!report.scans[k].registered || (k < fixed.size() && fixed[k])) continue;
      formats::ColorCloud target;
      for (const auto j : report.order) {
        if (j == k || !report.scans[j].registered || (!partners[k].empty() && !partners[k].count(j))) continue;
        const auto part = formats::transformed(clouds[j], report.scans[j].T_world_scanner);
        target.points.insert(target.points.end(), part.points.begin(), part.points.end());
        target.colors.insert(target.colors.end(), part.colors.begin(), part.colors.end());
      }
      const formats::Pose3 from = report.scans[k].T_world_scanner;
      const auto r = colored_icp(target, clouds[k], from, config.icp);
      const formats::Pose3 d = from.inverse() * r.T_target_source;
      const double move = d.translation().norm(), turn = Eigen::AngleAxisd(d.linear()).angle();
      if (!r.ok() || move > config.max_move_m || turn > config.max_turn_rad) {
        spdlog::debug("colored refinement: scan {} keeps its pose ({}moved {:.3f} m / {:.2f} deg)", report.scans[k].id,
                      r.ok() ? "" : r.failure + "; ", move, turn * 180.0 / M_PI);
        continue;
      }
      spdlog::debug("colored refinement: scan {} moved {:.3f} m / {:.2f} deg, fitness {:.3f}", report.scans[k].id, move,
                    turn * 180.0 / M_PI, r.fitness);
      report.scans[k].T_world_scanner = r.T_target_source;
      moved.insert(k);
    }
  return moved.size();
}

}  // namespace texgrid::pipeline::global
