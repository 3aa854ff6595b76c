#pragma once
// Nearest neighbours within a radius on a voxel hash, and the figures of a pairwise alignment
// (fitness, inlier RMSE, overlap, information matrix). Eigen only, no PCL.
#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::pipeline::detail {

/// Points bucketed in cubic cells of edge `cell_m`; queries look at the 27 cells around.
class NeighborGrid {
 public:
  NeighborGrid(const std::vector<Eigen::Vector3f>& points, double cell_m);

  struct Hit {
    std::size_t index = 0;
    float squared_distance_m2 = 0.0F;
  };
  /// The nearest point within radius_m (must be <= the cell edge), if any.
  std::optional<Hit> nearest_within(const Eigen::Vector3f& query, double radius_m) const;

 private:
  std::uint64_t key_of(const Eigen::Vector3f& p) const;
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z);

  const std::vector<Eigen::Vector3f>& points_;
  double cell_m_;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells_;
};

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PairMetrics {
  double fitness = 0.0;   ///< inliers / source points
  double rmse_m = 0.0;    ///< [m] over inliers
  double overlap = 0.0;   ///< source points within overlap_m / source points
  std::size_t inliers = 0;
  Matrix6d information = Matrix6d::Zero();  ///< of T_target_source, right perturbation [rho, phi]
};

/// Measures `source` moved by T_target_source against the grid of the target's points.
PairMetrics measure_pair(const NeighborGrid& target, const formats::ColorCloud& source,
                         const formats::Pose3& T_target_source, double inlier_m, double overlap_m);

}  // namespace texgrid::pipeline::detail
