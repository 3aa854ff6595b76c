// Missing texture on a fully scanned floor: a floor plane at z = 0 (a voxel boundary, as
// in the simulated worlds) scanned from three stations 1.5 m high with 6 mm range noise, built into
// a textured grid and rendered from the robot's camera 19 cm above it. Range noise splits the
// floor into two patchy voxel layers whose one-voxel risers were seen by some stations only; they
// must not read as missing texture, or the camera filter delays nearly every resampling.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "localize/camera/camera_sensor_model.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "testing/camera_room.hpp"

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

TEST(CameraFloor, CracksAtConcaveEdgesReadAsMissingOccupancyNotMissingTexture) {
  // The synthetic room, every face observed: its floor drawn half a voxel down into its voxels
  // (and with vertical_depths the walls half a voxel into theirs) leaves a strip at each floor-wall
  // edge that no face covers. The rays through it reach the wall's hidden inside: missing
  // occupancy (inpainted), never missing texture (which would delay resampling).
  formats::CameraConfig camera;
  const render::Pinhole pinhole = render::Pinhole::from_camera(camera);
  // 19 cm high, 0.5 m from the -x wall, looking at it and 15 degrees down: the floor-wall edge
  // runs across the view; the table (x >= 0.7 m) is behind the camera.
  const Eigen::Vector3d forward(-std::cos(0.26), 0.0, -std::sin(0.26));
  const formats::Pose3 T = test::look({0.5, 1.0, 0.19}, forward, {0.0, 1.0, 0.0});
  for (const bool vertical : {false, true}) {
    auto input = test::camera_room();
    input.surface_steps = false, input.vertical_depths = vertical;
    const auto view = render::render_voxels(render::VoxelScene::build(input).value(), pinhole, T);
    EXPECT_EQ(view.missing_texture, 0u) << "vertical_depths " << vertical;
    EXPECT_GT(view.missing_occupancy, 0u) << "vertical_depths " << vertical << ": the crack shows";
  }
}

TEST(CameraFloor, PatchworkFloorKeepsItsTopBesideAWallWithVerticalDepths) {
  // The room's floor split into two layers (columns x = 2, 3, 6, 7, ... one voxel lower): with
  // surface_steps and vertical_depths the upper floor voxel in the corner at the wall (x = 1)
  // also reads as a layer of the wall's patchwork; its top must stay drawn (it was dropped as a
  // "joining" face, a hole in the floor along every wall).
  auto input = test::camera_room_patchwork_floor();
  input.surface_steps = input.vertical_depths = true;
  const auto scene = render::VoxelScene::build(input).value();
  const render::Pinhole pinhole{8, 8, 8.0, 8.0, 4.0, 4.0};
  for (const double x : {0.075, 0.125, 1.0}) {  // beside the wall (upper layer), the lower layer, the middle
    const auto view = render::render_voxels(scene, pinhole, test::look({x, 0.5, 0.3}, {0, 0, -1}, {1, 0, 0}));
    EXPECT_EQ(view.classes.at<std::uint8_t>(4, 4), std::uint8_t(render::PixelClass::kTextured)) << "x " << x;
  }
}

}  // namespace
}  // namespace texgrid::localize
