// Rendering a textured voxel grid: merged faces, pixel classes (textured table top, never-observed
// underside, hole to unknown space, outside the map), faces drawn where the surface likely is and
// one-sided, general pinhole intrinsics, bad inputs.
#include <gtest/gtest.h>

#include "render/voxel_render.hpp"
#include "testing/camera_room.hpp"

namespace texgrid::render {
namespace {

using Eigen::Vector3d;
using test::look;

const VoxelScene& room() {
  static const VoxelScene scene = VoxelScene::build(test::camera_room()).value();
  return scene;
}

PixelClass centre(const VoxelView& v) { return PixelClass(v.classes.at<std::uint8_t>(v.classes.rows / 2, v.classes.cols / 2)); }

TEST(VoxelScene, MergesCoplanarFaces) {
  const auto& s = room().stats();
  EXPECT_GT(s.exposed_faces, 6000u);
  EXPECT_LT(s.quads, s.exposed_faces / 20);  // random colors do not stop merging: colors are looked up per hit
  EXPECT_GT(s.boundary_faces, 0u);            // the hole
  EXPECT_EQ(room().state({5, 5, 5}), VoxelState::kFree);
  EXPECT_EQ(room().state({0, 5, 5}), VoxelState::kOccupied);
  EXPECT_EQ(room().state({39, 20, 8}), VoxelState::kUnknown);
  EXPECT_EQ(room().state({-5, 5, 5}), VoxelState::kUnknown);
}

TEST(VoxelRender, TableTopFromAboveIsTexturedWithTheVoxelColor) {
  const Pinhole cam{64, 48, 60.0, 60.0, 32.0, 24.0};
  const auto view = render_voxels(room(), cam, look({1.0, 1.0, 0.8}, {0, 0, -1}, {1, 0, 0}));
  EXPECT_EQ(view.textured, view.pixels());
  // The centre ray hits voxel (20, 20, 8)'s top face (drawn at z = 0.425) at a voxel corner,
  // so check a pixel just off it against the voxel it must see.
  const auto in = test::camera_room();
  const Pinhole one{1, 1, 60.0, 60.0, 0.5, 0.5};
  const auto single = render_voxels(room(), one, look({1.01, 1.01, 0.8}, {0, 0, -1}, {1, 0, 0}));
  ASSERT_EQ(single.textured, 1u);
  for (const auto& v : in.occupied) {
    if (v.key == VoxelIndex3{20, 20, 8}) {
      EXPECT_EQ(single.color.at<cv::Vec3b>(0, 0), cv::Vec3b(v.rgb[2], v.rgb[1], v.rgb[0]));
    }
  }
}

TEST(VoxelRender, UndersideFromBelowIsMissingTexture) {
  const Pinhole cam{64, 48, 200.0, 200.0, 32.0, 24.0};
  const auto view = render_voxels(room(), cam, look({1.0, 1.0, 0.2}, {0, 0, 1}, {1, 0, 0}));
  EXPECT_EQ(centre(view), PixelClass::kMissingTexture);
  EXPECT_EQ(view.missing_texture, view.pixels());
  const cv::Mat dbg = debug_image(view);
  EXPECT_EQ(dbg.at<cv::Vec3b>(24, 32), cv::Vec3b(0, 255, 255));  // yellow
}

TEST(VoxelRender, HoleToUnknownSpaceIsMissingOccupancy) {
  const Pinhole cam{64, 48, 60.0, 60.0, 32.0, 24.0};
  const auto view = render_voxels(room(), cam, look({1.5, 1.0, 0.3}, {1, 0, 0}, {0, -1, 0}));
  EXPECT_EQ(centre(view), PixelClass::kMissingOccupancy);
  EXPECT_GT(view.missing_occupancy, 0u);
  EXPECT_GT(view.textured, 0u);  // the wall around the hole
  EXPECT_EQ(debug_image(view).at<cv::Vec3b>(24, 32), cv::Vec3b(0, 200, 0));  // green
  // The same direction one voxel row lower sees the wall: textured.
  const auto wall = render_voxels(room(), cam, look({1.5, 1.0, 0.1}, {1, 0, 0}, {0, -1, 0}));
  EXPECT_EQ(centre(wall), PixelClass::kTextured);
}

TEST(VoxelRender, OutsideTheMapEverythingIsMissingOccupancy) {
  const Pinhole cam{32, 24, 30.0, 30.0, 16.0, 12.0};
  const auto view = render_voxels(room(), cam, look({-1.0, 1.0, 0.5}, {-1, 0, 0}, {0, 1, 0}));
  EXPECT_EQ(view.missing_occupancy, view.pixels());
}

TEST(VoxelScene, DilationClosesGapsInFreeSpace) {
  auto in = test::camera_room();
  // Unknown gaps in the free space (rays that missed voxels), one voxel wide, every 4th voxel.
  std::erase_if(in.free, [](const VoxelIndex3& k) { return k[0] % 4 == 0 && k[2] == 10; });
  const Pinhole cam{64, 48, 60.0, 60.0, 32.0, 24.0};
  const auto pose = look({0.3, 1.0, 0.55}, {1, 0, 0}, {0, -1, 0});
  const auto gappy = render_voxels(VoxelScene::build(in).value(), cam, pose);
  EXPECT_GT(gappy.missing_occupancy, gappy.pixels() / 4);
  in.free_dilation_voxels = 1;
  const auto closed_scene = VoxelScene::build(in).value();
  EXPECT_EQ(closed_scene.state({8, 5, 10}), VoxelState::kFree);
  const auto closed = render_voxels(closed_scene, cam, pose);
  EXPECT_LT(closed.missing_occupancy, gappy.missing_occupancy / 4);
}

TEST(VoxelRender, PinholeScalingKeepsTheFieldOfView) {
  const Pinhole sun3d{640, 480, 570.34, 570.34, 320.0, 240.0};
  const Pinhole small = sun3d.scaled(64, 48);
  EXPECT_NEAR(small.fx, 57.034, 1e-9);
  EXPECT_NEAR(small.cx, 32.0, 1e-9);
  formats::CameraConfig c;
  c.width = 320, c.height = 240, c.hfov_deg = 48.0;
  const Pinhole p = Pinhole::from_camera(c);
  EXPECT_NEAR(2.0 * std::atan(0.5 * p.width / p.fx) * 180.0 / M_PI, 48.0, 1e-9);
}

/// The distance from `from` straight down to the first surface of a scene.
float depth_below(const VoxelScene& scene, const Vector3d& from) {
  const Ray down{from.cast<float>(), Eigen::Vector3f(0, 0, -1), 0.0f, 10.0f};
  Hit hit;
  scene.triangles().cast(std::span(&down, 1), std::span(&hit, 1), CastOptions{false, true});
  return hit.distance;
}

TEST(VoxelScene, FacesAreDrawnWhereTheSurfaceLikelyIs) {
  // The room's floor is one layer, z in [0, 0.05), unknown below: drawn half a voxel deep.
  auto in = test::camera_room();
  EXPECT_NEAR(depth_below(VoxelScene::build(in).value(), {0.3, 0.3, 0.8}), 0.8 - 0.025, 1e-4);
  // A second layer under part of it (a surface near the boundary z = 0, its range noise spread
  // over two layers): the outer layer's top is drawn on the boundary between them.
  for (int y = 1; y < 10; ++y)
    for (int x = 1; x < 10; ++x) in.occupied.push_back({{x, y, -1}, {90, 90, 90}, true, 0x3f});
  const auto stacked = VoxelScene::build(in).value();
  EXPECT_NEAR(depth_below(stacked, {0.3, 0.3, 0.8}), 0.8, 1e-4);
  EXPECT_NEAR(depth_below(stacked, {1.5, 1.5, 0.8}), 0.8 - 0.025, 1e-4);  // the lone layer beside it
  EXPECT_EQ(centre(render_voxels(stacked, Pinhole{8, 8, 8.0, 8.0, 4.0, 4.0}, look({0.3, 0.3, 0.8}, {0, 0, -1}, {1, 0, 0}))),
            PixelClass::kTextured);
  in.surface_depth_voxels = 0.0, in.double_layer_depth_voxels = 0.0;  // the voxels' own faces
  EXPECT_NEAR(depth_below(VoxelScene::build(in).value(), {0.3, 0.3, 0.8}), 0.8 - 0.05, 1e-4);
}

TEST(VoxelScene, TwoLayerPatchworkIsOneSurfaceOnTheirBoundary) {
  // A floor on the boundary z = 0 whose range noise put some columns into the layer below: with
  // surface_steps both layers' tops are drawn at z = 0 and the risers between them are dropped.
  auto in = test::camera_room_patchwork_floor();
  in.surface_steps = true;
  const auto scene = VoxelScene::build(in).value();
  EXPECT_GT(scene.stats().joined_faces, 0u);
  EXPECT_NEAR(depth_below(scene, {0.075, 0.5, 0.8}), 0.8, 1e-4);  // column x = 1: the upper layer
  EXPECT_NEAR(depth_below(scene, {0.125, 0.5, 0.8}), 0.8, 1e-4);  // column x = 2: the lower layer
  in.surface_steps = false;  // a lone layer each: half a voxel deep, 5 cm apart
  const auto lone = VoxelScene::build(in).value();
  EXPECT_EQ(lone.stats().joined_faces, 0u);
  EXPECT_NEAR(depth_below(lone, {0.125, 0.5, 0.8}) - depth_below(lone, {0.075, 0.5, 0.8}), 0.05, 1e-4);
}

/// The room with fitted surfaces: the floor's points 12 mm up its voxel, the table top's tilted
/// 20 degrees about x through each voxel's centre.
VoxelSceneInput fitted_room() {
  auto in = test::camera_room();
  in.fitted_surfaces = true;
  const double tilt = 20.0 * M_PI / 180.0;
  for (auto& v : in.occupied) {
    const Vector3d centre = (Vector3d(v.key[0], v.key[1], v.key[2]) + Vector3d::Constant(0.5)) * test::kRoomRes;
    if (v.key[2] == 0) {
      v.has_surface = true;
      v.surface_point = {float(centre.x()), float(centre.y()), 0.012f};
      v.surface_normal = {0.0f, 0.0f, 1.0f};
    } else if (test::in_table(v.key[0], v.key[1], v.key[2])) {
      v.has_surface = true;
      v.surface_point = {float(centre.x()), float(centre.y()), float(centre.z())};
      v.surface_normal = {0.0f, float(-std::sin(tilt)), float(std::cos(tilt))};
    }
  }
  return in;
}

TEST(VoxelScene, FittedSurfacesAreDrawnAtTheirPointsDepthAndTilt) {
  auto in = fitted_room();
  const auto scene = VoxelScene::build(in).value();
  EXPECT_EQ(scene.stats().fitted_surfaces, 40u * 40u + 12u * 12u);  // the floor and the table top
  EXPECT_NEAR(depth_below(scene, {0.3, 0.3, 0.8}), 0.8 - 0.012, 1e-4);  // cube path: 0.8 - 0.025
  // The table top: each voxel's plane through its centre (y = 1.025 for row 20), rising along +y.
  for (const double y : {1.015, 1.025, 1.035})
    EXPECT_NEAR(depth_below(scene, {0.925, y, 0.8}), 0.8 - (0.425 + (y - 1.025) * std::tan(20.0 * M_PI / 180.0)), 2e-4) << y;
  // Seen from above they are the voxels' texture; the floor is closed (no cracks between planes).
  const Pinhole cam{64, 48, 40.0, 40.0, 32.0, 24.0};
  const auto view = render_voxels(scene, cam, look({0.5, 0.5, 0.35}, {0, 0, -1}, {1, 0, 0}));
  EXPECT_EQ(view.textured, view.pixels());
  in.fitted_surfaces = false;  // the cube path, for comparison
  EXPECT_NEAR(depth_below(VoxelScene::build(in).value(), {0.3, 0.3, 0.8}), 0.8 - 0.025, 1e-4);
  for (const double overlap : {-0.1, 0.6}) {
    in.fitted_surfaces = true, in.surface_overlap_voxels = overlap;
    const auto bad = VoxelScene::build(in);
    ASSERT_FALSE(bad) << overlap;
    EXPECT_NE(bad.error().message.find("surface overlap"), std::string::npos);
  }
}

TEST(VoxelRender, FittedSurfacesMetFromBehindAreMissingTexture) {
  // Under the table top (its plane's front turned up, the side the scanner saw) the camera sees
  // the plane's back: missing texture, as the cube path's never-observed underside.
  auto in = fitted_room();
  const Pinhole cam{16, 12, 30.0, 30.0, 8.0, 6.0};
  const auto pose = look({1.01, 1.01, 0.2}, {0, 0, 1}, {1, 0, 0});
  const auto up = render_voxels(VoxelScene::build(in).value(), cam, pose);
  EXPECT_EQ(up.missing_texture, up.pixels());
  for (auto& v : in.occupied) v.surface_both_sides = v.has_surface;  // seen from both sides: textured
  const auto both = render_voxels(VoxelScene::build(in).value(), cam, pose);
  EXPECT_EQ(both.textured, both.pixels());
  // A plane of a voxel seen from no face at all is never textured.
  for (auto& v : in.occupied) v.face_mask = 0;
  EXPECT_EQ(render_voxels(VoxelScene::build(in).value(), cam, look({0.5, 0.5, 0.35}, {0, 0, -1}, {1, 0, 0})).textured, 0u);
}

TEST(VoxelRender, FacesMetFromBehindArePassed) {
  // A camera inside the table slab's voxel (on the voxels' own faces, top at 0.45 m) looking up
  // meets the top face from behind: one-sided faces let the ray on to the observed ceiling.
  auto in = test::camera_room();
  in.surface_depth_voxels = 0.0, in.double_layer_depth_voxels = 0.0;
  const Pinhole cam{16, 12, 30.0, 30.0, 8.0, 6.0};
  const auto pose = look({1.01, 1.01, 0.41}, {0, 0, 1}, {1, 0, 0});
  EXPECT_EQ(render_voxels(VoxelScene::build(in).value(), cam, pose).textured, cam.width * std::size_t(cam.height));
  in.one_sided_faces = false;  // two-sided: the top's back reads as missing texture
  EXPECT_EQ(centre(render_voxels(VoxelScene::build(in).value(), cam, pose)), PixelClass::kMissingTexture);
}

TEST(VoxelScene, RejectsBadInput) {
  VoxelSceneInput empty;
  EXPECT_FALSE(VoxelScene::build(empty));
  auto in = test::camera_room();
  in.resolution = 0.0;
  EXPECT_FALSE(VoxelScene::build(in));
  // A dilation read from garbage (a binary built before the field existed) fails instead of stalling.
  for (const int steps : {-1, kMaxFreeDilation + 1, 1 << 30}) {
    in = test::camera_room();
    in.free_dilation_voxels = steps;
    const auto bad = VoxelScene::build(in);
    ASSERT_FALSE(bad) << steps;
    EXPECT_NE(bad.error().message.find("free_dilation_voxels"), std::string::npos);
  }
  in = test::camera_room();
  in.free_dilation_voxels = kMaxFreeDilation;  // the largest allowed stops once nothing changes
  EXPECT_TRUE(VoxelScene::build(in));
  for (const double depth : {-0.1, 1.5}) {
    in = test::camera_room();
    in.surface_depth_voxels = depth;
    const auto bad = VoxelScene::build(in);
    ASSERT_FALSE(bad) << depth;
    EXPECT_NE(bad.error().message.find("face depth"), std::string::npos);
  }
  in = test::camera_room();
  in.occupied.push_back(in.occupied.front());
  const auto dup = VoxelScene::build(in);
  ASSERT_FALSE(dup);
  EXPECT_NE(dup.error().message.find("twice"), std::string::npos);
  EXPECT_THROW(render_voxels(room(), Pinhole{0, 0, 1, 1, 0, 0}, formats::Pose3::Identity()), std::invalid_argument);
}

}  // namespace
}  // namespace texgrid::render
