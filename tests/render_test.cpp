// The Embree ray caster: analytic distances in a box room, see-through glass, texture coordinates
// and colors at hits, camera rays, shading, bad meshes.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "render/camera.hpp"
#include "render/shading.hpp"
#include "render/triangle_scene.hpp"

namespace texgrid::render {
namespace {

using Eigen::Vector2f;
using Eigen::Vector3f;

/// A 6 x 4 x 3 m room centred on (0, 0, 1.5); material 0 = checker walls, 1 = glass pane at x = 1.
struct Room {
  TriangleMesh mesh;
  std::vector<Material> materials;
  Room(bool with_glass) {
    Material wall;
    wall.name = "wall";
    wall.texture.kind = TextureKind::kChecker;
    wall.texture.color_a = {1.0f, 0.0f, 0.0f};
    wall.texture.color_b = {0.0f, 0.0f, 1.0f};
    wall.texture.scale_m = 0.5f;
    Material glass;
    glass.name = "glass";
    glass.transparent = true;
    glass.no_return = true;
    materials = {wall, glass};
    mesh.add_box({0, 0, 1.5f}, {3, 2, 1.5f}, Eigen::Matrix3f::Identity(), {0, 0, 0, 0, 0, 0}, {-3, -2, 0});
    if (with_glass) mesh.add_box({1, 0, 1.5f}, {0.01f, 2, 1.5f}, Eigen::Matrix3f::Identity(), {1, 1, 1, 1, 1, 1}, {});
  }
};

TEST(TriangleScene, RangesMatchAnalyticDistancesInABoxRoom) {
  Room room(false);
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok()) << scene.error().message;
  const Vector3f origin(0.5f, -0.25f, 1.0f);
  std::vector<Ray> rays;
  for (int i = 0; i < 360; ++i) {
    const float a = static_cast<float>(i) * static_cast<float>(M_PI) / 180.0f;
    rays.push_back({origin, Vector3f(std::cos(a), std::sin(a), 0.0f)});
  }
  rays.push_back({origin, Vector3f::UnitZ()});
  rays.push_back({origin, -Vector3f::UnitZ()});
  const auto hits = scene->cast(rays);
  for (std::size_t i = 0; i < rays.size(); ++i) {
    ASSERT_TRUE(hits[i].valid()) << i;
    const Vector3f& d = rays[i].direction;
    float expected = std::numeric_limits<float>::infinity();
    const Vector3f lo(-3, -2, 0), hi(3, 2, 3);
    for (int k = 0; k < 3; ++k) {
      if (std::abs(d[k]) < 1e-6f) continue;
      const float t = ((d[k] > 0 ? hi[k] : lo[k]) - origin[k]) / d[k];
      expected = std::min(expected, t);
    }
    EXPECT_NEAR(hits[i].distance, expected, 1e-4f) << "ray " << i;
    EXPECT_NEAR((hits[i].position - (origin + expected * d)).norm(), 0.0f, 1e-4f);
    EXPECT_LT(hits[i].normal.dot(d), 0.0f) << "normals face the ray";
    EXPECT_NEAR(hits[i].normal.norm(), 1.0f, 1e-5f);
  }
}

TEST(TriangleScene, GlassIsSeeThroughUnlessAsked) {
  Room room(true);
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok());
  const std::vector<Ray> rays = {{Vector3f(0, 0, 1.5f), Vector3f::UnitX()}};
  const Hit through = scene->cast(rays)[0];
  EXPECT_NEAR(through.distance, 3.0f, 1e-4f);
  EXPECT_EQ(through.material, 0u);
  const Hit stopped = scene->cast(rays, {.pass_transparent = false})[0];
  EXPECT_NEAR(stopped.distance, 0.99f, 1e-4f);
  EXPECT_EQ(stopped.material, 1u);
}

TEST(TriangleScene, GlassThatStopsLasersIsStillSeeThroughForCameras) {
  Room room(true);
  room.materials[1].stops_laser = true;
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok());
  const std::vector<Ray> rays = {{Vector3f(0, 0, 1.5f), Vector3f::UnitX()}};
  EXPECT_NEAR(scene->cast(rays, {.coherent = true})[0].distance, 3.0f, 1e-4f) << "camera";
  const Hit laser = scene->cast(rays, {.laser = true})[0];
  EXPECT_NEAR(laser.distance, 0.99f, 1e-4f);
  EXPECT_EQ(laser.material, 1u);
}

TEST(TriangleScene, MissesAndTFarLimit) {
  Room room(false);
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok());
  const std::vector<Ray> rays = {{Vector3f(10, 10, 10), Vector3f::UnitX()},
                                 {Vector3f(0, 0, 1.5f), Vector3f::UnitX(), 0.0f, 2.0f}};
  const auto hits = scene->cast(rays);
  EXPECT_FALSE(hits[0].valid());
  EXPECT_FALSE(hits[1].valid()) << "the wall at 3 m lies beyond t_far = 2 m";
}

TEST(TriangleScene, TextureCoordinatesAndColorsAtHits) {
  Room room(false);
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok());
  Lighting flat;
  flat.ambient = Vector3f::Ones();
  // Floor hits: the floor's uv is (x, y) measured from the box corner (-3, -2).
  std::vector<Ray> rays;
  for (int i = 0; i < 50; ++i)
    rays.push_back({Vector3f(-2.6f + 0.11f * i, -1.7f + 0.07f * i, 1.0f), -Vector3f::UnitZ()});
  const auto hits = scene->cast(rays);
  for (const Hit& h : hits) {
    ASSERT_TRUE(h.valid());
    EXPECT_NEAR(h.uv.x(), h.position.x() + 3.0f, 1e-4f);
    EXPECT_NEAR(h.uv.y(), h.position.y() + 2.0f, 1e-4f);
    const bool even = ((static_cast<int>(std::floor(h.uv.x() / 0.5f)) + static_cast<int>(std::floor(h.uv.y() / 0.5f))) & 1) == 0;
    const formats::Rgb c = to_rgb8(shade(h, scene->materials(), flat));
    const formats::Rgb expected = even ? formats::Rgb{255, 0, 0} : formats::Rgb{0, 0, 255};
    EXPECT_EQ(c, expected);
  }
}

