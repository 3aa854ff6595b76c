#pragma once
// A global descriptor per scan to shortlist which pairs to try when there are too many for all of
// them: Scan Context (Kim & Kim, IROS 2018): the horizontal plane around the scanner cut into rings
// (range) and sectors (azimuth), each bin holding the greatest height of its points; two scans of
// one place match up to a yaw, found as the sector shift that minimises the column-wise cosine
// distance (Sec. III-B, Eq. 5-6). Needs scanner frames with z up (levelled scanners).
#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

namespace texgrid::pipeline::global {

struct ScanContextConfig {
  int rings = 20;
  int sectors = 60;
  double max_range_m = 20.0;  ///< [m] points farther (horizontally) are not binned
};

struct ScanContext {
  Eigen::MatrixXf bins;  ///< rings x sectors: the greatest height above the scan's lowest point; 0 = empty
};

ScanContext scan_context(const std::vector<Eigen::Vector3f>& points, const ScanContextConfig& config);

/// Mean over the sector columns both scans fill of 1 - cos(column a, column b), minimised over the
/// sector shifts of b (in [0, 1]; 1 when no column is filled in both). `best_shift`: the shift.
double scan_context_distance(const ScanContext& a, const ScanContext& b, int* best_shift = nullptr);

/// The pairs (i < j, sorted, each once) of every scan with its `partners` nearest others by
/// scan_context_distance.
std::vector<std::pair<std::size_t, std::size_t>> shortlist_pairs(const std::vector<ScanContext>& contexts,
                                                                 std::size_t partners);

}  // namespace texgrid::pipeline::global
