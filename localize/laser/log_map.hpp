#pragma once
// A 2D occupancy map from a laser log with known poses (e.g. SLAM-corrected CARMEN logs): each
// beam marks the cells it crosses free (Bresenham) and its end cell occupied, in log-odds, then
// thresholds classify the cells (map_server's occupied/free thresholds).
#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/status.hpp"

namespace texgrid::localize {

struct LogMapConfig {
  double resolution = 0.05;      ///< [m/cell]
  double max_range = 0.0;        ///< [m] readings at or beyond are no return; 0: the scan's
  double free_range = 10.0;      ///< [m] no-return beams clear cells up to this distance
  double log_odds_hit = 0.85;    ///< logit(0.7)
  double log_odds_miss = -0.4;   ///< logit(0.4)
  double log_odds_min = -2.0, log_odds_max = 3.5;  ///< clamping
  double occupied_thresh = 0.65; ///< p above: occupied (map_server default)
  double free_thresh = 0.196;    ///< p below: free (map_server default)
  double margin = 1.0;           ///< [m] around the observed area
  std::size_t max_scans = 0;     ///< use only the first N scans; 0: all
};

/// Uses each scan's laser_pose as the known sensor pose. Fills cells and occupancy_probability
/// (0.5 where nothing was observed). Errors: no scans, or a map over 100 M cells.
Result<formats::Grid2D> map_from_log(const formats::RobotLog& log, const LogMapConfig& config = {});

/// A log split for an independent map: scans i with i % stride == 0 build the map, the others are
/// localized in it (the same building, not the same readings). Odometry readings, ground truth and
/// camera frames go with both halves.
struct LogSplit {
  formats::RobotLog map, track;
};
LogSplit split_log(const formats::RobotLog& log, std::size_t stride = 2);

}  // namespace texgrid::localize
