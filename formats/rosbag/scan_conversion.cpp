#include "formats/rosbag/scan_conversion.hpp"

#include <algorithm>
#include <cmath>

namespace texgrid::formats::rosbag {

bool is_upside_down(const Pose3& T_base_laser) { return T_base_laser.linear()(2, 2) < 0.0; }

LaserScan convert_scan(const LaserScanMsg& msg, const Pose3& T_base_laser, const Pose2& robot_pose, double t,
                       ScanConversionStats* stats) {
  LaserScan scan;
  scan.t = t;
  const std::size_t n = msg.ranges.size();
  double increment = msg.angle_increment;
  if (increment == 0.0 && n > 1) increment = (double(msg.angle_max) - msg.angle_min) / double(n - 1);
  // Upside down, a counter-clockwise bearing in the laser frame is clockwise on the floor.
  const double sign = is_upside_down(T_base_laser) ? -1.0 : 1.0;
  double start = sign * msg.angle_min;
  increment *= sign;
  scan.ranges.assign(msg.ranges.begin(), msg.ranges.end());
  if (increment < 0.0) {  // store increasing bearings: reverse the beams
    std::reverse(scan.ranges.begin(), scan.ranges.end());
    start += increment * double(n > 0 ? n - 1 : 0);
    increment = -increment;
  }
  scan.start_angle = start;
  scan.angular_resolution = increment;
  const bool max_known = std::isfinite(msg.range_max) && msg.range_max > 0.0f;
  float max_range = msg.range_max;
  if (!max_known) {  // no stated maximum: just beyond the farthest reading
    max_range = 0.0f;
    for (float r : msg.ranges)
      if (std::isfinite(r)) max_range = std::max(max_range, r);
    max_range = std::nextafter(max_range, INFINITY);
  }
  scan.max_range = max_range;
  std::size_t no_return = 0;
  for (float& r : scan.ranges) {
    const bool valid = std::isfinite(r) && r > 0.0f && r >= msg.range_min && r < max_range;
    if (!valid) r = max_range, ++no_return;
  }
  // The laser's x axis on the floor; for a mirrored laser to_pose2 keeps x, and the bearings flipped above.
  const Pose2 mount = to_pose2(T_base_laser);
  scan.robot_pose = robot_pose;
  scan.laser_pose = compose(robot_pose, mount);
  if (stats) stats->beams += n, stats->no_return += no_return;
  return scan;
}

}  // namespace texgrid::formats::rosbag
