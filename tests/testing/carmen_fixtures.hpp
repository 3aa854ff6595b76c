#pragma once
// The corrected CARMEN buildings (../shared/data/real/carmen_corrected) as localization cases with
// an independent map: the scans thinned to comparable steps, every other one builds the map, the
// rest are localized in it with degraded odometry; their corrected poses are the reference.
#include <filesystem>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "formats/grid2d.hpp"
#include "formats/robot_log.hpp"
#include "formats/trajectory.hpp"
#include "localize/core/localization_run.hpp"
#include "localize/core/odometry_degradation.hpp"
#include "localize/laser/log_map.hpp"
#include "testing/data_paths.hpp"

namespace texgrid::localize::carmen_fixtures {

inline const char* const kBuildings[] = {"aces-corrected.log.gz", "csail-corrected.log.gz",
                                         "freiburg-079-corrected.log.gz", "freiburg-101-corrected.log.gz",
                                         "orebro-corrected.log.gz"};

/// "aces", "csail", "freiburg-079", ... from the file name.
inline std::string building_name(const std::string& file) { return file.substr(0, file.find("-corrected")); }

inline std::filesystem::path building_path(const std::string& file) {
  return texgrid::testing::real_data("carmen_corrected") / file;
}

struct CarmenCase {
  formats::Grid2D map;          ///< from the even scans
  formats::RobotLog track;      ///< the odd scans, odometry degraded, the corrected poses as ground truth
  formats::Trajectory reference;  ///< their corrected poses
  std::vector<formats::Pose2> corrected;  ///< the same, per scan of track
  formats::Pose2 start() const { return formats::to_pose2(reference.front().pose); }
};

constexpr double kMaxRange = 20.0;  ///< [m] map and model (CARMEN's no-return readings are 32-82 m)

/// nullopt when the file is absent; throws std::runtime_error on a read or map error.
/// `scans`: the first N scans after thinning (0: all). `level` empty: odometry left as corrected.
inline std::optional<CarmenCase> load_case(const std::string& file, std::size_t scans, const std::string& level,
                                           std::uint64_t seed) {
  const auto path = building_path(file);
  if (!std::filesystem::exists(path)) return std::nullopt;
  auto read = formats::read_robot_log(path);
  if (!read.ok()) throw std::runtime_error(read.error().message);
  auto log = std::move(read.value());
  ensure_increasing_timestamps(log);  // CSAIL's repeat
  thin_scans(log, 0.3, 0.2);           // Freiburg 079 logs ten scans per metre, the others one or two
  if (scans > 0 && log.scans.size() > scans) log.scans.resize(scans);
  auto split = split_log(log);
  LogMapConfig map_config;
  map_config.max_range = kMaxRange;
  auto map = map_from_log(split.map, map_config);
  if (!map.ok()) throw std::runtime_error(map.error().message);
  CarmenCase c{std::move(map.value()), std::move(split.track), {}, {}};
  for (const auto& s : c.track.scans) {
    c.reference.push_back({s.t, formats::to_pose3(s.robot_pose)});
    c.corrected.push_back(s.robot_pose);
  }
  c.track.groundtruth = c.reference;  // convergence is then judged against the truth
  if (!level.empty()) {
    const auto degradation = odometry_degradation_level(level);
    if (!degradation) throw std::runtime_error("unknown degradation level " + level);
    degrade_scan_odometry(c.track, *degradation, seed);
  }
  return c;
}

}  // namespace texgrid::localize::carmen_fixtures
