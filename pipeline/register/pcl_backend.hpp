#pragma once
// The only door to PCL inside the register module: plain texgrid types in, plain types out.
// The two .cpp files behind it (pcl_align.cpp, pcl_preprocess.cpp) are the only ones that
// include PCL headers, so its slow templates compile in one place.
#include <cstddef>
#include <vector>

#include "formats/color_cloud.hpp"
#include "formats/pose.hpp"
#include "pipeline/register/registration.hpp"

namespace texgrid::pipeline::detail {

/// One level of one method: PCL's registration from the guess.
struct LevelAlignment {
  formats::Pose3 T_target_source = formats::Pose3::Identity();
  bool converged = false;
  int iterations = 0;
};

struct LevelParams {
  RegistrationMethod method = RegistrationMethod::kGicp;
  double voxel_m = 0.1;                 ///< [m] voxel edge of this level's clouds
  double max_correspondence_m = 0.3;    ///< [m]
  int max_iterations = 40;
};

/// One level of PCL's NDT (params.method is not looked at: GICP and ICP are texgrid's own, gicp.hpp).
LevelAlignment align_level(const formats::ColorCloud& target, const formats::ColorCloud& source,
                           const formats::Pose3& T_target_source_guess, const LevelParams& params);

/// Indices of the points kept by PCL's StatisticalOutlierRemoval (ascending).
std::vector<std::size_t> statistical_inliers(const formats::ColorCloud& cloud, int neighbors, double stddev_mul);

/// Unit normals from PCA over k neighbours, oriented towards the sensor at the origin of the
/// cloud's frame. Points without a normal get (0, 0, 1).
std::vector<Eigen::Vector3f> estimate_normals(const formats::ColorCloud& cloud, int neighbors);

}  // namespace texgrid::pipeline::detail
