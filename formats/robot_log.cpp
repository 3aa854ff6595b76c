// The robot log directory (design.md LOGDIR/): log.clf (CARMEN), camera.yaml, images.csv
// (`timestamp,file`, paths relative to the folder), images/, groundtruth.tum.
#include "formats/robot_log.hpp"

#include <fmt/format.h>
#include <spdlog/spdlog.h>

#include <algorithm>
#include <fstream>

#include "formats/atomic_file.hpp"
#include "formats/text_tokens.hpp"

namespace texgrid::formats {
namespace fs = std::filesystem;
namespace {

/// images.csv: optional header `timestamp,file`, then `t,path` per line; every image must exist.
/// Appends the frames to log.images and the images, resolved against log.dir, to log.files.
Status read_images_csv(const fs::path& csv, RobotLog& log) {
  std::ifstream in(csv);
  if (!in) return BadInput(fmt::format("{}: cannot open", csv.string()));
  std::string line;
  for (std::size_t line_no = 1; std::getline(in, line); ++line_no) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (text::is_blank_or_comment(line)) continue;
    const auto comma = line.find(',');
    if (comma == std::string::npos)
      return BadInput(fmt::format("{}: line {}: expected 'timestamp,file', found no comma", csv.string(), line_no));
    const std::string_view t_text = std::string_view(line).substr(0, comma);
    std::string file = line.substr(comma + 1);
    file.erase(0, file.find_first_not_of(" \t"));
    CameraFrame frame;
    if (!text::parse_double(t_text, frame.t)) {
      if (line_no == 1 && t_text == "timestamp") continue;  // the header
      return BadInput(fmt::format("{}: line {}: timestamp {} is not a number", csv.string(), line_no, text::quote(t_text)));
    }
    if (file.empty()) return BadInput(fmt::format("{}: line {}: empty image file name", csv.string(), line_no));
    frame.file = file;
    std::error_code ec;
    const fs::path resolved = frame.file.is_absolute() ? frame.file : log.dir / frame.file;
    if (!fs::is_regular_file(resolved, ec))
      return BadInput(fmt::format("{}: line {}: image '{}' not found ({})", csv.string(), line_no, file, resolved.string()));
    log.images.push_back(std::move(frame));
    log.files.push_back(resolved);
  }
  return {};
}

Result<RobotLog> read_log_dir(const fs::path& dir) {
  std::error_code ec;
  fs::path clf = dir / "log.clf";
  if (!fs::is_regular_file(clf, ec) && fs::is_regular_file(dir / "log.clf.gz", ec)) clf = dir / "log.clf.gz";
  auto log = read_carmen_file(clf);
  if (!log) return log.error();
  log->dir = dir;
  log->files = {clf};
  if (fs::is_regular_file(dir / "camera.yaml", ec)) {
    auto camera = read_camera_config(dir / "camera.yaml");
    if (!camera) return camera.error();
    log->camera = *camera;
    log->files.push_back(dir / "camera.yaml");
  }
  if (fs::is_regular_file(dir / "images.csv", ec)) {
    log->files.push_back(dir / "images.csv");
    if (auto st = read_images_csv(dir / "images.csv", *log); !st) return st.error();
    const bool sorted = std::is_sorted(log->odometry.begin(), log->odometry.end(),
                                       [](const auto& a, const auto& b) { return a.t < b.t; });
    if (!sorted && !log->images.empty())
      spdlog::warn("{}: odometry is not time-ordered; camera frames get no odometry pose", clf.string());
    for (auto& frame : log->images)
      if (sorted) frame.robot_pose = interpolate_odometry(log->odometry, frame.t);
  }
  if (fs::is_regular_file(dir / "groundtruth.tum", ec)) {
    auto gt = read_tum(dir / "groundtruth.tum");
    if (!gt) return gt.error();
    log->groundtruth = std::move(gt).value();
    log->files.push_back(dir / "groundtruth.tum");
  }
  return log;
}

void write_robotlaser(std::ostream& out, const LaserScan& s) {
  const std::size_t n = s.ranges.size();
  const double fov = n > 1 ? s.angular_resolution * static_cast<double>(n - 1) : 0.0;
  out << fmt::format("ROBOTLASER1 0 {} {} {} {} 0.01 0 {} ", s.start_angle, fov, s.angular_resolution, s.max_range, n);
  for (float r : s.ranges) out << fmt::format("{} ", r);
  out << fmt::format("0 {} {} {} {} {} {} 0 0 0 0 0 {} texgrid {}\n", s.laser_pose.x, s.laser_pose.y, s.laser_pose.yaw,
                     s.robot_pose.x, s.robot_pose.y, s.robot_pose.yaw, s.t, s.t);
}

void write_odom(std::ostream& out, const OdometryReading& o) {
  out << fmt::format("ODOM {} {} {} {} {} 0 {} texgrid {}\n", o.pose.x, o.pose.y, o.pose.yaw, o.tv, o.rv, o.t, o.t);
}

}  // namespace

