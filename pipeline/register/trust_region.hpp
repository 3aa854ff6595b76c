#pragma once
// Internal to register_scans: the trust region around each scan's initial pose and the verdict on
// each scan's final pose (suspect or not), from the figures that catch a slide along what the
// data leaves free: the move against the stated uncertainty, the alignment's degenerate
// directions and the pose graph's down-weighted pairs.
#include <cstddef>

#include "formats/pose.hpp"
#include "pipeline/register/multi_scan_stage.hpp"

namespace texgrid::pipeline::multi_scan {

struct Move {
  double translation_m = 0.0;
  double rotation_rad = 0.0;
  double sigmas = 0.0;  ///< max(translation / sigma_m, rotation / sigma_rad)
};

Move move_between(const formats::Pose3& from, const formats::Pose3& to, double sigma_m, double sigma_rad);

/// Scan k's stated uncertainty: its own, or the config's defaults.
Move sigma_of(const Stage& s, std::size_t k);

/// After scan k's alignment to `map` set out.T_world_scanner: a move beyond the trust region
/// without overwhelming evidence is refused (out keeps the initial pose, out.refused).
void apply_trust_region(const Stage& s, const PreparedCloud& map, std::size_t k, ScanOutcome& out);

/// After the final figures: every registered scan's move from its initial pose and its verdict.
void judge_scans(Stage& s);

}  // namespace texgrid::pipeline::multi_scan
