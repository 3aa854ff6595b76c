#pragma once
// Colour keypoints for scans a camera took (RGB-D frames): the scan's points seen from its sensor
// are drawn as a gray image (pinhole about their mean direction, one pixel per point), SIFT
// keypoints (Lowe, IJCV 2004) found there are lifted back to the 3D point under them, and two
// scans' keypoints are matched by Lowe's ratio test both ways. A wall of posters, flat to
// FPFH, is textured to this. OpenCV does the image work (image_features.cpp alone includes it).
#include <Eigen/Core>
#include <cstddef>
#include <utility>
#include <vector>

#include "formats/color_cloud.hpp"

namespace texgrid::pipeline::global {

struct ImageFeatureConfig {
  /// Only scans whose points lie within this angle of their mean direction from the sensor
  /// (cameras) are drawn; wider scans (terrestrial scanners) get no image keypoints.
  double max_half_angle_rad = 60.0 * M_PI / 180.0;
  int max_keypoints = 1000;    ///< SIFT's strongest
  double ratio = 0.8;          ///< Lowe's ratio test: best / second best descriptor distance
  std::size_t max_pixels = 1'000'000;  ///< the image is never larger (coarser pixels beyond)
};

/// A scan's keypoints: 3D points (the scan's frame) and their SIFT descriptors (128 floats each).
struct ImageFeatures {
  std::vector<Eigen::Vector3f> points;
  std::vector<float> descriptors;  ///< row-major, points.size() × 128
  bool empty() const { return points.empty(); }
};

/// Keypoints of a colored scan seen from its sensor at the origin; empty when it has no colors,
/// too few points or a view wider than max_half_angle_rad.
ImageFeatures image_features(const formats::ColorCloud& cloud, const ImageFeatureConfig& config = {});

/// (source index, target index) of the keypoints that pass the ratio test in both directions and
/// are each other's best match.
std::vector<std::pair<std::size_t, std::size_t>> image_matches(const ImageFeatures& source, const ImageFeatures& target,
                                                               double ratio);

}  // namespace texgrid::pipeline::global
