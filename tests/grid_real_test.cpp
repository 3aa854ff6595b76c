// The textured grid on real data: SUN3D frames 0-2 of a real study room (Xtion RGB-D,
// ground-truth poses) through the RGB-D ingest, into both backends. Checked against frame 1's own
// images: its depth points land on occupied voxels (also of a map of frames 0 and 2 only),
// occupied voxels in its view sit on its depth surface, their colors match its pixels, the faces
// towards its camera are the ones seen, and both backends build the same map.
// Skipped when ../shared/data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <optional>

#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "testing/data_paths.hpp"

namespace texgrid::pipeline {
namespace {

namespace fs = std::filesystem;

const fs::path kSun3d = texgrid::testing::real_data("sun3d_mit76_studyroom");
constexpr double kResolution = 0.04;

struct Sun3d {
  formats::CameraIntrinsics K;
  std::vector<formats::RgbdFrame> frames;  ///< 0, 1, 2, with poses
  std::vector<IngestedFrame> clouds;
};

std::optional<Sun3d> load_sun3d() {
  auto folder = formats::list_rgbd_folder(kSun3d);
  if (!folder) return std::nullopt;
  Sun3d out{folder->intrinsics, {}, {}};
  for (const auto& files : folder->frames) {
    if (files.name != "frame-000000" && files.name != "frame-000001" && files.name != "frame-000002") continue;
    auto frame = formats::read_rgbd_frame(files);
    if (!frame || !frame->T_world_camera) return std::nullopt;
    auto cloud = rgbd_to_cloud(*frame, out.K, {});
    if (!cloud || !cloud->pose_known) return std::nullopt;
    out.frames.push_back(std::move(*frame));
    out.clouds.push_back(std::move(*cloud));
  }
  if (out.frames.size() != 3) return std::nullopt;
  return out;
}

FrozenGrid build(Backend backend, const Sun3d& data) {
  GridConfig config;
  config.resolution = kResolution;
  config.max_range = 8.0;  // the ingest's depth limit: every point is a hit
  auto grid = make_textured_grid(backend, config);
  for (const IngestedFrame& f : data.clouds) grid->insert_scan(f.cloud, f.T_world_camera);
  return grid->freeze();
}

/// A frame seen as a depth and color lookup at the projection of a world point.
struct FrameView {
  const formats::RgbdFrame& frame;
  const formats::CameraIntrinsics& K;
  formats::Pose3 T_camera_world = frame.T_world_camera->inverse();

  /// Pixel index of p_world and its depth along the optical axis, nullopt outside the image.
  std::optional<std::pair<std::size_t, double>> project(const Eigen::Vector3d& p_world) const {
    const Eigen::Vector3d p = T_camera_world * p_world;
    if (p.z() < 0.1) return std::nullopt;
    const long u = std::lround(K.fx * p.x() / p.z() + K.cx), v = std::lround(K.fy * p.y() / p.z() + K.cy);  // as the ingest
    if (u < 0 || v < 0 || u >= frame.width || v >= frame.height) return std::nullopt;
    return std::pair{static_cast<std::size_t>(v) * static_cast<std::size_t>(frame.width) + static_cast<std::size_t>(u), p.z()};
  }
  double depth_m(std::size_t pixel) const { return frame.depth[pixel] * 0.001; }
};

class GridReal : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (!fs::exists(kSun3d)) return;
    data_ = load_sun3d();
    if (data_) vdb_ = build(Backend::kOpenVdb, *data_);
  }
  void SetUp() override {
    if (!fs::exists(kSun3d)) GTEST_SKIP() << kSun3d << " is absent";
    ASSERT_TRUE(data_.has_value()) << "cannot read frames 0-2 of " << kSun3d;
  }
  static inline std::optional<Sun3d> data_;
  static inline FrozenGrid vdb_;
};

bool occupied_within_one(const FrozenGrid& grid, const VoxelKey& k) {
  for (int dx = -1; dx <= 1; ++dx) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dz = -1; dz <= 1; ++dz) {
        if (grid.state({k.x + dx, k.y + dy, k.z + dz}) == VoxelState::kOccupied) return true;
      }
    }
  }
  return false;
}

// Frame 1's depth points on the map of frames 0-2 (its own voxels), and on a map of frames 0 and
// 2 only, which never saw frame 1: its surfaces are there, within a voxel.
TEST_F(GridReal, DepthPointsOfAFrameLandOnOccupiedVoxels) {
  const IngestedFrame& f = data_->clouds[1];
  Sun3d others = *data_;
  others.clouds.erase(others.clouds.begin() + 1);
  const FrozenGrid held_out = build(Backend::kOpenVdb, others);
  std::size_t on = 0, near_held_out = 0;
  for (const Eigen::Vector3f& p : f.cloud.points) {
    const Eigen::Vector3d w = f.T_world_camera * p.cast<double>();
    on += vdb_.state(vdb_.key_of(w)) == VoxelState::kOccupied ? 1 : 0;
    near_held_out += occupied_within_one(held_out, held_out.key_of(w)) ? 1 : 0;
  }
  const double n = static_cast<double>(f.cloud.size());
  RecordProperty("on_occupied", std::to_string(on / n));
  RecordProperty("near_occupied_held_out", std::to_string(near_held_out / n));
  EXPECT_GT(f.cloud.size(), 200000u);
  EXPECT_GE(on / n, 0.99);
  EXPECT_GE(near_held_out / n, 0.95);
}

