// Missing texture on a fully scanned floor (issue 8): a floor plane at z = 0 (a voxel boundary, as
// in the simulated worlds) scanned from three stations 1.5 m high with 6 mm range noise, built into
// a textured grid and rendered from the robot's camera 19 cm above it. Range noise splits the
// floor into two patchy voxel layers whose one-voxel risers were seen by some stations only; they
// must not read as missing texture, or the camera filter delays nearly every resampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "localize/camera/camera_sensor_model.hpp"
#include "pipeline/grid/textured_grid.hpp"

namespace texgrid::localize {
namespace {

constexpr double kSide = 4.0;  ///< [m] the floor spans [0, kSide]^2

/// One station's floor points (sensor frame = world axes, origin at the station): a 360 x 75 degree
/// downward fan every 0.6 degrees, Gaussian range noise, a checker of colors on the floor.
formats::ColorCloud floor_scan(const Eigen::Vector3d& station, std::uint64_t seed) {
  formats::ColorCloud cloud;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.006);
  for (double az = 0.0; az < 360.0; az += 0.6) {
    for (double el = -85.0; el < -10.0; el += 0.6) {
      const double a = az * M_PI / 180.0, e = el * M_PI / 180.0;
      const Eigen::Vector3d dir(std::cos(e) * std::cos(a), std::cos(e) * std::sin(a), std::sin(e));
      const double range = -station.z() / dir.z();
      const Eigen::Vector3d hit = station + range * dir;
      if (hit.x() < 0.0 || hit.y() < 0.0 || hit.x() > kSide || hit.y() > kSide) continue;
      const Eigen::Vector3d p = (range + noise(rng)) * dir;
      const bool dark = (int(std::floor(hit.x() / 0.5)) + int(std::floor(hit.y() / 0.5))) % 2 == 0;
      cloud.points.push_back(p.cast<float>());
      cloud.colors.push_back(dark ? formats::Rgb{60, 70, 120} : formats::Rgb{200, 190, 150});
    }
  }
  return cloud;
}

render::VoxelScene scanned_floor() {
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, pipeline::GridConfig{});
  const Eigen::Vector3d stations[] = {{1.0, 1.0, 1.5}, {3.0, 1.5, 1.5}, {2.0, 3.2, 1.5}};
  std::uint64_t seed = 1;
  for (const auto& s : stations) {
    formats::Pose3 T = formats::Pose3::Identity();
    T.translation() = s;
    grid->insert_scan(floor_scan(s, seed++), T);
  }
  return render::VoxelScene::build(scene_input(grid->freeze())).value();
}

TEST(CameraFloor, FullyScannedFloorIsTexturedFromTheRobotCamera) {
  const CameraSensorModel model(scanned_floor());
  EXPECT_GT(model.scene().stats().riser_faces, 0u);  // the two-layer floor has risers
  formats::CameraConfig camera;                     // 320 x 240, 48 degrees, 19 cm high
  const render::Pinhole pinhole = render::Pinhole::from_camera(camera);
  std::size_t textured = 0, missing_texture = 0, worst_pose_missing = 0;
  for (const formats::Pose2 robot : {formats::Pose2{0.5, 0.5, 0.785}, formats::Pose2{2.0, 2.0, 0.0},
                                     formats::Pose2{2.0, 2.0, 1.571}, formats::Pose2{2.0, 2.0, 3.142},
                                     formats::Pose2{2.0, 2.0, -1.571}, formats::Pose2{3.5, 3.5, -2.356}}) {
    const auto view = model.render_view(model.camera_pose(robot, camera), pinhole);
    textured += view.textured;
    missing_texture += view.missing_texture;
    worst_pose_missing = std::max(worst_pose_missing, view.missing_texture);
  }
  ASSERT_GT(textured, 6u * 320u * 240u / 4u);  // the floor fills the lower part of every view
  // t1 (2.5 % of a view) must not be reached by a view of nothing but scanned floor.
  EXPECT_LT(double(missing_texture) / double(textured + missing_texture), 0.005);
  EXPECT_LT(double(worst_pose_missing) / double(pinhole.width * pinhole.height), 0.01);
}

TEST(CameraFloor, UnscannedFloorStaysMissingTexture) {
  // A riser is textured only when the voxel's top was observed: the same floor whose voxels were
  // seen from no face at all stays missing texture (the table-underside rule is unchanged).
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, pipeline::GridConfig{});
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = Eigen::Vector3d(2.0, 2.0, 1.5);
  grid->insert_scan(floor_scan(T.translation(), 9), T);
  auto input = scene_input(grid->freeze());
  for (auto& v : input.occupied) v.face_mask = 0;
  const CameraSensorModel model(render::VoxelScene::build(input).value());
  EXPECT_EQ(model.scene().stats().riser_faces, 0u);
  formats::CameraConfig camera;
  const auto view = model.render_view(model.camera_pose({2.0, 2.0, 0.3}, camera), render::Pinhole::from_camera(camera));
  EXPECT_EQ(view.textured, 0u);
  EXPECT_GT(view.missing_texture, view.pixels() / 4);
}

}  // namespace
}  // namespace texgrid::localize
