#pragma once
// Trajectory comparison in one frame (no alignment): poses associated by timestamp (nearest within
// a tolerance), XY disagreement (the seed paper's Fig. 3 measure), ATE RMSE, heading error.
#include "formats/status.hpp"
#include "formats/trajectory.hpp"

namespace texgrid::localize {

struct EvalConfig {
  double max_dt = 0.05;  ///< [s] association tolerance
};

struct TrajectoryErrors {
  std::size_t matched = 0;          ///< estimated poses with a reference pose within max_dt
  std::size_t unmatched = 0;
  double mean_xy = 0.0;             ///< [m]
  double max_xy = 0.0;              ///< [m]
  double ate_rmse = 0.0;            ///< [m] sqrt(mean squared XY error)
  double final_xy = 0.0;            ///< [m] at the last matched pose
  double mean_heading_deg = 0.0;    ///< [deg] mean absolute yaw difference
  double max_heading_deg = 0.0;     ///< [deg]
};

/// StageFailed when no pose can be associated.
Result<TrajectoryErrors> compare_trajectories(const formats::Trajectory& estimate,
                                              const formats::Trajectory& reference,
                                              const EvalConfig& config = {});

}  // namespace texgrid::localize
