#pragma once
// Nearest neighbours within a radius on a voxel hash, and the figures of a pairwise alignment
// (fitness, inlier RMSE, overlap, information matrix). Eigen only, no PCL.
#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::pipeline::detail {

/// Input indices [begin, end) of a grid's points, e.g. those a query must not find (one scan's
/// own points in a grid of all scans).
struct IndexRange {
  std::uint32_t begin = 0, end = 0;
  bool holds(std::uint32_t i) const { return i - begin < end - begin; }  // unsigned: one compare
};

/// Points bucketed in cubic cells (a voxel hash, KISS-ICP style) for searches up to max_radius_m:
/// the cells are max_radius_m wide; a query looks at its own cell first, then at those of the 26
/// around it that are nearer than the best point found so far (usually none: a correspondence a
/// few cm away is found among the dozen points of one cell, not among the hundreds of 8 cells twice
/// as wide). Cells are found in a dense array over the cloud's bounding box when that holds at
/// most kMaxDenseCells and 8 per point (a room at a few cm: an empty cell costs no hash lookup),
/// else in a hash.
/// The grid keeps its own copy of the points (and of their normals, when given), ordered by cell,
/// and reports indices into the points it was given.
class NeighborGrid {
 public:
  /// `normals`: empty, or one per point (then nearest_within can skip points facing away).
  NeighborGrid(const std::vector<Eigen::Vector3f>& points, double max_radius_m,
               const std::vector<Eigen::Vector3f>& normals = {});

  struct Hit {
    std::size_t index = 0;
    float squared_distance_m2 = 0.0F;
  };
  /// The nearest point within radius_m (must be <= max_radius_m), if any. With `facing` (and
  /// normals given), only points whose normal is not opposite to it (dot >= 0) count: the two faces
  /// of a thin wall, each seen from its own side, are then never matched to each other.
  std::optional<Hit> nearest_within(const Eigen::Vector3f& query, double radius_m,
                                    const Eigen::Vector3f* facing = nullptr, IndexRange excluded = {}) const;
  /// The (up to) k nearest points within radius_m (<= max_radius_m), nearest first, into `out`.
  void k_nearest_within(const Eigen::Vector3f& query, std::size_t k, double radius_m, std::vector<Hit>& out) const;
  double max_radius_m() const { return cell_m_; }

 private:
  static constexpr std::int64_t kMaxDenseCells = std::int64_t{1} << 23;  ///< 32 MiB of cell starts

  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z);
  /// The constructor's second half: points_, normals_ and index_ ordered by cell, and the cells.
  void fill_dense(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                  const std::vector<std::array<std::int64_t, 3>>& cells, const std::vector<std::uint32_t>& finite,
                  std::size_t dense_cells);
  void fill_hashed(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals,
                   const std::vector<std::array<std::int64_t, 3>>& cells, const std::vector<std::uint32_t>& finite);
  void resize(std::size_t n, bool with_normals);
  /// Input point i (and its normal) to place `at` of the cell order.
  void take(const std::vector<Eigen::Vector3f>& points, const std::vector<Eigen::Vector3f>& normals, std::uint32_t i,
            std::size_t at);
  /// [begin, end) in points_ of cell (x, y, z); empty when the cell holds no point.
  std::pair<std::uint32_t, std::uint32_t> cell(std::int64_t x, std::int64_t y, std::int64_t z) const;
  /// Calls visit(i, squared distance) for the points of the cells within sqrt(bound2) of the
  /// query, its own cell first; `visit` may lower bound2 (a reference) to prune the rest.
  template <class Visit>
  void visit_near(const Eigen::Vector3f& query, const float& bound2, Visit&& visit) const;
  /// visit_near with the neighbouring cells nearest first, stopping at the first farther than
  /// sqrt(bound2): for a search whose bound falls only after several points (k nearest), the
  /// near cells lower it before the far ones are looked at. Same points as visit_near would pass.
  template <class Visit>
  void visit_near_ordered(const Eigen::Vector3f& query, const float& bound2, Visit&& visit) const;

  double cell_m_;  ///< [m] max_radius_m
  std::vector<Eigen::Vector3f> points_;  ///< ordered by cell
  std::vector<Eigen::Vector3f> normals_; ///< ordered by cell, or empty
  std::vector<std::uint32_t> index_;     ///< index_[i]: where points_[i] was in the input
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  ///< [begin, end) in points_
  std::int64_t lo_[3] = {0, 0, 0}, size_[3] = {0, 0, 0};  ///< dense: the first cell and the extent per axis
  std::vector<std::uint32_t> starts_;  ///< dense: cell c holds points_[starts_[c], starts_[c + 1]); empty = hashed
};

using Matrix6d = Eigen::Matrix<double, 6, 6>;

struct PairMetrics {
  double fitness = 0.0;   ///< inliers / source points
  double rmse_m = 0.0;    ///< [m] over inliers
  double overlap = 0.0;   ///< source points within overlap_m / source points
  std::size_t inliers = 0;
  Matrix6d information = Matrix6d::Zero();  ///< of T_target_source, right perturbation [rho, phi]
};

/// Measures `source` moved by T_target_source against the grid of the target's points (but the
/// `excluded` ones); every stride-th source point only (an even sample: the fractions are
/// estimates of the whole cloud's).
PairMetrics measure_pair(const NeighborGrid& target, const formats::ColorCloud& source,
                         const formats::Pose3& T_target_source, double inlier_m, double overlap_m,
                         std::size_t stride = 1, IndexRange excluded = {});

}  // namespace texgrid::pipeline::detail
