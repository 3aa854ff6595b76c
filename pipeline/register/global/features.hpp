#pragma once
// Local shape features for registration without a guess: FPFH (Rusu, Blodow, Beetz, ICRA 2009)
// on a voxel-thinned cloud, and mutual nearest neighbours in feature space. PCL does the work
// (pcl_features.cpp is the only file here that includes it).
#include <Eigen/Core>
#include <array>
#include <cstddef>
#include <utility>
#include <vector>

namespace texgrid::pipeline::global {

using Fpfh = std::array<float, 33>;

/// A scan's keypoints (every point of its thinned cloud that got a finite feature) and their FPFH.
struct ScanFeatures {
  double voxel_m = 0.0;
  std::vector<Eigen::Vector3f> points;  ///< the scan's own frame
  std::vector<Fpfh> features;           ///< one per point
};

/// FPFH of `points` (normals from PCA within normal_radius_m, facing the sensor at the origin;
/// histograms over feature_radius_m). Points whose normal or feature is not finite are dropped.
ScanFeatures compute_fpfh(const std::vector<Eigen::Vector3f>& points, double normal_radius_m, double feature_radius_m);

/// (source index, target index) of every pair that are each other's nearest neighbour in feature
/// space (exact search), in source order; not `mutual_only`: every point's nearest neighbour either
/// way (more right matches among more wrong ones, for the max clique to sort out).
std::vector<std::pair<std::size_t, std::size_t>> feature_matches(const std::vector<Fpfh>& source,
                                                                 const std::vector<Fpfh>& target, bool mutual_only = true);

}  // namespace texgrid::pipeline::global
