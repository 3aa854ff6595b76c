#pragma once
// A robot run: odometry, 2D laser scans and camera frames with timestamps (design.md LOGDIR/).
// Read from a log directory (log.clf, camera.yaml, images.csv, groundtruth.tum) or a bare CARMEN log
// (plain or .gz; FLASER, ROBOTLASER1 and ODOM lines; other line types skipped).
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "formats/camera_config.hpp"
#include "formats/pose.hpp"
#include "formats/status.hpp"
#include "formats/trajectory.hpp"

namespace texgrid::formats {

struct OdometryReading {
  double t = 0.0;      ///< [s]
  Pose2 pose;          ///< odometry frame
  double tv = 0.0;     ///< [m/s]
  double rv = 0.0;     ///< [rad/s]
};

struct LaserScan {
  double t = 0.0;                  ///< [s]
  double start_angle = 0.0;        ///< [rad] bearing of ranges[0] in the laser frame
  double angular_resolution = 0.0; ///< [rad] between beams
  double max_range = 0.0;          ///< [m]; readings >= max_range are "no return"
  std::vector<float> ranges;       ///< [m]
  Pose2 laser_pose;                ///< laser in the odometry frame at t
  Pose2 robot_pose;                ///< robot base in the odometry frame at t (odometry)
  double bearing(std::size_t i) const { return start_angle + angular_resolution * double(i); }
};

struct CameraFrame {
  double t = 0.0;                  ///< [s]
  std::filesystem::path file;      ///< absolute, or relative to the log directory
  Pose2 robot_pose;                ///< odometry at t (read_robot_log interpolates it from the log's odometry)
};

struct RobotLog {
  std::vector<OdometryReading> odometry;
  std::vector<LaserScan> scans;
  std::vector<CameraFrame> images;
  std::optional<CameraConfig> camera;
  Trajectory groundtruth;          ///< empty when unknown
  std::filesystem::path dir;       ///< folder the log was read from
  /// What read_robot_log read (the CARMEN log; camera.yaml, images.csv, groundtruth.tum where a
  /// log folder has them) and every image images.csv lists, resolved; empty for a log made in memory.
  std::vector<std::filesystem::path> files;
};

Result<RobotLog> read_robot_log(const std::filesystem::path& dir_or_log_file);
/// CARMEN text (ODOM + ROBOTLASER1 lines, time-ordered) from a stream; `source` names it in errors.
Result<RobotLog> read_carmen(std::istream& in, const std::string& source);
/// A CARMEN log file, plain or gzipped (zlib, streamed line by line); errors name file and line.
/// FLASER geometry and max range as documented in formats/carmen.cpp (CARMEN's readlog.c rules).
Result<RobotLog> read_carmen_file(const std::filesystem::path& path);
/// ROBOTLASER1 + ODOM lines, merged in time order (ties: odometry first).
void write_carmen(std::ostream& out, const RobotLog& log);
/// Odometry pose at t: linear in x, y and yaw (shorter arc) between the readings around t, clamped
/// to the first/last reading outside their span. Needs time-sorted odometry; {} when empty.
Pose2 interpolate_odometry(const std::vector<OdometryReading>& odometry, double t);
/// Writes dir/log.clf, dir/images.csv, dir/camera.yaml, dir/groundtruth.tum (the ones present), each
/// atomically; creates dir. The image files themselves (dir/images/*.png) are the caller's to write.
Status write_robot_log(const std::filesystem::path& dir, const RobotLog& log);

}  // namespace texgrid::formats
