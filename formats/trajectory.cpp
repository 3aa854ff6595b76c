// TUM (`t tx ty tz qx qy qz qw`) and KITTI (3x4 row-major [R|t]) trajectories.
#include "formats/trajectory.hpp"

#include <fmt/format.h>

#include <fstream>
#include <string>

#include "formats/atomic_file.hpp"
#include "formats/text_tokens.hpp"

namespace texgrid::formats {
namespace {

constexpr double kUnitTolerance = 1e-3;  // |q| and R^T R may deviate this much from unit / identity

using LineParser = std::function<Status(const std::vector<std::string_view>& tokens, std::size_t line_no,
                                        std::size_t index, StampedPose& out)>;

/// Reads every non-blank, non-comment line through `parse`; errors get "source: line N: " prefixed.
Result<Trajectory> read_lines(std::istream& in, const std::string& source, const LineParser& parse) {
  Trajectory trajectory;
  std::string line;
  std::vector<std::string_view> tokens;
  std::size_t line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (text::is_blank_or_comment(line)) continue;
    text::split_tokens(line, tokens);
    StampedPose pose;
    if (auto st = parse(tokens, line_no, trajectory.size(), pose); !st)
      return BadInput(fmt::format("{}: line {}: {}", source, line_no, st.error().message));
    trajectory.push_back(pose);
  }
  if (in.bad()) return BadInput(fmt::format("{}: read error after line {}", source, line_no));
  return trajectory;
}

Status parse_numbers(const std::vector<std::string_view>& tokens, const char* const* names, std::size_t n,
                     double* values) {
  if (tokens.size() != n) {
    std::string expected;
    for (std::size_t i = 0; i < n; ++i) expected.append(i ? " " : "").append(names[i]);
    return BadInput(fmt::format("expected {} numbers ({}), found {} tokens", n, expected, tokens.size()));
  }
  for (std::size_t i = 0; i < n; ++i) {
    if (!text::parse_double(tokens[i], values[i]))
      return BadInput(fmt::format("field {} ({}): {} is not a finite number", i + 1, names[i], text::quote(tokens[i])));
  }
  return {};
}

Status parse_tum_line(const std::vector<std::string_view>& tokens, std::size_t, std::size_t, StampedPose& out) {
  static const char* const kNames[] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  double v[8];
  if (auto st = parse_numbers(tokens, kNames, 8, v); !st) return st;
  const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
  const double norm = q.norm();
  if (std::abs(norm - 1.0) > kUnitTolerance)
    return BadInput(fmt::format("quaternion (qx qy qz qw) has norm {:.6g}, expected 1 (within {})", norm, kUnitTolerance));
  out.t = v[0];
  out.pose = Pose3::Identity();
  out.pose.linear() = q.normalized().toRotationMatrix();
  out.pose.translation() = Eigen::Vector3d(v[1], v[2], v[3]);
  return {};
}

Status parse_kitti_line(const std::vector<std::string_view>& tokens, std::size_t, std::size_t index, StampedPose& out) {
  static const char* const kNames[] = {"r11", "r12", "r13", "tx", "r21", "r22", "r23", "ty", "r31", "r32", "r33", "tz"};
  double v[12];
  if (auto st = parse_numbers(tokens, kNames, 12, v); !st) return st;
  Eigen::Matrix3d R;
  R << v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10];
  const double deviation = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (deviation > kUnitTolerance || R.determinant() <= 0.0)
    return BadInput(fmt::format("rotation is not orthonormal (|R^T R - I| = {:.3g}, det = {:.4g})", deviation,
                                R.determinant()));
  out.t = static_cast<double>(index);
  out.pose = Pose3::Identity();
  out.pose.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  out.pose.translation() = Eigen::Vector3d(v[3], v[7], v[11]);
  return {};
}

Result<Trajectory> read_path(const std::filesystem::path& path,
                             Result<Trajectory> (*reader)(std::istream&, const std::string&)) {
  std::ifstream in(path);
  if (!in) return BadInput(fmt::format("{}: cannot open (missing or unreadable)", path.string()));
  return reader(in, path.string());
}

}  // namespace

Result<Trajectory> read_tum(std::istream& in, const std::string& source) { return read_lines(in, source, parse_tum_line); }
Result<Trajectory> read_tum(const std::filesystem::path& path) {
  return read_path(path, static_cast<Result<Trajectory> (*)(std::istream&, const std::string&)>(read_tum));
}

void write_tum(std::ostream& out, const Trajectory& trajectory) {
  out << "# timestamp tx ty tz qx qy qz qw\n";
  for (const auto& p : trajectory) {
    const Eigen::Quaterniond q(p.pose.linear());
    const Eigen::Vector3d t = p.pose.translation();
    out << fmt::format("{} {} {} {} {} {} {} {}\n", p.t, t.x(), t.y(), t.z(), q.x(), q.y(), q.z(), q.w());
  }
}
Status write_tum(const std::filesystem::path& path, const Trajectory& trajectory) {
  return write_file_atomic(path, [&](std::ostream& out) {
    write_tum(out, trajectory);
    return Status{};
  });
}

Result<Trajectory> read_kitti(std::istream& in, const std::string& source) {
  return read_lines(in, source, parse_kitti_line);
}
Result<Trajectory> read_kitti(const std::filesystem::path& path) {
  return read_path(path, static_cast<Result<Trajectory> (*)(std::istream&, const std::string&)>(read_kitti));
}

void write_kitti(std::ostream& out, const Trajectory& trajectory) {
  for (const auto& p : trajectory) {
    const Eigen::Matrix<double, 3, 4> M = p.pose.matrix().topRows<3>();
    out << fmt::format("{} {} {} {} {} {} {} {} {} {} {} {}\n", M(0, 0), M(0, 1), M(0, 2), M(0, 3), M(1, 0), M(1, 1),
                       M(1, 2), M(1, 3), M(2, 0), M(2, 1), M(2, 2), M(2, 3));
  }
}
Status write_kitti(const std::filesystem::path& path, const Trajectory& trajectory) {
  return write_file_atomic(path, [&](std::ostream& out) {
    write_kitti(out, trajectory);
    return Status{};
  });
}

}  // namespace texgrid::formats
