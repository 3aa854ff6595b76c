// PCL's statistical outlier removal and normal estimation behind the detail:: functions.
#include <pcl/features/normal_3d.h>
#include <pcl/filters/statistical_outlier_removal.h>
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/search/kdtree.h>

#include <cmath>

#include "pipeline/register/pcl_backend.hpp"

namespace texgrid::pipeline::detail {
namespace {

pcl::PointCloud<pcl::PointXYZ>::Ptr to_pcl_xyz(const formats::ColorCloud& cloud) {
  auto out = pcl::make_shared<pcl::PointCloud<pcl::PointXYZ>>();
  out->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const auto& p = cloud.points[i];
    (*out)[i] = pcl::PointXYZ(p.x(), p.y(), p.z());
  }
  return out;
}

}  // namespace

std::vector<std::size_t> statistical_inliers(const formats::ColorCloud& cloud, int neighbors, double stddev_mul) {
  pcl::StatisticalOutlierRemoval<pcl::PointXYZ> sor;
  sor.setInputCloud(to_pcl_xyz(cloud));
  sor.setMeanK(neighbors);
  sor.setStddevMulThresh(stddev_mul);
  pcl::Indices kept;
  sor.filter(kept);
  std::vector<std::size_t> out(kept.begin(), kept.end());
  std::sort(out.begin(), out.end());
  return out;
}

std::vector<Eigen::Vector3f> estimate_normals(const formats::ColorCloud& cloud, int neighbors) {
  pcl::NormalEstimation<pcl::PointXYZ, pcl::Normal> ne;
  ne.setInputCloud(to_pcl_xyz(cloud));
  ne.setSearchMethod(pcl::make_shared<pcl::search::KdTree<pcl::PointXYZ>>());
  ne.setKSearch(neighbors);
  ne.setViewPoint(0.0F, 0.0F, 0.0F);  // scanner frame: the sensor sits at the origin
  pcl::PointCloud<pcl::Normal> normals;
  ne.compute(normals);
  std::vector<Eigen::Vector3f> out(cloud.size(), Eigen::Vector3f::UnitZ());
  for (std::size_t i = 0; i < cloud.size() && i < normals.size(); ++i) {
    const Eigen::Vector3f n = normals[i].getNormalVector3fMap();
    if (n.allFinite() && n.squaredNorm() > 0.5F) out[i] = n.normalized();
  }
  return out;
}

}  // namespace texgrid::pipeline::detail
