// PCL's NDT behind detail::align_level (GICP and point-to-plane ICP are texgrid's own, gicp.cpp).
// The only file of the module that includes pcl/registration (slow templates: keep it small).
#include <pcl/point_cloud.h>
#include <pcl/point_types.h>
#include <pcl/registration/ndt.h>

#include <algorithm>
#include <cmath>

#include "pipeline/register/pcl_backend.hpp"

namespace texgrid::pipeline::detail {
namespace {

/// Registration::nr_iterations_ is protected; every method counts into it.
template <class Reg>
struct Counted : Reg {
  int iterations() const { return this->nr_iterations_; }
};

template <class Point>
typename pcl::PointCloud<Point>::Ptr to_pcl(const formats::ColorCloud& cloud, const Eigen::Vector3f& shift) {
  auto out = pcl::make_shared<pcl::PointCloud<Point>>();
  out->resize(cloud.size());
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f p = cloud.points[i] - shift;
    auto& q = (*out)[i];
    q.x = p.x();
    q.y = p.y();
    q.z = p.z();
  }
  return out;
}

template <class Point, class Reg>
LevelAlignment run(Reg& reg, const formats::ColorCloud& target, const formats::ColorCloud& source,
                   const formats::Pose3& guess, const LevelParams& params) {
  // Work in a frame centred on the target: float precision stays good far from the origin.
  const Eigen::Vector3f shift = formats::compute_centroid(target);
  formats::Pose3 to_local = formats::Pose3::Identity();
  to_local.translation() = -shift.cast<double>();
  reg.setInputTarget(to_pcl<Point>(target, shift));
  reg.setInputSource(to_pcl<Point>(source, Eigen::Vector3f::Zero()));
  reg.setMaximumIterations(params.max_iterations);
  pcl::PointCloud<Point> aligned;
  reg.align(aligned, (to_local * guess).matrix().template cast<float>());
  LevelAlignment out;
  out.T_target_source = formats::Pose3(to_local.inverse() * reg.getFinalTransformation().template cast<double>());
  out.converged = reg.hasConverged() && out.T_target_source.matrix().allFinite();
  out.iterations = reg.iterations();
  return out;
}

}  // namespace

LevelAlignment align_level(const formats::ColorCloud& target, const formats::ColorCloud& source,
                           const formats::Pose3& guess, const LevelParams& params) {
  Counted<pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ>> ndt;
  ndt.setResolution(static_cast<float>(std::max(4.0 * params.voxel_m, 0.3)));
  ndt.setStepSize(0.1);
  ndt.setTransformationEpsilon(1e-5);
  return run<pcl::PointXYZ>(ndt, target, source, guess, params);
}

}  // namespace texgrid::pipeline::detail
