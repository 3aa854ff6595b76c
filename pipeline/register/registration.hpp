#pragma once
// Registration: colored scans aligned into one frame.
//
// Pipeline per run (register_scans):
//   1. preprocess every scan: drop non-finite points, voxel downsample (mean color), statistical
//      outlier removal, normals;
//   2. estimate the overlap of every pair at the initial poses and order the scans by a maximum
//      spanning tree on it;
//   3. align each scan to the growing map, coarse to fine (GICP | NDT | point-to-plane ICP);
//   4. align each overlapping pair again (at the finest level, where the map left it; coarse to
//      fine when it moves far there) and solve a pose graph over those pairs (Gauss-Newton on
//      SE(3)), so that a loop of stations closes;
//   5. measure each scan against all the others at the final poses (one grid of every scan).
// Frames: T_world_scanner maps scanner coordinates to world; a pair result T_target_source maps
// source coordinates into the target's frame. Units: metres, radians.
#include <Eigen/Core>
#include <cmath>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "formats/cloud_io.hpp"
#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "formats/scan_set.hpp"
#include "formats/status.hpp"
#include "pipeline/register/registration_method.hpp"

namespace texgrid::pipeline {

namespace detail {
struct LevelCloud;
class NeighborGrid;
}

struct PreprocessConfig {
  double voxel_m = 0.05;         ///< [m] voxel edge of the finest level
  int outlier_neighbors = 16;    ///< neighbours for statistical outlier removal; 0 = off
  double outlier_stddev = 3.0;   ///< points farther than mean + k·stddev of the neighbour distance are dropped
  int normal_neighbors = 16;     ///< neighbours for the normal (PCA) estimate; 0 = no normals
  std::size_t min_points = 50;   ///< fewer finite points than this after preprocessing is an error
};

struct PairConfig {
  RegistrationMethod method = RegistrationMethod::kGicp;
  std::vector<double> levels_m = {0.4, 0.1, 0.05};  ///< [m] voxel edge per level, coarse to fine
  double correspondence_factor = 3.0;  ///< max correspondence distance = factor × level voxel
  int max_iterations = 40;             ///< per level
  /// GICP / ICP: a level's source of more points than this is evenly strided down to about this
  /// many (0: all points; NDT always uses all), and so is the sample the figures are measured on.
  /// A 5 cm lab scan has 236k points; 30k evenly spread fix its pose as well (the simulated lab's
  /// errors stay within 0.2 cm), and each pass over them costs an eighth. The real RGB-D frames
  /// (3-5 cm voxels) hold fewer and are aligned whole.
  std::size_t max_source_points = 30000;
  double inlier_factor = 2.0;          ///< fitness / RMSE inlier distance = factor × finest voxel
  double min_fitness = 0.3;            ///< below this fraction of inliers the pair failed
  double max_correction_m = 2.0;       ///< [m] a larger change from the initial guess = diverged
  double max_correction_rad = 0.7;     ///< [rad] idem for rotation
  /// GICP / ICP match a point only to target points whose normal faces its way (normals face each
  /// scan's origin: the clouds must be in scanner coordinates). Off, the two faces of a thin wall
  /// seen from either side are matched to each other and pull the scans apart by its thickness.
  bool match_facing = true;
  /// GICP / ICP at the finest level: Geman-McClure kernel scale = this × its voxel (0: plain least
  /// squares): correspondences across gaps and moved objects barely pull.
  double robust_factor = 1.0;
  /// GICP / ICP at the finest level: degeneracy-aware updates (Zhang et al. 2016, degeneracy.hpp): directions with
  /// information under this fraction of the largest take no step (0: off, reported only). GICP's
  /// plane regularisation leaves an in-plane shift about 1e-3 of a normal one.
  double degenerate_ratio = 0.003;
  /// [m], [rad] GICP / ICP: an alignment stops, failed ("moved beyond the stop distance"), as soon
  /// as a level's pose lies this far from where that level started (0: never): for a caller that
  /// aligns such a pair again coarse to fine, the rest of a level it would discard is not computed.
  double stop_beyond_m = 0.0;
  double stop_beyond_rad = 0.0;
  /// GICP / ICP: a level other than the finest has converged when a step moves less than this
  /// fraction of its voxel and turns less than that many radians per metre (0.4 m: 4 mm and
  /// 4 mrad): it only has to land within the next level's reach. The finest converges at steps of
  /// 1e-5 m and rad (gicp.hpp) or a flat cost. 0: all levels as the finest.
  double coarse_step_fraction = 0.01;
};

/// What one pairwise alignment did (small_gicp style: results are data).
struct RegistrationResult {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  bool converged = false;
  int iterations = 0;     ///< summed over levels
  /// Fraction of source points with a target point within the inlier distance; like rmse_m and
  /// overlap measured on the source's even sample of at most PairConfig::max_source_points.
  double fitness = 0.0;
  double rmse_m = 0.0;    ///< [m] RMSE of those inliers
  double overlap = 0.0;   ///< fraction of source points near the target at the final pose (2 × inlier distance)
  std::size_t inliers = 0;  ///< among the points measured
  Eigen::Matrix<double, 6, 6> information = Eigen::Matrix<double, 6, 6>::Zero();  ///< of T_target_source [rho, phi]
  /// The information's eigen-analysis at the finest level (GICP / ICP; NDT: of the point-to-point
  /// figure): how many directions are degenerate, which, and the smallest eigenvalue against the
  /// largest (rotation scaled by the source's RMS range, so both are per m²).
  int degenerate_directions = 0;
  std::string degenerate;          ///< e.g. "translation along (0.98, 0.10, 0.00)"; empty: none
  double smallest_eigenvalue = 0.0;
  double eigenvalue_ratio = 0.0;   ///< smallest / largest
  std::string failure;    ///< empty on success; otherwise why the pair failed ("diverged", "fitness 0.12 < 0.3")
  bool ok() const { return failure.empty(); }
};

struct RegistrationConfig {
  PreprocessConfig preprocess;
  PairConfig pair;
  double overlap_radius_m = 0.5;     ///< [m] radius of the overlap estimate at the initial poses
  double min_overlap = 0.05;         ///< pairs overlapping less are not aligned (fraction of the smaller scan)
  double map_voxel_m = 0.05;         ///< [m] voxel edge of the growing map
  bool global_refinement = true;     ///< pose graph over the overlapping pairs after the tree
  /// The pose graph's pairs: each scan with this many of its most overlapping others, or 0: every
  /// overlapping pair (the global refinement, and every pair in the report). n scans that all
  /// see each other are n² / 2 alignments; 3 halves that on the lab at the same accuracy.
  int graph_partners = 0;
  int graph_iterations = 20;         ///< Gauss-Newton iterations of the pose graph

