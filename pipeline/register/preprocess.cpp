// Scan preprocessing: finite points only, voxel grid (mean color), outliers out, normals in.
#include <fmt/format.h>

#include <algorithm>

#include "formats/cloud_ops.hpp"
#include "pipeline/register/pcl_backend.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline {
namespace {

/// The points whose coordinates are all finite, with their attributes.
formats::ColorCloud finite_points(const formats::ColorCloud& cloud) {
  formats::ColorCloud out;
  out.points.reserve(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    if (!cloud.points[i].allFinite()) continue;
    out.points.push_back(cloud.points[i]);
    if (cloud.has_colors()) out.colors.push_back(cloud.colors[i]);
    if (cloud.has_intensity()) out.intensity.push_back(cloud.intensity[i]);
  }
  return out;
}

formats::ColorCloud select(const formats::ColorCloud& cloud, const std::vector<std::size_t>& indices) {
  formats::ColorCloud out;
  out.points.reserve(indices.size());
  for (const auto i : indices) {
    out.points.push_back(cloud.points[i]);
    if (cloud.has_colors()) out.colors.push_back(cloud.colors[i]);
    if (cloud.has_normals()) out.normals.push_back(cloud.normals[i]);
    if (cloud.has_intensity()) out.intensity.push_back(cloud.intensity[i]);
  }
  return out;
}

}  // namespace

Result<formats::ColorCloud> preprocess_scan(const formats::ColorCloud& cloud, const PreprocessConfig& config,
                                            std::string_view id) {
  if (!cloud.valid()) return StageFailed(fmt::format("scan {}: attribute counts differ from the point count", id));
  if (cloud.empty()) return StageFailed(fmt::format("scan {}: empty scan (no points)", id));
  // A scan without NaNs (and without normals, which the copy drops) is thinned as it is, not copied
  // first: millions of points.
  const bool as_is = !cloud.has_normals() &&
                     std::all_of(cloud.points.begin(), cloud.points.end(), [](const auto& p) { return p.allFinite(); });
  const formats::ColorCloud finite_copy = as_is ? formats::ColorCloud{} : finite_points(cloud);
  const formats::ColorCloud& finite = as_is ? cloud : finite_copy;
  if (finite.size() < config.min_points)
    return StageFailed(fmt::format("scan {}: only {} finite points of {} (NaN/inf coordinates), need at least {}",
                                   id, finite.size(), cloud.size(), config.min_points));
  formats::ColorCloud out = config.voxel_m > 0.0 ? formats::voxel_downsample(finite, config.voxel_m) : finite;
  if (config.outlier_neighbors > 0 && out.size() > static_cast<std::size_t>(config.outlier_neighbors))
    out = select(out, detail::statistical_inliers(out, config.outlier_neighbors, config.outlier_stddev));
  if (out.size() < config.min_points)
    return StageFailed(fmt::format("scan {}: only {} points left after {} m voxels and outlier removal, need {}", id,
                                   out.size(), config.voxel_m, config.min_points));
  if (config.normal_neighbors > 0) out.normals = detail::estimate_normals(out, config.normal_neighbors);
  return out;
}

}  // namespace texgrid::pipeline
