// CARMEN logs (carmen.sourceforge.net/logger_playback.html), plain or gzipped, read line by line:
//   FLASER n r1..rn x y theta odom_x odom_y odom_theta timestamp host logger_timestamp
//   ROBOTLASER1 laser_type start_angle fov angular_resolution max_range accuracy remission_mode
//               n r1..rn m rem1..remm laser_x laser_y laser_theta robot_x robot_y robot_theta
//               tv rv forward_safety_dist side_safety_dist turn_axis timestamp host logger_timestamp
//   ODOM x y theta tv rv accel timestamp host logger_timestamp
// Other line types (PARAM, SYNC, NEFF, RAWLASER*, RLASER, ...) and `#` comments are skipped.
//
// FLASER carries no laser geometry. As CARMEN's readlog.c (carmen_string_to_robot_laser_message_orig):
// start_angle = -pi/2; angular resolution 1 deg for 180/181 beams, 0.5 deg for 360/361, 0.25 deg for
// 400/401, otherwise pi/(n-1). CARMEN assumes an 80 m maximum range; texgrid uses PARAM
// robot_front_laser_max when the log has it, and otherwise detects the saturation value real logs
// use for "no return" (50 m in ACES, 32.767 m in Orebro): when at least 0.2% of all readings lie
// within 0.1% of the log's largest reading, max_range is set just below it.
// Lines are kept in file order: real logs' timestamps are not always monotonic.
#include <fmt/format.h>
#include <zlib.h>

#include <algorithm>
#include <cerrno>
#include <cstring>
#include <memory>
#include <optional>

#include "formats/robot_log.hpp"
#include "formats/text_tokens.hpp"

namespace texgrid::formats {
namespace {

constexpr double kCarmenDefaultMaxRange = 80.0;  // [m] readlog.c
constexpr long long kMaxBeams = 100000;

double carmen_angle_increment(std::size_t n) {
  if (n == 180 || n == 181) return M_PI / 180.0;
  if (n == 360 || n == 361) return M_PI / 360.0;
  if (n == 400 || n == 401) return M_PI / 720.0;
  return n > 1 ? M_PI / static_cast<double>(n - 1) : M_PI;
}

class CarmenParser {
 public:
  explicit CarmenParser(std::string source) : source_(std::move(source)) {}

  Status parse_line(std::string_view line, std::size_t line_no) {
    if (text::is_blank_or_comment(line)) return {};
    text::split_tokens(line, tokens_);
    const std::string_view type = tokens_[0];
    Status st;
    if (type == "FLASER") st = flaser();
    else if (type == "ROBOTLASER1") st = robotlaser();
    else if (type == "ODOM") st = odom();
    else if (type == "PARAM") param();
    if (!st) return BadInput(fmt::format("{}: line {}: {}: {}", source_, line_no, type, st.error().message));
    return {};
  }

  RobotLog finish() {
    if (!flaser_scans_.empty()) {
      const double max_range = front_laser_max_ ? *front_laser_max_ : flaser_max_range();
      for (std::size_t i : flaser_scans_) log_.scans[i].max_range = max_range;
    }
    return std::move(log_);
  }

 private:
  Status number(std::size_t i, const char* field, double& out) const {
    if (text::parse_double(tokens_[i], out)) return {};
    return BadInput(fmt::format("token {} ({}): {} is not a finite number", i + 1, field, text::quote(tokens_[i])));
  }
  Status count(std::size_t i, const char* field, std::size_t& out) const {
    long long v = 0;
    if (!text::parse_int(tokens_[i], v) || v < 0 || v > kMaxBeams)
      return BadInput(fmt::format("token {} ({}): {} is not a count in 0..{}", i + 1, field, text::quote(tokens_[i]), kMaxBeams));
    out = static_cast<std::size_t>(v);
    return {};
  }
  Status expect_tokens(std::size_t expected, const char* layout) const {
    if (tokens_.size() == expected) return {};
    return BadInput(fmt::format("expected {} tokens ({}), found {}", expected, layout, tokens_.size()));
  }
  Status pose(std::size_t i, const char* field, Pose2& out) const {
    Status st = number(i, field, out.x);
    if (st) st = number(i + 1, field, out.y);
    if (st) st = number(i + 2, field, out.yaw);
    return st;
  }
  Status ranges(std::size_t first, std::size_t n, LaserScan& scan) const {
    scan.ranges.resize(n);
    for (std::size_t k = 0; k < n; ++k) {
      double r = 0.0;
      if (auto st = number(first + k, "range", r); !st) return st;
      scan.ranges[k] = static_cast<float>(r);
    }
    return {};
  }

  Status flaser() {
    std::size_t n = 0;
    if (tokens_.size() < 2) return expect_tokens(2, "FLASER n ...");
    if (auto st = count(1, "n", n); !st) return st;
    if (auto st = expect_tokens(n + 11, "FLASER n r1..rn x y theta odom_x odom_y odom_theta t host logger_t"); !st) return st;
    LaserScan scan;
    scan.start_angle = -M_PI / 2.0;
    scan.angular_resolution = carmen_angle_increment(n);
    scan.max_range = kCarmenDefaultMaxRange;
    Status st = ranges(2, n, scan);
    if (st) st = pose(2 + n, "laser pose", scan.laser_pose);
    if (st) st = pose(5 + n, "odometry pose", scan.robot_pose);
    if (st) st = number(8 + n, "timestamp", scan.t);
    if (!st) return st;
    flaser_scans_.push_back(log_.scans.size());
    log_.scans.push_back(std::move(scan));
    return {};
  }