TEST(Shading, AmbientPointLightGainAndOffset) {
  Room room(false);
  room.materials[0].texture.kind = TextureKind::kSolid;
  room.materials[0].texture.color_a = {0.5f, 0.5f, 0.5f};
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok());
  const Hit floor = scene->cast(std::vector<Ray>{{Vector3f(0, 0, 1), -Vector3f::UnitZ()}})[0];
  Lighting l;
  l.ambient = Vector3f::Constant(0.4f);
  EXPECT_NEAR(shade(floor, scene->materials(), l).x(), 0.2f, 1e-6f);
  l.points.push_back({Vector3f(0, 0, 2), Vector3f::Constant(0.6f), 2.0f});  // 2 m straight above: half strength
  EXPECT_NEAR(shade(floor, scene->materials(), l).x(), 0.5f * (0.4f + 0.3f), 1e-5f);
  l.gain = 2.0f;
  l.offset = 0.1f;
  EXPECT_NEAR(shade(floor, scene->materials(), l).x(), 2.0f * 0.35f + 0.1f, 1e-5f);
  EXPECT_EQ(shade(Hit{}, scene->materials(), l), l.background);
}

TEST(Camera, RaysFollowTheOpticalFrameAndThePose) {
  formats::CameraConfig cam;  // 320 x 240, 48 deg
  formats::Pose3 T = formats::to_pose3({1.0, 2.0, M_PI / 2}) * cam.T_base_camera();
  const auto rays = camera_rays(cam, T);
  ASSERT_EQ(rays.size(), 320u * 240u);
  const Ray& centre = rays[120 * 320 + 160];
  EXPECT_NEAR(centre.direction.y(), 1.0f, 1e-3f) << "robot yaw 90 deg: the camera looks along +y";
  EXPECT_NEAR(centre.origin.z(), 0.19f, 1e-6f);
  const Ray& left = rays[120 * 320 + 0];  // leftmost column: 24 deg to the left (towards -x)
  EXPECT_NEAR(std::atan2(-left.direction.x(), left.direction.y()), 24.0 * M_PI / 180.0, 0.01);
  const Ray& top = rays[0 * 320 + 160];
  EXPECT_GT(top.direction.z(), 0.0f) << "row 0 is the top of the image";
}

TEST(Camera, RendersTheCheckerOfTheWallAhead) {
  Room room(false);
  auto scene = TriangleScene::build(room.mesh, room.materials);
  ASSERT_TRUE(scene.ok());
  Lighting flat;
  flat.ambient = Vector3f::Ones();
  formats::CameraConfig cam;
  cam.height_m = 1.5;
  const cv::Mat img = render_image(*scene, flat, cam, formats::to_pose3({0, 0, 0}) * cam.T_base_camera());
  ASSERT_EQ(img.cols, 320);
  // Every pixel is pure red or pure blue (BGR order), and both appear.
  int red = 0, blue = 0;
  for (int r = 0; r < img.rows; ++r)
    for (int c = 0; c < img.cols; ++c) {
      const cv::Vec3b p = img.at<cv::Vec3b>(r, c);
      red += p == cv::Vec3b(0, 0, 255);
      blue += p == cv::Vec3b(255, 0, 0);
    }
  EXPECT_EQ(red + blue, img.rows * img.cols);
  EXPECT_GT(red, 1000);
  EXPECT_GT(blue, 1000);
}

TEST(TriangleScene, RejectsBadMeshes) {
  Room room(false);
  EXPECT_FALSE(TriangleScene::build(TriangleMesh{}, room.materials).ok());
  TriangleMesh bad = room.mesh;
  bad.material_ids[3] = 7;
  auto r = TriangleScene::build(bad, room.materials);
  ASSERT_FALSE(r.ok());
  EXPECT_NE(r.error().message.find("triangle 3"), std::string::npos) << r.error().message;
  bad = room.mesh;
  bad.triangles[0][1] = 999;
  EXPECT_FALSE(TriangleScene::build(bad, room.materials).ok());
}

TEST(Texture, ProceduralPatterns) {
  Texture t;
  t.color_a = {1, 0, 0};
  t.color_b = {0, 1, 0};
  t.scale_m = 1.0f;
  t.kind = TextureKind::kStripes;
  EXPECT_EQ(sample_texture(t, {0.5f, 7.0f}), t.color_a);
  EXPECT_EQ(sample_texture(t, {1.5f, 7.0f}), t.color_b);
  t.kind = TextureKind::kGradient;
  EXPECT_TRUE(sample_texture(t, {0.0f, 0.5f}).isApprox(Vector3f(0.5f, 0.5f, 0.0f)));
  t.kind = TextureKind::kNoise;
  const Vector3f n1 = sample_texture(t, {0.3f, 0.3f}), n2 = sample_texture(t, {5.3f, 2.1f});
  EXPECT_EQ(n1, sample_texture(t, {0.3f, 0.3f})) << "deterministic";
  EXPECT_NE(n1, n2);
  EXPECT_NEAR(n1.x() + n1.y(), 1.0f, 1e-5f) << "a blend of the two colors";
}

}  // namespace
}  // namespace texgrid::render
