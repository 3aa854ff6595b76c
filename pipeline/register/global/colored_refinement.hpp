#pragma once
// The last refinement of a registration without poses: each placed scan aligned again by colored
// ICP (colored_icp.hpp) to the scans it overlaps at their current poses, scan by scan in the map's
// order (the anchor stays), a few rounds. Flat scenes where GICP slides along the planes (RGB-D
// views of a wall, a desk) are held by their texture.
#include <cstddef>
#include <vector>

#include "formats/color_cloud.hpp"
#include "pipeline/register/colored_icp.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline::global {

struct ColoredRefinementConfig {
  int rounds = 2;
  ColoredIcpConfig icp;          ///< levels_m: set by the caller from the registration's finest level
  double max_move_m = 0.5;       ///< [m] a larger move is not taken (the scan keeps its pose) ...
  double max_turn_rad = 15.0 * M_PI / 180.0;  ///< [rad] ... nor a larger turn
};

/// Moves report.scans[k].T_world_scanner of every registered scan but the anchor (report.order's
/// first) and those with `fixed[k]`; `clouds[k]`: scan k preprocessed, in its scanner frame,
/// colored. Partners: the scan's pairs in report.pairs, or every other registered scan when it has
/// none. Returns how many scans moved.
std::size_t refine_with_color(const std::vector<formats::ColorCloud>& clouds, const std::vector<bool>& fixed,
                              RegistrationReport& report, const ColoredRefinementConfig& config);

}  // namespace texgrid::pipeline::global
