#pragma once
// Scans aligned by surveyed targets: scans sharing at least three named target centres with the
// targets already placed in the world are fitted in closed form (Umeyama, no scale).
#include <Eigen/Core>
#include <cmath>
#include <map>
#include <string>
#include <vector>

#include "formats/pose.hpp"

namespace texgrid::pipeline {

/// Target name -> centre in scanner coordinates [m].
using ScanTargets = std::map<std::string, Eigen::Vector3d>;

struct TargetAlignment {
  std::vector<formats::Pose3> T_world_scanner;  ///< fitted pose, or the initial one when not aligned
  std::vector<bool> aligned;                    ///< anchor and every scan fitted on >= 3 shared targets
  std::vector<int> shared_targets;              ///< targets used in the fit (0 when not aligned)
  std::vector<double> rmse_m;                   ///< [m] residual of the fit
};

/// The anchor keeps its initial pose; the others are fitted greedily, most shared targets first,
/// on the running mean of every target's world position. Collinear targets are not used.
TargetAlignment align_by_targets(const std::vector<ScanTargets>& targets,
                                 const std::vector<formats::Pose3>& initial, std::size_t anchor = 0);

/// The anchor among `posed` (scans whose initial pose is known, with targets): the one from which
/// align_by_targets puts the most other posed scans within shift_m / turn_rad of their initial
/// poses, the first of them on a tie. One wrong known pose among right ones then neither moves the
/// frame nor goes unnoticed (its fitted pose is far from its initial one). `posed` not empty.
std::size_t consensus_target_anchor(const std::vector<ScanTargets>& targets, const std::vector<formats::Pose3>& initial,
                                    const std::vector<std::size_t>& posed, double shift_m = 0.25,
                                    double turn_rad = 3.0 * M_PI / 180.0);

}  // namespace texgrid::pipeline