  /// Trust region (trust_region.cpp): a scan may move from its initial pose by trust_sigmas of its
  /// stated uncertainty (ScanInput::sigma_m / sigma_rad, or these defaults: hand-placed stations);
  /// a larger move needs overwhelming evidence (its fit beats the initial pose's by trust_evidence,
  /// along no degenerate direction) and is otherwise refused: the scan keeps its initial pose and
  /// is flagged suspect. trust_sigmas 0: off.
  double trust_sigmas = 3.0;
  double default_sigma_m = 0.5;
  double default_sigma_rad = 10.0 * M_PI / 180.0;
  double trust_evidence = 0.25;
  /// Pose graph with robust edge weights (robust_pose_graph.hpp): least kernel scale on an edge's
  /// disagreement [m]; 0: 6 × the finest level's voxel (real pairs of RGB-D frames disagree by up
  /// to 0.2 m where they overlap little). A negative value: plain least squares.
  double graph_robust_scale_m = 0.0;
  /// A scan whose input states an uncertainty (ScanInput::sigma_m / sigma_rad: a known pose) is
  /// also a prior factor in the pose graph (pose_prior.hpp): held at its given pose with
  /// information 1 / sigma², so that the pairs move it only where they constrain it better.
  bool pose_priors = true;
  /// The pose graph holds the frame by the pose priors instead of the first scan (the anchor
  /// stays free, held by its own prior like the others): the frame is then the consensus of the
  /// known poses, not one of them. Set by register_without_poses when the first known pose
  /// disagreed with the others; without priors the anchor is held as before.
  bool anchor_by_priors = false;

