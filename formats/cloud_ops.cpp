#include "formats/cloud_ops.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <numeric>
#include <stdexcept>

namespace texgrid::formats {
namespace {

/// Copies point i of `src` with all its attributes to the end of `dst`.
void append_point(const ColorCloud& src, std::size_t i, ColorCloud& dst) {
  dst.points.push_back(src.points[i]);
  if (src.has_colors()) dst.colors.push_back(src.colors[i]);
  if (src.has_normals()) dst.normals.push_back(src.normals[i]);
  if (src.has_intensity()) dst.intensity.push_back(src.intensity[i]);
}

using VoxelKey = std::array<std::int64_t, 3>;

VoxelKey voxel_key(const Eigen::Vector3f& p, double voxel_m) {
  return {static_cast<std::int64_t>(std::floor(double(p.x()) / voxel_m)),
          static_cast<std::int64_t>(std::floor(double(p.y()) / voxel_m)),
          static_cast<std::int64_t>(std::floor(double(p.z()) / voxel_m))};
}

/// Appends the mean of points order[begin, end) (one voxel) to `dst`.
void append_mean(const ColorCloud& src, const std::vector<std::size_t>& order, std::size_t begin, std::size_t end,
                 ColorCloud& dst) {
  Eigen::Vector3d p = Eigen::Vector3d::Zero(), n = Eigen::Vector3d::Zero(), rgb = Eigen::Vector3d::Zero();
  double intensity = 0.0;
  for (std::size_t k = begin; k < end; ++k) {
    const std::size_t i = order[k];
    p += src.points[i].cast<double>();
    if (src.has_colors()) rgb += Eigen::Vector3d(src.colors[i].r, src.colors[i].g, src.colors[i].b);
    if (src.has_normals()) n += src.normals[i].cast<double>();
    if (src.has_intensity()) intensity += src.intensity[i];
  }
  const double count = double(end - begin);
  dst.points.push_back((p / count).cast<float>());
  if (src.has_colors()) {
    const Eigen::Vector3d c = (rgb / count).array().round();
    dst.colors.push_back({std::uint8_t(c.x()), std::uint8_t(c.y()), std::uint8_t(c.z())});
  }
  if (src.has_normals()) dst.normals.push_back((n.norm() > 0.0 ? n.normalized() : n).cast<float>());
  if (src.has_intensity()) dst.intensity.push_back(float(intensity / count));
}

}  // namespace

ColorCloud crop(const ColorCloud& cloud, const Eigen::Vector3f& min, const Eigen::Vector3f& max) {
  ColorCloud out;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    if ((p.array() >= min.array()).all() && (p.array() <= max.array()).all()) append_point(cloud, i, out);
  }
  return out;
}

ColorCloud voxel_downsample(const ColorCloud& cloud, double voxel_m) {
  if (!(voxel_m > 0.0)) throw std::invalid_argument("voxel_downsample: voxel_m must be positive");
  std::vector<VoxelKey> keys(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) keys[i] = voxel_key(cloud.points[i], voxel_m);
  std::vector<std::size_t> order(cloud.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  // stable: points of one voxel are averaged in file order, so the result is bit-for-bit repeatable
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return keys[a] < keys[b]; });
  ColorCloud out;
  for (std::size_t begin = 0; begin < order.size();) {
    std::size_t end = begin + 1;
    while (end < order.size() && keys[order[end]] == keys[order[begin]]) ++end;
    append_mean(cloud, order, begin, end, out);
    begin = end;
  }
  return out;
}

ColorCloud transformed(const ColorCloud& cloud, const Pose3& T) {
  ColorCloud out = cloud;
  const Eigen::Matrix3d R = T.linear();
  for (auto& p : out.points) p = (T * p.cast<double>()).cast<float>();
  for (auto& n : out.normals) n = (R * n.cast<double>()).cast<float>();
  return out;
}

}  // namespace texgrid::formats
