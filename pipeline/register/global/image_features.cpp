// SIFT keypoints on a scan drawn from its sensor (image_features.hpp).
#include "pipeline/register/global/image_features.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

namespace texgrid::pipeline::global {
namespace {

constexpr int kDescriptorSize = 128;
constexpr int kEmpty = -1;

/// Rotation whose z is `axis` (unit): the image's viewing direction.
Eigen::Matrix3f view_rotation(const Eigen::Vector3f& axis) {
  Eigen::Vector3f x = Eigen::Vector3f::UnitX() - axis.x() * axis;
  if (x.norm() < 1e-3F) x = Eigen::Vector3f::UnitY() - axis.y() * axis;
  x.normalize();
  Eigen::Matrix3f R;  // rows: the view's axes in the scan's frame
  R.row(0) = x.transpose();
  R.row(1) = axis.cross(x).transpose();
  R.row(2) = axis.transpose();
  return R;
}

/// The pixel grid the points fall on: normalized image coordinates (x / z, y / z) scaled by 1 / pixel.
struct Grid {
  Eigen::Vector2f min = Eigen::Vector2f::Zero();
  float pixel = 1.0F;
  int width = 0, height = 0;
  int column(float u) const { return static_cast<int>((u - min.x()) / pixel); }
  int row(float v) const { return static_cast<int>((v - min.y()) / pixel); }
};

/// Pixels occupied by `uv` on `grid` (each point's pixel), capped per-pixel to the nearest point.
cv::Mat index_image(const std::vector<Eigen::Vector2f>& uv, const std::vector<float>& depth, const Grid& grid) {
  cv::Mat index(grid.height, grid.width, CV_32S, cv::Scalar(kEmpty));
  for (std::size_t i = 0; i < uv.size(); ++i) {
    const int c = grid.column(uv[i].x()), r = grid.row(uv[i].y());
    if (c < 0 || r < 0 || c >= grid.width || r >= grid.height) continue;
    int& cell = index.at<int>(r, c);
    if (cell == kEmpty || depth[i] < depth[static_cast<std::size_t>(cell)]) cell = static_cast<int>(i);
  }
  return index;
}

Grid grid_over(const Eigen::Vector2f& mn, const Eigen::Vector2f& mx, float pixel) {
  Grid g;
  g.min = mn;
  g.pixel = pixel;
  g.width = std::max(1, static_cast<int>(std::ceil((mx.x() - mn.x()) / pixel)) + 1);
  g.height = std::max(1, static_cast<int>(std::ceil((mx.y() - mn.y()) / pixel)) + 1);
  return g;
}

}  // namespace

ImageFeatures image_features(const formats::ColorCloud& cloud, const ImageFeatureConfig& config) {
  ImageFeatures out;
  if (!cloud.has_colors() || cloud.size() < 100) return out;
  Eigen::Vector3f mean = Eigen::Vector3f::Zero();
  for (const auto& p : cloud.points)
    if (p.allFinite() && p.norm() > 1e-6F) mean += p.normalized();
  if (mean.norm() < 1e-6F) return out;
  const Eigen::Vector3f axis = mean.normalized();
  const float min_cos = static_cast<float>(std::cos(config.max_half_angle_rad));
  const Eigen::Matrix3f R = view_rotation(axis);
  std::vector<Eigen::Vector2f> uv;
  std::vector<float> depth;
  std::vector<std::size_t> source_index;
  std::size_t outside = 0;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    if (!p.allFinite() || p.norm() < 1e-6F) continue;
    const Eigen::Vector3f q = R * p;
    if (q.z() < min_cos * p.norm()) {
      ++outside;
      continue;
    }
    uv.emplace_back(q.x() / q.z(), q.y() / q.z());
    depth.push_back(q.z());
    source_index.push_back(i);
  }
  if (uv.size() < 100 || outside * 100 > cloud.size()) return out;  // not a camera's view
  Eigen::Vector2f mn = uv.front(), mx = uv.front();
  for (const auto& u : uv) mn = mn.cwiseMin(u), mx = mx.cwiseMax(u);
  // One pixel per point: on the bounds first, then corrected by the share of the bounds the
  // points cover (a frame's valid depth rarely fills its rectangle).
  const float area = std::max(1e-12F, (mx - mn).prod());
  const auto n = static_cast<float>(uv.size());
  float pixel = std::sqrt(area / n);
  {
    const cv::Mat first = index_image(uv, depth, grid_over(mn, mx, pixel));
    const float covered = static_cast<float>(cv::countNonZero(first != kEmpty)) / n;
    pixel *= std::sqrt(std::clamp(covered, 0.05F, 1.0F));
  }
  pixel = std::max(pixel, std::sqrt(area / static_cast<float>(config.max_pixels)));
  const Grid grid = grid_over(mn, mx, pixel);
  const cv::Mat index = index_image(uv, depth, grid);
  cv::Mat gray(grid.height, grid.width, CV_8U, cv::Scalar(0));
  cv::Mat filled = index != kEmpty;
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c) {
      const int k = index.at<int>(r, c);
      if (k == kEmpty) continue;
      const auto& rgb = cloud.colors[source_index[static_cast<std::size_t>(k)]];
      gray.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(0.299 * rgb.r + 0.587 * rgb.g + 0.114 * rgb.b);
    }
  // Single empty pixels (between scan lines) take their neighbours' mean, so that SIFT sees no
  // speckle; keypoints only where the points are (the filled area, shrunk by 3 pixels).
  cv::Mat sum, count;
  cv::Mat grayf, maskf;
  gray.convertTo(grayf, CV_32F);
  filled.convertTo(maskf, CV_32F, 1.0 / 255.0);
  cv::boxFilter(grayf, sum, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
  cv::boxFilter(maskf, count, CV_32F, cv::Size(3, 3), cv::Point(-1, -1), false);
  for (int r = 0; r < grid.height; ++r)
    for (int c = 0; c < grid.width; ++c)
      if (!filled.at<std::uint8_t>(r, c) && count.at<float>(r, c) > 0.5F)
        gray.at<std::uint8_t>(r, c) = cv::saturate_cast<std::uint8_t>(sum.at<float>(r, c) / count.at<float>(r, c));
  cv::Mat mask = count > 0.5F;
  cv::erode(mask, mask, cv::getStructuringElement(cv::MORPH_RECT, cv::Size(7, 7)));
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
  cv::SIFT::create(config.max_keypoints)->detectAndCompute(gray, mask, keypoints, descriptors);
  for (std::size_t k = 0; k < keypoints.size(); ++k) {
    // The keypoint's 3D point: the nearest point drawn within a pixel of it.
    const int c0 = static_cast<int>(keypoints[k].pt.x), r0 = static_cast<int>(keypoints[k].pt.y);
    int best = kEmpty;
    float best_d = std::numeric_limits<float>::max();
    for (int r = std::max(0, r0 - 1); r <= std::min(grid.height - 1, r0 + 1); ++r)
      for (int c = std::max(0, c0 - 1); c <= std::min(grid.width - 1, c0 + 1); ++c) {
        const int i = index.at<int>(r, c);
        const float d = std::hypot(static_cast<float>(c) + 0.5F - keypoints[k].pt.x, static_cast<float>(r) + 0.5F - keypoints[k].pt.y);
        if (i != kEmpty && d < best_d) best = i, best_d = d;
      }
    if (best == kEmpty) continue;
    out.points.push_back(cloud.points[source_index[static_cast<std::size_t>(best)]]);
    const float* row = descriptors.ptr<float>(static_cast<int>(k));
    out.descriptors.insert(out.descriptors.end(), row, row + kDescriptorSize);
  }
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> image_matches(const ImageFeatures& source, const ImageFeatures& target,
                                                               double ratio) {
  if (source.points.size() < 2 || target.points.size() < 2) return {};
  const auto as_mat = [](const ImageFeatures& f) {
    return cv::Mat(static_cast<int>(f.points.size()), kDescriptorSize, CV_32F, const_cast<float*>(f.descriptors.data()));
  };
  const cv::Mat s = as_mat(source), t = as_mat(target);
  const auto best_passing = [ratio](const cv::Mat& query, const cv::Mat& train) {
    std::vector<std::vector<cv::DMatch>> knn;
    cv::BFMatcher(cv::NORM_L2).knnMatch(query, train, knn, 2);
    std::vector<int> out(static_cast<std::size_t>(query.rows), kEmpty);
    for (const auto& m : knn)
      if (m.size() == 2 && m[0].distance < ratio * m[1].distance) out[static_cast<std::size_t>(m[0].queryIdx)] = m[0].trainIdx;
    return out;
  };
  const auto s_to_t = best_passing(s, t), t_to_s = best_passing(t, s);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < s_to_t.size(); ++i)
    if (s_to_t[i] != kEmpty && t_to_s[static_cast<std::size_t>(s_to_t[i])] == static_cast<int>(i))
      out.emplace_back(i, static_cast<std::size_t>(s_to_t[i]));
  return out;
}

}  // namespace texgrid::pipeline::global