  bool allow_partial = false;        ///< a failed scan is left out instead of failing the run
  bool refine = true;                ///< false: keep the initial poses (e.g. from targets), only report
};

struct ScanInput {
  std::string id;
  formats::ColorCloud cloud;                ///< scanner frame
  formats::Pose3 T_world_scanner = formats::Pose3::Identity();  ///< initial guess
  /// Stated uncertainty of the guess ([m], [rad]); 0: RegistrationConfig's default.
  double sigma_m = 0.0;
  double sigma_rad = 0.0;
};

struct ScanOutcome {
  std::string id;
  formats::Pose3 T_world_scanner = formats::Pose3::Identity();
  bool registered = false;   ///< false: left out (allow_partial), see `failure`
  std::string failure;
  RegistrationResult to_map;  ///< the alignment to the growing map (anchor: identity, converged)
  double final_fitness = 0.0; ///< against all other registered scans at the final poses (the even sample, as pairs)
  double final_rmse_m = 0.0;
  /// The final pose against the initial one: how far it moved, and that in units of the stated
  /// uncertainty (the larger of translation / sigma_m and rotation / sigma_rad).
  double moved_m = 0.0;
  double moved_rad = 0.0;
  double move_sigmas = 0.0;
  /// The alignment to the map moved the scan beyond the trust region without overwhelming
  /// evidence: it kept its initial pose (and the pose graph left it there).
  bool refused = false;
  /// The figures disagree (a move beyond the trust region, a large move along a degenerate
  /// direction, a pair that disagrees with the rest): the pose may be wrong whatever its fitness.
  bool suspect = false;
  std::string suspect_reason;
};

struct PairOutcome {
  std::size_t source = 0, target = 0;  ///< indices into the scans
  RegistrationResult result;
  bool used_in_graph = false;
  double weight = 1.0;          ///< the robust pose graph's weight of this edge (under 0.5: down-weighted)
  double disagreement_m = 0.0;  ///< the pair's own alignment against the final poses
};

struct RegistrationReport {
  RegistrationMethod method = RegistrationMethod::kGicp;
  std::vector<ScanOutcome> scans;  ///< same order as the input
  std::vector<PairOutcome> pairs;
  std::vector<std::size_t> order;  ///< the order scans were added to the map (first = anchor)
  double preprocess_seconds = 0.0;  ///< [s] wall time of step 1 (the rest of the run is alignment)
  /// [s] CPU time of step 1: user + system of all the process's threads (std::clock), so that a
  /// caller that runs nothing else meanwhile can tell the alignment's CPU from the preprocessing's.
  double preprocess_cpu_seconds = 0.0;
};

/// Drops non-finite points, voxel downsamples (mean color), removes statistical outliers and
/// estimates normals. Errors (kStageFailed) name `id`: empty scan, too few finite points.
Result<formats::ColorCloud> preprocess_scan(const formats::ColorCloud& cloud, const PreprocessConfig& config,
                                            std::string_view id);

/// Aligns `source` onto `target` (both preprocessed, each in its own frame) from the initial guess,
/// coarse to fine. Never throws on bad geometry: a failure is reported in `result.failure`.
RegistrationResult align_pair(const formats::ColorCloud& target, const formats::ColorCloud& source,
                              const formats::Pose3& T_target_source_guess, const PairConfig& config);

/// A cloud made ready for pairwise alignment once: thinned to every level of the config, with
/// per-point covariances, normals and a search tree per level. A scan is prepared once and then
/// shared by every pair it takes part in (as target or source).
struct PreparedCloud {
  formats::ColorCloud cloud;  ///< as given (preprocessed): the final figures are measured on it
  std::vector<std::shared_ptr<const detail::LevelCloud>> levels;  ///< coarse to fine, as config.levels_m
  std::shared_ptr<const detail::NeighborGrid> figures;  ///< over `cloud`, for the figures (null: made when needed)
};

PreparedCloud prepare_cloud(formats::ColorCloud cloud, const PairConfig& config);

/// The grid over `cloud` that align_prepared measures fitness and overlap on.
std::shared_ptr<const detail::NeighborGrid> figures_grid(const formats::ColorCloud& cloud, const PairConfig& config);
/// Every how-manieth of n source points an alignment or a measure takes (PairConfig::max_source_points).
std::size_t source_stride(std::size_t n, const PairConfig& config);
/// Index of the finest (smallest) of config.levels_m; 0 when there are none.
std::size_t finest_level_index(const PairConfig& config);

/// align_pair on prepared clouds. Levels of `config` the clouds were not prepared for are prepared
/// on the fly.
RegistrationResult align_prepared(const PreparedCloud& target, const PreparedCloud& source,
                                  const formats::Pose3& T_target_source_guess, const PairConfig& config);

/// Where the first (coarsest) level of `config` alone takes the guess: the pose only, neither measured nor
/// judged (a cheap look at the basin a guess falls into).
formats::Pose3 align_coarse(const PreparedCloud& target, const PreparedCloud& source,
                            const formats::Pose3& T_target_source_guess, const PairConfig& config);

/// Fraction of `source` points (moved by T_target_source) with a `target` point within radius_m.
double estimate_overlap(const formats::ColorCloud& target, const formats::ColorCloud& source,
                        const formats::Pose3& T_target_source, double radius_m);

/// The whole stage. The first scan is the anchor (its pose is kept). Errors (kStageFailed) name the
/// scan that failed, unless config.allow_partial (then the scan is marked not registered).
Result<RegistrationReport> register_scans(const std::vector<ScanInput>& scans, const RegistrationConfig& config,
                                          const formats::ProgressFn& progress = {});

/// The `registration:` block of a registered scans.yaml, registered scans only.
formats::RegistrationBlock to_registration_block(const RegistrationReport& report);

}  // namespace texgrid::pipeline
