#pragma once
// The seed paper's Fig. 3 measure: how far two localizers' trajectories are apart in X-Y, pose by
// pose, and its statistics over every pair of runs (one sensor's seeds x the reference's seeds)
// for each particle count.
#include <cstdint>
#include <string>
#include <vector>

#include "formats/status.hpp"
#include "formats/trajectory.hpp"
#include "localize/eval/eval.hpp"

namespace texgrid::localize {

struct PoseDisagreement {
  double t = 0.0;   ///< [s] timestamp of the estimated pose
  double xy = 0.0;  ///< [m] X-Y distance to the reference pose associated with it
};

/// One entry per estimated pose that has a reference pose within config.max_dt, in time order.
std::vector<PoseDisagreement> xy_disagreement(const formats::Trajectory& estimate,
                                              const formats::Trajectory& reference, const EvalConfig& config = {});

/// One localization run of a particle-count sweep.
struct SweepRun {
  std::string sensor;              ///< laser | camera | floorline
  int particles = 0;               ///< the particle count asked for
  std::uint64_t seed = 0;
  formats::Trajectory trajectory;  ///< the run's best-lineage trajectory
};

/// Fig. 3 for one particle count: over all poses of all (sensor run, reference run) pairs.
struct DisagreementStats {
  int particles = 0;
  std::size_t pairs = 0;   ///< sensor runs x reference runs
  std::size_t poses = 0;   ///< associated poses over all pairs
  double mean_xy = 0.0;    ///< [m]
  double stddev_xy = 0.0;  ///< [m] over all poses (the paper's error bars)
  double max_xy = 0.0;     ///< [m]
};

/// One entry per particle count for which both `sensor` and `reference` have runs, in increasing
/// particle count. StageFailed when there is no such count or a pair shares no timestamp.
Result<std::vector<DisagreementStats>> sweep_disagreement(const std::vector<SweepRun>& runs, const std::string& sensor,
                                                          const std::string& reference, const EvalConfig& config = {});

}  // namespace texgrid::localize
