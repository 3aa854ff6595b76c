#include "formats/rgbd_frames.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <opencv2/imgcodecs.hpp>

namespace texgrid::formats {
namespace fs = std::filesystem;
namespace {

constexpr const char* kDepthSuffix = ".depth.png";

/// Reads exactly `n` whitespace-separated finite numbers from a text file.
Result<std::vector<double>> read_numbers(const fs::path& path, std::size_t n) {
  std::ifstream in(path);
  if (!in) return BadInput(fmt::format("{}: cannot open", path.string()));
  std::vector<double> v;
  std::string token;
  while (in >> token) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(token, &used));
      if (used != token.size() || !std::isfinite(v.back())) throw std::invalid_argument(token);
    } catch (const std::exception&) {
      return BadInput(fmt::format("{}: value {}: '{}' is not a finite number", path.string(), v.size() + 1, token));
    }
  }
  if (v.size() != n) return BadInput(fmt::format("{}: expected {} numbers, found {}", path.string(), n, v.size()));
  return v;
}

std::optional<fs::path> sibling(const fs::path& dir, const std::string& name, std::initializer_list<const char*> suffixes) {
  std::error_code ec;
  for (const char* s : suffixes)
    if (fs::is_regular_file(dir / (name + s), ec)) return dir / (name + s);
  return std::nullopt;
}

bool ends_with(const std::string& s, const std::string& suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}

}  // namespace

Result<CameraIntrinsics> read_intrinsics(const fs::path& path) {
  auto v = read_numbers(path, 9);
  if (!v) return v.error();
  const auto& k = *v;
  if (k[0] <= 0.0 || k[4] <= 0.0 || k[1] != 0.0 || k[3] != 0.0 || k[8] != 1.0)
    return BadInput(fmt::format("{}: not a pinhole K matrix (fx 0 cx / 0 fy cy / 0 0 1 with fx, fy > 0)", path.string()));
  return CameraIntrinsics{k[0], k[4], k[2], k[5]};
}

Result<Pose3> read_pose_matrix(const fs::path& path) {
  auto v = read_numbers(path, 16);
  if (!v) return v.error();
  Eigen::Matrix4d M;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) M(r, c) = (*v)[4 * r + c];
  const Eigen::Matrix3d R = M.topLeftCorner<3, 3>();
  const double orth = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (orth > 1e-3 || R.determinant() < 0.0 || (M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9)
    return BadInput(fmt::format("{}: not a rigid transform (rotation off by {:.2g}, last row must be 0 0 0 1)",
                                path.string(), orth));
  Pose3 T = Pose3::Identity();
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();  // re-orthonormalized
  T.translation() = M.topRightCorner<3, 1>();
  return T;
}

Result<RgbdFolder> list_rgbd_folder(const fs::path& dir, int stride) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return BadInput(fmt::format("{}: not a folder", dir.string()));
  if (stride < 1) return BadInput(fmt::format("--stride must be at least 1 (got {})", stride));
  RgbdFolder folder;
  folder.dir = dir;
  auto k = read_intrinsics(dir / "camera-intrinsics.txt");
  if (!k) return k.error();
  folder.intrinsics = *k;
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (ends_with(file, kDepthSuffix)) names.push_back(file.substr(0, file.size() - std::string(kDepthSuffix).size()));
  }
  if (ec) return BadInput(fmt::format("{}: cannot list: {}", dir.string(), ec.message()));
  std::sort(names.begin(), names.end());
  for (std::size_t i = 0; i < names.size(); i += static_cast<std::size_t>(stride)) {
    const auto& name = names[i];
    folder.frames.push_back({name, dir / (name + kDepthSuffix), sibling(dir, name, {".color.png", ".color.jpg"}),
                             sibling(dir, name, {".pose.txt"})});
  }
  if (folder.frames.empty())
    return BadInput(fmt::format("{}: no depth frames (expected frame-N{} beside camera-intrinsics.txt)", dir.string(),
                                kDepthSuffix));
  return folder;
}

Result<RgbdFrame> read_rgbd_frame(const RgbdFrameFiles& files) {
  RgbdFrame frame;
  frame.name = files.name;
  const cv::Mat depth = cv::imread(files.depth.string(), cv::IMREAD_UNCHANGED);
  if (depth.empty()) return BadInput(fmt::format("{}: cannot read the depth image", files.depth.string()));
  if (depth.type() != CV_16UC1)
    return BadInput(fmt::format("{}: depth must be a 16-bit single-channel PNG (got {} channels, depth code {})",
                                files.depth.string(), depth.channels(), depth.depth()));
  frame.width = depth.cols;
  frame.height = depth.rows;
  frame.depth.resize(static_cast<std::size_t>(depth.total()));
  for (int r = 0; r < depth.rows; ++r)
    std::copy_n(depth.ptr<std::uint16_t>(r), depth.cols, frame.depth.begin() + static_cast<std::ptrdiff_t>(r) * depth.cols);
  if (files.color) {
    const cv::Mat bgr = cv::imread(files.color->string(), cv::IMREAD_COLOR);
    if (bgr.empty()) return BadInput(fmt::format("{}: cannot read the color image", files.color->string()));
    if (bgr.cols != depth.cols || bgr.rows != depth.rows)
      return BadInput(fmt::format("{}: color is {}x{} but depth {} is {}x{}", files.color->string(), bgr.cols, bgr.rows,
                                  files.depth.filename().string(), depth.cols, depth.rows));
    frame.color.reserve(frame.depth.size());
    for (int r = 0; r < bgr.rows; ++r)
      for (int c = 0; c < bgr.cols; ++c) {
        const auto& px = bgr.at<cv::Vec3b>(r, c);
        frame.color.push_back({px[2], px[1], px[0]});
      }
  }
  if (files.pose) {
    auto T = read_pose_matrix(*files.pose);
    if (!T) return T.error();
    frame.T_world_camera = *T;
  }
  return frame;
}

}  // namespace texgrid::formats