  Status robotlaser() {
    std::size_t n = 0, m = 0;
    const char* layout = "ROBOTLASER1 type start fov res max_range accuracy remission_mode n r1..rn m rem1..remm "
                         "laser_x laser_y laser_theta robot_x robot_y robot_theta tv rv fsd ssd turn_axis t host logger_t";
    if (tokens_.size() < 9) return expect_tokens(9, layout);
    if (auto st = count(8, "num_readings", n); !st) return st;
    if (tokens_.size() < 10 + n) return expect_tokens(n + 24, layout);
    if (auto st = count(9 + n, "num_remissions", m); !st) return st;
    if (auto st = expect_tokens(n + m + 24, layout); !st) return st;
    LaserScan scan;
    double unused = 0.0;
    Status st = number(2, "start_angle", scan.start_angle);
    if (st) st = number(3, "field_of_view", unused);
    if (st) st = number(4, "angular_resolution", scan.angular_resolution);
    if (st) st = number(5, "maximum_range", scan.max_range);
    if (st) st = ranges(9, n, scan);
    for (std::size_t k = 0; st && k < m; ++k) st = number(10 + n + k, "remission", unused);
    const std::size_t p = 10 + n + m;
    if (st) st = pose(p, "laser pose", scan.laser_pose);
    if (st) st = pose(p + 3, "robot pose", scan.robot_pose);
    for (std::size_t k = 6; st && k < 11; ++k) st = number(p + k, "velocity/safety field", unused);
    if (st) st = number(p + 11, "timestamp", scan.t);
    if (!st) return st;
    log_.scans.push_back(std::move(scan));
    return {};
  }

  Status odom() {
    if (auto st = expect_tokens(10, "ODOM x y theta tv rv accel t host logger_t"); !st) return st;
    OdometryReading o;
    double accel = 0.0;
    Status st = pose(1, "pose", o.pose);
    if (st) st = number(4, "tv", o.tv);
    if (st) st = number(5, "rv", o.rv);
    if (st) st = number(6, "accel", accel);
    if (st) st = number(7, "timestamp", o.t);
    if (!st) return st;
    log_.odometry.push_back(o);
    return {};
  }

  void param() {
    double v = 0.0;
    if (tokens_.size() >= 3 && tokens_[1] == "robot_front_laser_max" && text::parse_double(tokens_[2], v) && v > 0.0)
      front_laser_max_ = v;
  }

  /// CARMEN's default, or the saturation value when the readings pile up at the log's maximum.
  double flaser_max_range() const {
    float largest = 0.0f;
    std::size_t total = 0;
    for (std::size_t i : flaser_scans_) {
      for (float r : log_.scans[i].ranges) largest = std::max(largest, r);
      total += log_.scans[i].ranges.size();
    }
    if (largest <= 0.0f || largest >= kCarmenDefaultMaxRange) return kCarmenDefaultMaxRange;
    const float band = largest * 0.999f;
    std::size_t at_max = 0;
    for (std::size_t i : flaser_scans_)
      for (float r : log_.scans[i].ranges) at_max += r >= band;
    return static_cast<double>(at_max) >= 0.002 * static_cast<double>(total) ? band : kCarmenDefaultMaxRange;
  }

  std::string source_;
  RobotLog log_;
  std::vector<std::string_view> tokens_;
  std::optional<double> front_laser_max_;
  std::vector<std::size_t> flaser_scans_;
};

}  // namespace

Result<RobotLog> read_carmen(std::istream& in, const std::string& source) {
  CarmenParser parser(source);
  std::string line;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    if (auto st = parser.parse_line(line, ++line_no); !st) return st.error();
  }
  if (in.bad()) return BadInput(fmt::format("{}: read error after line {}", source, line_no));
  return parser.finish();
}

Result<RobotLog> read_carmen_file(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) return BadInput(fmt::format("{}: no such log file", path.string()));
  // gzopen reads plain text transparently, so one path serves .clf, .log and .log.gz
  std::unique_ptr<gzFile_s, int (*)(gzFile)> file(gzopen(path.c_str(), "rb"), gzclose);
  if (!file) return BadInput(fmt::format("{}: cannot open: {}", path.string(), std::strerror(errno)));
  gzbuffer(file.get(), 1 << 17);
  CarmenParser parser(path.string());
  std::string line;
  std::vector<char> buffer(1 << 16);
  std::size_t line_no = 0;
  while (gzgets(file.get(), buffer.data(), static_cast<int>(buffer.size())) != nullptr) {
    const std::size_t len = std::strlen(buffer.data());
    line.append(buffer.data(), len);
    if (len > 0 && buffer[len - 1] != '\n' && !gzeof(file.get())) continue;  // a line longer than the buffer
    if (auto st = parser.parse_line(line, ++line_no); !st) return st.error();
    line.clear();
  }
  int err = Z_OK;
  const char* message = gzerror(file.get(), &err);
  if (err != Z_OK && err != Z_STREAM_END)
    return BadInput(fmt::format("{}: after line {}: corrupt or truncated gzip data: {}", path.string(), line_no, message));
  if (!line.empty()) {
    if (auto st = parser.parse_line(line, ++line_no); !st) return st.error();
  }
  return parser.finish();
}

}  // namespace texgrid::formats
