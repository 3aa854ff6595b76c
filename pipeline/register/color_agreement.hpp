#pragma once
// Whether two aligned colored scans agree in color where they overlap: a geometric match of two
// look-alike parts of a site (a room's two halves under a half turn) fits in geometry and not in
// color. Brightness offsets between scans (exposure) cancel: each scan's matched luminance is
// taken relative to its own mean over the matches.
#include <cstddef>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"

namespace texgrid::pipeline {

/// Median over the matched points (every stride-th source point with a target point within
/// radius_m) of |luminance difference| [0, 255], each scan's mean over the matches removed; a
/// negative value when either scan has no color or fewer than 20 points match.
double color_disagreement(const formats::ColorCloud& target, const formats::ColorCloud& source,
                          const formats::Pose3& T_target_source, double radius_m, std::size_t stride = 1);

}  // namespace texgrid::pipeline