Pose2 interpolate_odometry(const std::vector<OdometryReading>& odometry, double t) {
  if (odometry.empty()) return {};
  if (t <= odometry.front().t) return odometry.front().pose;
  if (t >= odometry.back().t) return odometry.back().pose;
  const auto after = std::upper_bound(odometry.begin(), odometry.end(), t,
                                      [](double time, const OdometryReading& o) { return time < o.t; });
  const auto& b = *after;
  const auto& a = *(after - 1);
  const double span = b.t - a.t;
  const double f = span > 0.0 ? (t - a.t) / span : 0.0;
  return {a.pose.x + f * (b.pose.x - a.pose.x), a.pose.y + f * (b.pose.y - a.pose.y),
          wrap_angle(a.pose.yaw + f * wrap_angle(b.pose.yaw - a.pose.yaw))};
}

void write_carmen(std::ostream& out, const RobotLog& log) {
  out << "# texgrid robot log (CARMEN)\n# message formats defined: ODOM ROBOTLASER1\n";
  struct Event {
    double t;
    bool is_scan;
    std::size_t index;
  };
  std::vector<Event> events;
  events.reserve(log.odometry.size() + log.scans.size());
  for (std::size_t i = 0; i < log.odometry.size(); ++i) events.push_back({log.odometry[i].t, false, i});
  for (std::size_t i = 0; i < log.scans.size(); ++i) events.push_back({log.scans[i].t, true, i});
  std::stable_sort(events.begin(), events.end(), [](const Event& a, const Event& b) { return a.t < b.t; });
  for (const auto& e : events) {
    if (e.is_scan) write_robotlaser(out, log.scans[e.index]);
    else write_odom(out, log.odometry[e.index]);
  }
}

Result<RobotLog> read_robot_log(const fs::path& dir_or_log_file) {
  std::error_code ec;
  if (fs::is_directory(dir_or_log_file, ec)) return read_log_dir(dir_or_log_file);
  auto log = read_carmen_file(dir_or_log_file);
  if (!log) return log.error();
  log->dir = dir_or_log_file.has_parent_path() ? dir_or_log_file.parent_path() : fs::path(".");
  log->files = {dir_or_log_file};
  return log;
}

Status write_robot_log(const fs::path& dir, const RobotLog& log) {
  std::error_code ec;
  fs::create_directories(dir, ec);
  if (ec) return BadInput(fmt::format("{}: cannot create the log folder: {}", dir.string(), ec.message()));
  Status st = write_file_atomic(dir / "log.clf", [&](std::ostream& out) {
    write_carmen(out, log);
    return Status{};
  });
  if (st && !log.images.empty()) {
    st = write_file_atomic(dir / "images.csv", [&](std::ostream& out) {
      out << "timestamp,file\n";
      for (const auto& frame : log.images) out << fmt::format("{},{}\n", frame.t, frame.file.generic_string());
      return Status{};
    });
  }
  if (st && log.camera) st = write_camera_config(dir / "camera.yaml", *log.camera);
  if (st && !log.groundtruth.empty()) st = write_tum(dir / "groundtruth.tum", log.groundtruth);
  return st;
}

}  // namespace texgrid::formats
