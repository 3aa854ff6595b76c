#pragma once
// texgrid's own Generalized-ICP and point-to-plane ICP: Gauss-Newton on SE(3) with Eigen, exact
// nearest neighbours within the correspondence distance, per-point covariances computed
// once per cloud and level, and deterministic TBB reductions (fixed blocks summed in order). The
// nearest neighbours come from a voxel hash (NeighborGrid) built once per cloud and level.
//
// GICP (Segal et al. 2009): residual e = q - T p, cost sum e^T (C_q + R C_p R^T)^-1 e, covariances
// from k neighbours with their eigenvalues set to (1, 1, 1e-3) (plane-to-plane). Point-to-plane:
// residual n_q^T (q - T p). Both use the right perturbation T exp(d), d = [rho, phi].
#include <Eigen/Core>
#include <cstdint>
#include <memory>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "pipeline/register/cloud_metrics.hpp"
#include "pipeline/register/degeneracy.hpp"

namespace texgrid::pipeline::detail {

/// One level of one cloud, ready to be a source or a target.
struct LevelCloud {
  double voxel_m = 0.0;                      ///< [m] voxel edge it was thinned to
  std::vector<Eigen::Vector3f> points;       ///< the cloud's own frame
  std::vector<Eigen::Matrix3f> covariances;  ///< plane-regularised, per point
  std::vector<Eigen::Vector3f> normals;      ///< unit, smallest-eigenvalue direction facing the sensor; 0 = none
  std::shared_ptr<const NeighborGrid> grid;  ///< over `points`, cell edge = the largest search radius
  std::size_t size() const { return points.size(); }
};

/// Voxel-thinned copy of `cloud` with covariances and normals from the `neighbors` nearest points
/// within search_m, and a grid for searches up to search_m (the correspondence distance).
LevelCloud make_level(const formats::ColorCloud& cloud, double voxel_m, double search_m, int neighbors = 10);

/// One level of several clouds in one frame (the growing map), merged a part at a time (a map that
/// grows by a scan merges only that scan): each part's points, covariances and normals moved by its
/// pose, nothing estimated again (so every normal still faces the sensor that saw it); one point
/// kept per voxel and facing, the earliest part's. The parts share one voxel edge.
class LevelMerger {
 public:
  void add(const LevelCloud& part, const formats::Pose3& T);
  /// The parts added so far, with a grid for searches up to search_m.
  LevelCloud cloud(double search_m) const;
  const std::vector<Eigen::Vector3f>& points() const { return merged_.points; }

 private:
  /// Adds `key` to the kept voxel-and-facing keys; false when it was there already.
  bool keep(std::uint64_t key);

  LevelCloud merged_;  ///< without a grid
  /// The kept keys, open addressing (linear probing, at most half full; kNoKey = free): merging
  /// asks once per point of every scan, where a node-based set allocates per key.
  std::vector<std::uint64_t> slots_;
  std::size_t kept_ = 0;
  bool empty_ = true;
};

enum class ErrorModel { kPlaneToPlane, kPointToPlane };

struct GaussNewtonParams {
  ErrorModel model = ErrorModel::kPlaneToPlane;
  double max_correspondence_m = 0.3;  ///< [m] at most the target grid's search_m
  bool match_facing = true;           ///< a source point only matches target points facing its way
  int max_iterations = 40;
  /// Every source_stride-th source point takes part (1: all): an evenly thinned source has the
  /// same optimum, and the cost of a pass falls with it.
  std::size_t source_stride = 1;
  double translation_eps_m = 1e-5;    ///< [m] converged when a step moves less than this ...
  double rotation_eps_rad = 1e-5;     ///< [rad] ... and turns less than this
  /// [m] Geman-McClure kernel on each correspondence's distance d along the target's normal:
  /// weight (k² / (k² + d²))², so
  /// that a point matched across a gap (a cabinet door ajar, a moved chair) barely pulls; 0: plain
  /// least squares.
  double robust_scale_m = 0.0;
  /// Updates are projected onto the Hessian's well-constrained directions (degeneracy.hpp);
  /// min_eigenvalue_ratio 0: off. length_m 0: the source's RMS range from its origin.
  DegeneracyConfig degeneracy{0.0, 0.0};
  /// [m], [rad] The alignment stops (converged = false) as soon as its pose lies this far from the
  /// guess (0: never): for a caller that aligns such a pair again, coarse to fine.
  double stop_beyond_m = 0.0;
  double stop_beyond_rad = 0.0;
};

struct GaussNewtonResult {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  bool converged = false;           ///< a small step or a flat cost stopped it
  bool out_of_iterations = false;   ///< max_iterations stopped it first (converged stays false)
  bool moved_beyond = false;        ///< stop_beyond_m / stop_beyond_rad stopped it (converged stays false)
  int iterations = 0;
  std::size_t correspondences = 0;  ///< at the last iteration
  /// Gauss-Newton Hessian J^T W J at the last iteration: the information of T_target_source (right
  /// perturbation [rho, phi]); a direction the geometry leaves free gets none.
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();
  /// The eigen-analysis of `information` without the robust weights (with params.degeneracy's
  /// ratio, or DegeneracyConfig's default when off).
  DegeneracyAnalysis degeneracy;
};

/// Aligns `source` onto `target` from the guess. A step without correspondences or with a singular
/// system stops the level (converged = false) and keeps the last good pose.
GaussNewtonResult align_gauss_newton(const LevelCloud& target, const LevelCloud& source,
                                     const formats::Pose3& T_target_source_guess, const GaussNewtonParams& params);

}  // namespace texgrid::pipeline::detail
