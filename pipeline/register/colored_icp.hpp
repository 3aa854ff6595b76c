#pragma once
// Colored point cloud registration (Park, Zhou, Koltun, ICCV 2017): Gauss-Newton on the joint
// objective E = lambda E_G + (1 - lambda) E_C (Eq. 3), E_G the point-to-plane term and E_C the
// photometric one: the source point's intensity against the target's intensity continued along its
// tangent plane, C_p(u) = C(p) + d_p^T (u - p) (Eq. 7-9), d_p the intensity gradient fitted on p's
// neighbours' projections (Eq. 10). Where the geometry is flat (a wall of posters) the colour
// holds what the planes leave free. Coarse to fine; no I/O.
#include <string>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::pipeline {

struct ColoredIcpConfig {
  std::vector<double> levels_m = {0.04, 0.02};  ///< [m] voxel edge per level, coarse to fine
  double correspondence_factor = 1.5;  ///< max correspondence distance = factor × level voxel
  double neighbor_factor = 2.0;        ///< normals and gradients from neighbours within factor × voxel
  int max_neighbors = 30;
  double lambda_geometric = 0.968;     ///< the paper's weight of E_G (Sec. 4.2)
  int max_iterations = 30;             ///< per level
  double translation_eps_m = 1e-6;     ///< [m] a level has converged when a step moves less ...
  double rotation_eps_rad = 1e-6;      ///< [rad] ... and turns less
  double min_fitness = 0.2;            ///< fewer source points matched at the end: failed
};

struct ColoredIcpResult {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  int iterations = 0;      ///< summed over levels
  double fitness = 0.0;    ///< finest level: share of source points with a correspondence
  double rmse_m = 0.0;     ///< of their point-to-plane distances
  std::string failure;     ///< empty on success
  bool ok() const { return failure.empty(); }
};

/// `source` aligned to `target` from `guess` (T_target_source); both colored (else failure).
ColoredIcpResult colored_icp(const formats::ColorCloud& target, const formats::ColorCloud& source,
                             const formats::Pose3& guess, const ColoredIcpConfig& config = {});

}  // namespace texgrid::pipeline
