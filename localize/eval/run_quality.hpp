#pragma once
// How good a localization run looks without a reference: when the particle set converged (and
// stayed so), how well the scans fit the map at the estimate, and whether the estimate moved in a
// way the odometry did not (a jump). All from the run, the log and the map; no ground truth.
#include <cmath>
#include <optional>
#include <span>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/laser/laser_beams.hpp"

namespace texgrid::localize {

struct RunQualityConfig {
  double converged_weight = 0.95;          ///< converged: this much of the weight near the mean ...
  double fit_sigmas = 2.0;                 ///< an end point fits within fit_sigmas * sigma_hit of a wall
  double jump_translation = 0.5;           ///< [m] estimate step off the odometry step by more: a jump
  double jump_rotation = 20.0 * M_PI / 180.0;  ///< [rad] ... or turned off it by more
};

/// Laser end points at a pose against the map's occupied cells.
struct ScanFit {
  std::size_t endpoints = 0;     ///< returning beams scored
  double fraction = 0.0;         ///< of the end points within the fit distance of an occupied cell
  double mean_distance = 0.0;    ///< [m] to the nearest occupied cell, clamped at the field's range
};

/// The distance field of a map, for scoring scans at poses (every beam of the scan, not a subset).
class ScanFitter {
 public:
  /// Fit distance: fit_sigmas * laser.sigma_hit. Distances are clamped at laser.max_distance; end
  /// points off the map count as that far.
  ScanFitter(const formats::Grid2D& map, const LaserModelConfig& laser, double fit_sigmas = 2.0);
  ScanFit fit(const formats::LaserScan& scan, const formats::Pose2& robot_pose) const;
  double fit_distance() const { return fit_distance_; }

 private:
  const formats::Grid2D* map_;
  LaserModelConfig laser_;
  std::vector<float> distance_;
  double fit_distance_;
};

/// The estimate's step against the odometry's, both in the robot frame of the previous update.
struct OdometryAgreement {
  double translation = 0.0;  ///< [m] distance between the two increments' end points
  double rotation = 0.0;     ///< [rad] absolute difference of the increments' turns
  bool jump = false;         ///< beyond RunQualityConfig's jump limits
};

OdometryAgreement odometry_agreement(const formats::Pose2& odometry_before, const formats::Pose2& odometry_after,
                                     const formats::Pose2& estimate_before, const formats::Pose2& estimate_after,
                                     const RunQualityConfig& config = {});

/// First index from which every value is >= threshold (to the end); nullopt when the last is below.
std::optional<std::size_t> first_index_staying_above(std::span<const double> values, double threshold);

struct UpdateQuality {
  double t = 0.0;                  ///< [s]
  ParticleSpread spread;           ///< around the weighted mean
  std::optional<ScanFit> fit;      ///< of the update's scan at the weighted mean (laser logs)
  OdometryAgreement odometry;      ///< the mean's step since the previous update vs the odometry's
};

struct RunQuality {
  std::vector<UpdateQuality> updates;          ///< updates[k - 1] is update k (step k of the run)
  /// First update from which converged_weight of the weight stays near the mean to the end, and
  /// after which the estimate makes no jump (a set that moves off the odometry did not stay).
  std::optional<std::size_t> converged_update;
  std::size_t scans_fitted = 0;
  double mean_fit = 0.0;                       ///< mean ScanFit::fraction over the fitted updates
  double mean_fit_distance = 0.0;              ///< [m] mean ScanFit::mean_distance
  std::optional<double> mean_fit_converged;    ///< mean ScanFit::fraction from converged_update on
  std::vector<std::size_t> jumps;              ///< update numbers whose step was flagged
};

/// `fitter` may be null (no scan fit). Step k >= 1 of `run` is update k.
RunQuality assess_run(const LocalizationResult& run, const formats::RobotLog& log, const ScanFitter* fitter,
                      const RunQualityConfig& config = {});

}  // namespace texgrid::localize
