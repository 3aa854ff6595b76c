#pragma once
// Pairwise registration without an initial guess: FPFH features on a voxel-thinned cloud, mutual
// feature matches, max-clique + GNC-TLS (robust_estimate.hpp) for a coarse pose, then the usual
// coarse-to-fine GICP (align_prepared) from there.
#include <cstddef>
#include <string>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "pipeline/register/global/features.hpp"
#include "pipeline/register/global/image_features.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline::global {

struct GlobalPairConfig {
  /// [m] voxel edge the features are computed at; 0: chosen from the clouds (feature_voxel).
  double voxel_m = 0.0;
  /// feature_voxel aims at about this many thinned points per scan: enough to describe a room or a
  /// depth frame, few enough for the quadratic consistency graph of the matches.
  std::size_t target_points = 5000;
  double normal_radius_factor = 2.0;   ///< normals within factor × voxel (Open3D's tutorial pipeline)
  double feature_radius_factor = 5.0;  ///< FPFH within factor × voxel (idem)
  double noise_factor = 1.0;           ///< inlier bound of a match = factor × voxel
  bool upright = false;                ///< x, y, z, yaw only (levelled scans)
  bool mutual_only = true;             ///< feature_matches' choice
  std::size_t min_inliers = 8;         ///< fewer consistent matches: no estimate
};

/// The voxel edge at which `cloud` thins to about target_points points.
double feature_voxel(const formats::ColorCloud& cloud, std::size_t target_points);

/// `cloud` thinned to voxel_m with its FPFH.
ScanFeatures scan_features(const formats::ColorCloud& cloud, double voxel_m, const GlobalPairConfig& config);

struct GlobalEstimate {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  std::size_t matches = 0;  ///< mutual feature matches
  std::size_t clique = 0;   ///< of those, pairwise consistent (the maximum clique found)
  std::size_t inliers = 0;  ///< within the noise bound of the estimate
  std::string failure;      ///< empty on success
  bool ok() const { return failure.empty(); }
};

/// The coarse pose of `source` in `target`'s frame from their features alone.
GlobalEstimate estimate_from_features(const ScanFeatures& target, const ScanFeatures& source,
                                      const GlobalPairConfig& config);

/// The same from their image keypoints (image_features.hpp), matched by Lowe's ratio test both
/// ways; an inlier lies within noise_bound_m.
GlobalEstimate estimate_from_image_features(const ImageFeatures& target, const ImageFeatures& source,
                                            const GlobalPairConfig& config, double ratio, double noise_bound_m);

struct GlobalPairResult {
  GlobalEstimate estimate;
  RegistrationResult refined;  ///< GICP from the estimate (failure set when the estimate failed)
  bool ok() const { return estimate.ok() && refined.ok(); }
};

/// Both steps for one pair of preprocessed clouds (scanner frames).
GlobalPairResult register_pair_without_guess(const PreparedCloud& target, const PreparedCloud& source,
                                             const ScanFeatures& target_features, const ScanFeatures& source_features,
                                             const GlobalPairConfig& global_config, const PairConfig& pair_config);

}  // namespace texgrid::pipeline::global
