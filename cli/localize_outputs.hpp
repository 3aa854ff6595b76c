#pragma once
// What `texgrid localize` writes under OUTDIR: trajectories, summary.json (always the run's quality;
// errors only against a reference) and plots/*.png.
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "cli/localize_options.hpp"
#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "localize/eval/run_quality.hpp"

namespace texgrid::cli {

/// Where the reference poses came from: nothing, the log folder's groundtruth.tum, --reference, or
/// the log's own poses (--reference-from-log).
struct ReferenceSource {
  std::string kind = "none";  ///< none | groundtruth | file | log | bag
  std::filesystem::path file; ///< the file read, if any
  bool present() const { return kind != "none"; }
};

/// One finished run and what it was run with.
struct LocalizeRun {
  const formats::Grid2D& map;
  const formats::RobotLog& log;  ///< log.groundtruth is the reference (empty without one)
  const localize::LocalizationResult& result;
  const localize::RunQuality& quality;
  ReferenceSource reference;
  std::optional<localize::OdometryNoiseConfig> odometry_noise;  ///< set when the odometry was degraded
  double fit_distance = 0.0;  ///< [m] ScanFitter::fit_distance
  std::vector<std::filesystem::path> motion_files;  ///< the motion.yaml files read, in order
};

/// Every name write_localize_outputs and the camera comparisons write under OUTDIR.
std::span<const std::string> localize_written();

Status write_localize_outputs(const LocalizeOptions& o, const LocalizeRun& run);

}  // namespace texgrid::cli
