// The camera model on real data (issue 8): a textured grid built from SUN3D frames 0-2 of a real
// study room, rendered from frame 116's ground-truth pose and from perturbed poses; the score must
// be best at (or within 10 cm and 3 degrees of) the true pose. Skipped when the data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/register/rgbd_ingest.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

const fs::path kSun3d = fs::path(TEXGRID_SHARED_DATA) / "real" / "sun3d_mit76_studyroom";

struct Candidate {
  formats::Pose3 T_world_camera;
  double offset_m = 0.0, angle_deg = 0.0;  ///< from the true pose
  int axis = -1;                           ///< the camera axis moved along (2: the optical axis); -1: turned
};

std::vector<Candidate> perturbed(const formats::Pose3& truth) {
  std::vector<Candidate> out{{truth, 0.0, 0.0}};
  for (int axis = 0; axis < 3; ++axis) {
    for (const double d : {-0.2, -0.1, 0.1, 0.2}) {
      Candidate c{truth, std::abs(d), 0.0, axis};
      c.T_world_camera.translation() += truth.linear().col(axis) * d;  // along the camera's own axes
      out.push_back(c);
    }
  }
  for (int axis = 0; axis < 2; ++axis) {  // pan and tilt
    for (const double deg : {-8.0, -4.0, 4.0, 8.0}) {
      Candidate c{truth, 0.0, std::abs(deg)};
      c.T_world_camera.linear() = truth.linear() * Eigen::AngleAxisd(deg * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      out.push_back(c);
    }
  }
  return out;
}

TEST(CameraReal, Sun3dFrame116ScoresBestNearItsTruePose) {
  if (!fs::exists(kSun3d)) GTEST_SKIP() << kSun3d << " is absent";
  auto folder = formats::list_rgbd_folder(kSun3d);
  ASSERT_TRUE(folder) << folder.error().message;
  pipeline::GridConfig grid_config;
  grid_config.resolution = 0.04;
  grid_config.max_range = 4.0;
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, grid_config);
  const formats::RgbdFrameFiles* query = nullptr;
  for (const auto& files : folder->frames) {
    if (files.name == "frame-000116") query = &files;
    if (files.name != "frame-000000" && files.name != "frame-000001" && files.name != "frame-000002") continue;
    auto frame = formats::read_rgbd_frame(files);
    ASSERT_TRUE(frame) << frame.error().message;
    auto ingested = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    ASSERT_TRUE(ingested && ingested->pose_known);
    grid->insert_scan(ingested->cloud, ingested->T_world_camera);
  }
  ASSERT_NE(query, nullptr);
  auto frame116 = formats::read_rgbd_frame(*query);
  ASSERT_TRUE(frame116 && frame116->T_world_camera);
  const cv::Mat image = cv::imread(query->color->string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty());

  auto input = scene_input(grid->freeze());
  input.free_dilation_voxels = 0;  // 300k depth rays per frame leave no gaps in the free space
  auto scene = render::VoxelScene::build(input);
  ASSERT_TRUE(scene) << scene.error().message;
  CameraModelConfig config;
  // Three frames map only part of what frame 116 sees (about 70 % of its view is outside their
  // frusta): the 50 % zero-weight rule, tested on synthetic rooms, would zero every candidate here.
  config.score.max_missing_occupancy = 0.9;
  const auto& K = folder->intrinsics;
  config.intrinsics = render::Pinhole{image.cols, image.rows, K.fx, K.fy, K.cx, K.cy};
  const CameraSensorModel model(std::move(scene).value(), config);
  const auto candidates = perturbed(*frame116->T_world_camera);
  std::vector<formats::Pose3> poses;
  for (const auto& c : candidates) poses.push_back(c.T_world_camera);
  std::vector<double> out(poses.size());
  const auto camera = model.scoring_camera({});
  const auto w = model.weigh_camera_poses(scoring_image(image, config.score), camera, poses, out);
  ASSERT_FALSE(w.batch.skip_resampling) << "missing texture at frame 116: " << w.scores[0].missing_texture;
  const std::size_t best = std::size_t(std::max_element(out.begin(), out.end()) - out.begin());
  for (std::size_t i = 0; i < out.size(); ++i) {
    RecordProperty("score_" + std::to_string(i), std::to_string(out[i]));
  }
  EXPECT_TRUE(std::isfinite(out[0])) << "missing occupancy " << w.scores[0].missing_occupancy;
  EXPECT_LE(candidates[best].offset_m, 0.1) << "best candidate " << best << " l2 " << w.scores[best].l2_squared
                                            << " vs truth " << w.scores[0].l2_squared;
  EXPECT_LE(candidates[best].angle_deg, 3.0) << "best candidate " << best;
  // Masked gaps (GapScoring::kMask): the ~30 % of the view the three frames mapped decide alone.
  // Measured: the truth beats every candidate but the two moved 0.1 / 0.2 m along the optical
  // axis (l^2 6,432 against 4,756 / 4,685: that part of the view alone fixes its depth poorly);
  // inpainted, 8 of the 20 beat it, the best of them within 0.1 m.
  CameraScoreConfig masked = config.score;
  masked.gaps = GapScoring::kMask;
  const cv::Mat z = scoring_image(image, masked);
  std::vector<double> masked_out(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const auto view = model.render_view(poses[i], camera);
    ParticleScore s = classify(view, masked);
    score(s, view, z, masked);
    masked_out[i] = log_weight(s, masked);
  }
  for (std::size_t i = 1; i < poses.size(); ++i) {
    if (candidates[i].axis == 2) continue;  // moved along the optical axis
    EXPECT_GT(masked_out[0], masked_out[i]) << "masked: candidate " << i;
  }
  if (const char* dir = std::getenv("TEXGRID_CAMERA_DEBUG_DIR")) {  // Fig. 7 of the truth, for people
    const auto view = model.render_view(poses[0], camera);
    cv::imwrite((fs::path(dir) / "sun3d_116_compare.png").string(), comparison_triptych(image, view, config.score));
  }
}

}  // namespace
}  // namespace texgrid::localize