// A voxel centre is up to half a voxel off the surface, which along a grazing ray or across a
// depth edge moves the depth of its own pixel far: so the surface is the best pixel within 2 px.
TEST_F(GridReal, OccupiedVoxelsInViewSitOnTheDepthSurfaceWithItsColors) {
  const FrameView view{data_->frames[1], data_->K};
  const int w = view.frame.width, h = view.frame.height;
  std::size_t in_view = 0, on_surface = 0, seen_through = 0, colored = 0;
  double color_error = 0.0, shifted_error = 0.0;
  for (const OccupiedVoxel& v : vdb_.occupied()) {
    const auto hit = view.project(vdb_.center(v.key));
    if (!hit) continue;
    const int u0 = static_cast<int>(hit->first % w), v0 = static_cast<int>(hit->first / w);
    double best = 1e9, nearest_behind = 1e9;  // |dz| of the best pixel; how far the surface is behind
    std::size_t best_pixel = hit->first;
    for (int dv = -2; dv <= 2; ++dv) {
      for (int du = -2; du <= 2; ++du) {
        const int u = u0 + du, vv = v0 + dv;
        if (u < 0 || vv < 0 || u >= w || vv >= h) continue;
        const std::size_t px = static_cast<std::size_t>(vv) * w + u;
        if (view.frame.depth[px] == 0) continue;
        const double dz = view.depth_m(px) - hit->second;
        nearest_behind = std::min(nearest_behind, dz);
        if (std::abs(dz) < best) {
          best = std::abs(dz);
          best_pixel = px;
        }
      }
    }
    if (best == 1e9) continue;  // no valid depth around
    ++in_view;
    // Kinect-type depth noise grows with the square of the depth (Nguyen et al., 3DIMPVT 2012).
    const double sigma = 0.0012 + 0.0019 * (hit->second - 0.4) * (hit->second - 0.4);
    if (nearest_behind > 3 * kResolution + 3 * sigma) ++seen_through;  // frame 1 saw past it all around
    if (best > 2 * kResolution + 3 * sigma) continue;
    ++on_surface;
    const auto mean = v.mean_color();
    if (!mean) continue;
    ++colored;
    const formats::Rgb& px = view.frame.color[best_pixel];
    // The same voxel against a pixel 40 columns away: what "colors that do not match" look like.
    const formats::Rgb& off = view.frame.color[u0 >= 40 ? best_pixel - 40 : best_pixel + 40];
    color_error += (std::abs(mean->r - px.r) + std::abs(mean->g - px.g) + std::abs(mean->b - px.b)) / 3.0;
    shifted_error += (std::abs(mean->r - off.r) + std::abs(mean->g - off.g) + std::abs(mean->b - off.b)) / 3.0;
  }
  ASSERT_GT(in_view, 20000u);
  RecordProperty("on_surface", std::to_string(double(on_surface) / in_view));
  RecordProperty("color_error", std::to_string(color_error / colored));
  EXPECT_GE(double(on_surface) / in_view, 0.9);
  EXPECT_LE(double(seen_through) / in_view, 0.03);
  ASSERT_EQ(colored, on_surface) << "every occupied voxel of an RGB-D map has a color";
  EXPECT_LE(color_error / colored, 12.0) << "mean |voxel - pixel| per channel";
  EXPECT_GE(shifted_error / colored, 2.0 * color_error / colored) << "the check tells matching colors apart";
}

// The camera looks along +z (optical axis) of frame 1; a voxel on a surface facing it has its
// faces towards the camera seen, the faces pointing away not.
TEST_F(GridReal, FacesTowardsTheCameraAreTheSeenOnes) {
  const Eigen::Vector3d forward = data_->clouds[1].T_world_camera.linear().col(2);
  int axis = 0;
  forward.cwiseAbs().maxCoeff(&axis);
  const Face towards = static_cast<Face>(2 * axis + (forward[axis] < 0 ? 0 : 1));  // outward normal against the view
  const Face away = static_cast<Face>(2 * axis + (forward[axis] < 0 ? 1 : 0));
  std::size_t seen_towards = 0, seen_away = 0;
  for (const OccupiedVoxel& v : vdb_.occupied()) {
    seen_towards += v.face_observed(towards) ? 1 : 0;
    seen_away += v.face_observed(away) ? 1 : 0;
  }
  EXPECT_GE(double(seen_towards) / vdb_.occupied().size(), 0.5);
  EXPECT_LE(double(seen_away) / vdb_.occupied().size(), 0.01) << "rays of frames 0-2 hardly look back at the camera";
}

TEST_F(GridReal, BothBackendsBuildTheSameMap) {
  const FrozenGrid oct = build(Backend::kOctomap, *data_);
  EXPECT_GT(vdb_.occupied().size(), 30000u);
  EXPECT_GE(double(vdb_.colored_count()) / vdb_.occupied().size(), 0.99);
  EXPECT_TRUE(oct == vdb_) << "octomap " << oct.occupied().size() << " vs openvdb " << vdb_.occupied().size()
                           << " occupied";
}

}  // namespace
}  // namespace texgrid::pipeline
