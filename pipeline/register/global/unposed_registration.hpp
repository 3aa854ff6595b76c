#pragma once
// register_scans for scans without (all) initial poses: every pair (or, for many scans, a Scan
// Context shortlist of them) registered without a guess (global_align.hpp), verified by its fine alignment's fitness and by the cycles of the pair graph
// (pair_graph.hpp), the scans placed over a spanning tree of the verified pairs, then the usual
// register_scans from there (map, pose graph over the overlapping pairs). A scan that matches
// nothing reliably is left out and says why, never placed at a guess.
#include <optional>
#include <string>
#include <vector>

#include "pipeline/register/global/colored_refinement.hpp"
#include "pipeline/register/global/global_align.hpp"
#include "pipeline/register/global/scan_context.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline::global {

struct UnposedConfig {
  GlobalPairConfig features;
  /// Up to this many usable scans every pair is tried; beyond, each scan with its
  /// shortlist_partners most similar others by Scan Context (scan_context.hpp), plus every pair of
  /// scans whose poses are both known.
  std::size_t all_pairs_up_to = 30;
  std::size_t shortlist_partners = 6;
  ScanContextConfig shortlist;
  double cycle_shift_m = 0.25;         ///< [m] a triangle of right pairs closes within this ...
  double cycle_turn_rad = 3.0 * M_PI / 180.0;  ///< [rad] ... and this
  /// Colored scans: a refined pair whose color disagreement (color_agreement.hpp) exceeds this
  /// many times the median of the site's refined pairs (and color_floor) is dropped: look-alike
  /// parts of a site fit in geometry, not in color. 0: off.
  double color_factor = 3.0;
  double color_floor = 2.0;  ///< [0, 255] luminance: below this a pair always agrees
  /// A pair that fails at the site's feature voxel (no estimate, or its fine alignment fails) is
  /// tried once more with features at this many times that voxel: a small, mostly planar scene
  /// (RGB-D views of a desk) has too few distinct points at the finer scale. It is then verified
  /// like any other pair. 0: no second try.
  double retry_voxel_factor = 1.5;
  /// A pair that still fails is tried with the colour keypoints of the scans a camera took
  /// (image_features.hpp): a textured plane (posters on a wall) is flat to FPFH at every scale.
  bool image_keypoints = true;
  ImageFeatureConfig image;
  /// Colored scans: after the registration, each scan of unknown pose is aligned again by
  /// colored ICP (colored_refinement.hpp) at twice and once the finest level's voxel.
  bool colored_refinement = true;
  ColoredRefinementConfig colored;
};

/// One pair (i target, j source, i < j) as tried.
struct CandidatePair {
  std::size_t target = 0, source = 0;
  GlobalEstimate estimate;      ///< from the features (both poses known: from those poses)
  RegistrationResult refined;   ///< GICP from the estimate
  bool kept = false;            ///< used to place the scans
  std::string why;              ///< why not kept
};

struct UnposedReport {
  RegistrationReport registration;  ///< every input scan, in input order (left-out ones not registered)
  std::vector<CandidatePair> candidates;
  double feature_voxel_m = 0.0;
};

/// `known[k]`: scan k's pose when the input gave one (a prior: its initial guess, and the frame of
/// its group), nullopt otherwise (scans[k].T_world_scanner is not looked at then). Scans that
/// cannot be placed are reported with registered = false; the run fails (kStageFailed) only when
/// no scan can be registered at all. `levelling[k]` (empty, or one per scan): the rotation taking
/// scan k's coordinates to a frame whose z is the world's vertical; when every scan has one the
/// features are matched in those frames and the search is upright (x, y, z, yaw) whatever
/// unposed.features.upright says.
Result<UnposedReport> register_without_poses(const std::vector<ScanInput>& scans,
                                             const std::vector<std::optional<formats::Pose3>>& known,
                                             const RegistrationConfig& config, const UnposedConfig& unposed,
                                             const formats::ProgressFn& progress = {},
                                             const std::vector<Eigen::Matrix3d>& levelling = {});

/// The levelling rotation of a scan whose vertical is known from its pose: R_world_scanner without
/// its heading (Rz(-yaw) R, yaw the heading of the scanner's x axis).
Eigen::Matrix3d levelling_of(const formats::Pose3& T_world_scanner);

}  // namespace texgrid::pipeline::global
