// PCL's normal estimation, FPFHEstimation and a FLANN kd-tree over the histograms (features.hpp).
// The OpenMP variants compute each point on its own: the same values on any number of threads.
#include <pcl/features/fpfh_omp.h>
#include <pcl/features/normal_3d_omp.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>
#include <tbb/blocked_range.h>
#include <tbb/parallel_for.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "pipeline/register/global/features.hpp"

namespace texgrid::pipeline::global {
namespace {

pcl::PointCloud<pcl::FPFHSignature33>::Ptr to_pcl(const std::vector<Fpfh>& features) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::FPFHSignature33>>();
  out->resize(features.size());
  for (std::size_t i = 0; i < features.size(); ++i) std::copy(features[i].begin(), features[i].end(), (*out)[i].histogram);
  return out;
}

/// Index of each query's nearest neighbour among the tree's points.
std::vector<std::size_t> nearest(const pcl::PointCloud<pcl::FPFHSignature33>::Ptr& tree_points,
                                 const pcl::PointCloud<pcl::FPFHSignature33>& queries) {
  pcl::KdTreeFLANN<pcl::FPFHSignature33> tree;
  tree.setInputCloud(tree_points);
  std::vector<std::size_t> out(queries.size());
  // Queries are independent and the tree is read-only (PCL's OpenMP features share one tree too).
  tbb::parallel_for(tbb::blocked_range<std::size_t>(0, queries.size(), 256), [&](const auto& r) {
    pcl::Indices index(1);
    std::vector<float> distance(1);
    for (std::size_t i = r.begin(); i < r.end(); ++i)
      out[i] = tree.nearestKSearch(queries[i], 1, index, distance) > 0 ? static_cast<std::size_t>(index[0])
                                                                       : std::numeric_limits<std::size_t>::max();
  });
  return out;
}

}  // namespace

ScanFeatures compute_fpfh(const std::vector<Eigen::Vector3f>& points, double normal_radius_m, double feature_radius_m) {
  if (!(normal_radius_m > 0.0 && feature_radius_m > 0.0) || points.empty()) return {};
  auto cloud = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  cloud->resize(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) (*cloud)[i] = pcl::PointXYZ(points[i].x(), points[i].y(), points[i].z());
  auto tree = pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>();
  auto normals = pcl::make_shared<pcl::PointCloud<pcl::Normal>>();
  pcl::NormalEstimationOMP<pcl::PointXYZ, pcl::Normal> ne(0);  // 0: every core
  ne.setInputCloud(cloud);
  ne.setSearchMethod(tree);
  ne.setRadiusSearch(normal_radius_m);
  ne.setViewPoint(0.0F, 0.0F, 0.0F);  // scanner frame: the sensor sits at the origin
  ne.compute(*normals);
  pcl::PointCloud<pcl::FPFHSignature33> fpfh;
  pcl::FPFHEstimationOMP<pcl::PointXYZ, pcl::Normal, pcl::FPFHSignature33> fe(0);
  fe.setInputCloud(cloud);
  fe.setInputNormals(normals);
  fe.setSearchMethod(tree);
  fe.setRadiusSearch(feature_radius_m);
  fe.compute(fpfh);
  ScanFeatures out;
  for (std::size_t i = 0; i < points.size() && i < fpfh.size(); ++i) {
    const auto& n = (*normals)[i];
    if (!std::isfinite(n.normal_x) || !std::isfinite(n.normal_y) || !std::isfinite(n.normal_z)) continue;
    Fpfh f;
    std::copy(std::begin(fpfh[i].histogram), std::end(fpfh[i].histogram), f.begin());
    if (!std::all_of(f.begin(), f.end(), [](float v) { return std::isfinite(v); })) continue;
    if (std::all_of(f.begin(), f.end(), [](float v) { return v == 0.0F; })) continue;  // no neighbours
    out.points.push_back(points[i]);
    out.features.push_back(f);
  }
  return out;
}

std::vector<std::pair<std::size_t, std::size_t>> feature_matches(const std::vector<Fpfh>& source,
                                                                 const std::vector<Fpfh>& target, bool mutual_only) {
  if (source.empty() || target.empty()) return {};
  const auto s = to_pcl(source), t = to_pcl(target);
  const auto s_to_t = nearest(t, *s), t_to_s = nearest(s, *t);
  std::vector<std::pair<std::size_t, std::size_t>> out;
  for (std::size_t i = 0; i < s_to_t.size(); ++i)
    if (s_to_t[i] < t_to_s.size() && (!mutual_only || t_to_s[s_to_t[i]] == i)) out.emplace_back(i, s_to_t[i]);
  if (!mutual_only)
    for (std::size_t j = 0; j < t_to_s.size(); ++j)
      if (t_to_s[j] < s_to_t.size() && s_to_t[t_to_s[j]] != j) out.emplace_back(t_to_s[j], j);
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace texgrid::pipeline::global
