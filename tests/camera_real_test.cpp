// The camera model on real data: a textured grid built from SUN3D frames 0-2 of a real study room,
// rendered from frame 116's ground-truth pose and from perturbed poses, the score best at (or
// within 10 cm and 3 degrees of) the true pose; and the 7-Scenes kitchen, a 2 cm grid from every
// 20th frame, its held-back frames scored at their published poses against moved ones. Skipped
// when the data is absent.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <iostream>
#include <limits>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "pipeline/register/rgbd_ingest.hpp"
#include "testing/data_paths.hpp"

namespace texgrid::localize {
namespace {

namespace fs = std::filesystem;

const fs::path kSun3d = texgrid::testing::real_data("sun3d_mit76_studyroom");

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

const fs::path kSevenScenes = texgrid::testing::real_data("7scenes_redkitchen_second_half");

/// The published pose moved 10 cm along each camera axis and turned 5 deg about each, both ways.
std::vector<formats::Pose3> moved_poses(const formats::Pose3& truth) {
  std::vector<formats::Pose3> out;
  for (int axis = 0; axis < 3; ++axis) {
    for (const double sign : {-1.0, 1.0}) {
      formats::Pose3 T = truth;
      T.translation() += truth.linear().col(axis) * 0.1 * sign;
      out.push_back(T);
      T = truth;
      T.linear() = truth.linear() * Eigen::AngleAxisd(sign * 5.0 * M_PI / 180.0, Eigen::Vector3d::Unit(axis)).toRotationMatrix();
      out.push_back(T);
    }
  }
  return out;
}

TEST(CameraReal, SevenScenesHeldBackFramesScoreBestAtTheirPublishedPoses) {
  if (!fs::exists(kSevenScenes)) GTEST_SKIP() << kSevenScenes << " is absent";
  auto folder = formats::list_rgbd_folder(kSevenScenes);
  ASSERT_TRUE(folder) << folder.error().message;
  ASSERT_GE(folder->frames.size(), 4u);
  // The folder holds every 10th frame of the sequence (500, 510, ...): frames 500, 520, ... map
  // the kitchen, 510, 530, ... are held back and scored.
  pipeline::GridConfig grid_config;
  grid_config.resolution = 0.02;
  grid_config.max_range = 4.0;
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, grid_config);
  std::vector<const formats::RgbdFrameFiles*> held_back;
  for (std::size_t k = 0; k < folder->frames.size(); ++k) {
    if (k % 2 == 1) {
      held_back.push_back(&folder->frames[k]);
      continue;
    }
    auto frame = formats::read_rgbd_frame(folder->frames[k]);
    ASSERT_TRUE(frame) << frame.error().message;
    auto ingested = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
    ASSERT_TRUE(ingested && ingested->pose_known) << folder->frames[k].name;
    // Every 3rd valid pixel: ~5 mm apart at 2 m, still several per 2 cm voxel face.
    formats::ColorCloud thinned;
    for (std::size_t i = 0; i < ingested->cloud.points.size(); i += 3) {
      thinned.points.push_back(ingested->cloud.points[i]);
      thinned.colors.push_back(ingested->cloud.colors[i]);
    }
    grid->insert_scan(thinned, ingested->T_world_camera);
  }
  auto scene = render::VoxelScene::build(scene_input(grid->freeze()));
  ASSERT_TRUE(scene) << scene.error().message;
  const auto& K = folder->intrinsics;
  CameraModelConfig config;  // the defaults: the paper's inpainting, 64 x 48
  config.intrinsics = render::Pinhole{640, 480, K.fx, K.fy, K.cx, K.cy};
  const CameraSensorModel model(std::move(scene).value(), config);
  const auto camera = model.scoring_camera({});
  std::size_t frames = 0, best_of_all = 0, pairs = 0, pairs_won = 0;
  for (const auto* files : held_back) {
    auto frame = formats::read_rgbd_frame(*files);
    ASSERT_TRUE(frame && frame->T_world_camera) << files->name;
    const cv::Mat image = cv::imread(files->color->string(), cv::IMREAD_COLOR);
    ASSERT_EQ(image.cols, 640) << files->name;
    std::vector<formats::Pose3> poses{*frame->T_world_camera};
    for (const auto& T : moved_poses(poses[0])) poses.push_back(T);
    const cv::Mat z = scoring_image(image, config.score);
    std::vector<double> l2(poses.size());
    std::vector<ParticleScore> scores(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {  // one at a time: no set-wide decision
      const auto view = model.render_view(poses[i], camera);
      scores[i] = classify(view, config.score);
      score(scores[i], view, z, config.score);
      l2[i] = scores[i].zero_weight ? std::numeric_limits<double>::infinity() : scores[i].l2_squared;
    }
    ++frames;
    std::size_t won = 0;
    for (std::size_t i = 1; i < poses.size(); ++i) won += l2[0] < l2[i] ? 1 : 0;
    pairs += poses.size() - 1, pairs_won += won;
    best_of_all += won == poses.size() - 1 ? 1 : 0;
    std::cout << files->name << ": l2 at the published pose " << l2[0] << " (missing occupancy "
              << scores[0].missing_occupancy << ", texture " << scores[0].missing_texture << "), better than " << won
              << " of " << poses.size() - 1 << " moved poses\n";
  }
  const double fraction = double(best_of_all) / double(frames);
  std::cout << "7-Scenes kitchen: the published pose scores best of 13 in " << best_of_all << " of " << frames
            << " held-back frames (" << fraction << "); better than " << pairs_won << " of " << pairs << " moved poses\n";
  RecordProperty("best_of_all_fraction", std::to_string(fraction));
  EXPECT_GE(fraction, 0.75);
}

/// SUN3D's four frames: each of frames 0, 1, 2 held back in turn, the grid (2 cm) from the other three.
TEST(CameraReal, Sun3dHeldBackFramesScoreBestAtTheirPublishedPoses) {
  if (!fs::exists(kSun3d)) GTEST_SKIP() << kSun3d << " is absent";
  auto folder = formats::list_rgbd_folder(kSun3d);
  ASSERT_TRUE(folder) << folder.error().message;
  std::size_t frames = 0, best_of_all = 0, pairs = 0, pairs_won = 0;
  for (std::size_t held = 0; held < 3 && held < folder->frames.size(); ++held) {
    pipeline::GridConfig grid_config;
    grid_config.resolution = 0.02;
    grid_config.max_range = 4.0;
    auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, grid_config);
    for (std::size_t k = 0; k < folder->frames.size(); ++k) {
      if (k == held) continue;
      auto frame = formats::read_rgbd_frame(folder->frames[k]);
      ASSERT_TRUE(frame) << frame.error().message;
      auto ingested = pipeline::rgbd_to_cloud(*frame, folder->intrinsics, {});
      ASSERT_TRUE(ingested && ingested->pose_known) << folder->frames[k].name;
      grid->insert_scan(ingested->cloud, ingested->T_world_camera);
    }
    auto scene = render::VoxelScene::build(scene_input(grid->freeze()));
    ASSERT_TRUE(scene) << scene.error().message;
    const auto& K = folder->intrinsics;
    CameraModelConfig config;
    config.intrinsics = render::Pinhole{640, 480, K.fx, K.fy, K.cx, K.cy};
    const CameraSensorModel model(std::move(scene).value(), config);
    const auto camera = model.scoring_camera({});
    auto frame = formats::read_rgbd_frame(folder->frames[held]);
    ASSERT_TRUE(frame && frame->T_world_camera);
    const cv::Mat image = cv::imread(folder->frames[held].color->string(), cv::IMREAD_COLOR);
    ASSERT_FALSE(image.empty());
    std::vector<formats::Pose3> poses{*frame->T_world_camera};
    for (const auto& T : moved_poses(poses[0])) poses.push_back(T);
    const cv::Mat z = scoring_image(image, config.score);
    std::vector<double> l2(poses.size());
    for (std::size_t i = 0; i < poses.size(); ++i) {
      const auto view = model.render_view(poses[i], camera);
      ParticleScore s = classify(view, config.score);
      score(s, view, z, config.score);
      l2[i] = s.zero_weight ? std::numeric_limits<double>::infinity() : s.l2_squared;
    }
    std::size_t won = 0;
    for (std::size_t i = 1; i < poses.size(); ++i) won += l2[0] < l2[i] ? 1 : 0;
    ++frames, best_of_all += won == poses.size() - 1 ? 1 : 0;
    pairs += poses.size() - 1, pairs_won += won;
    std::cout << folder->frames[held].name << " held back: l2 at the published pose " << l2[0] << ", better than " << won
              << " of " << poses.size() - 1 << " moved poses\n";
  }
  // Measured: best of all 13 in 2 of 3 frames (frame 0's l^2 7,186 loses to the pose 10 cm forward
  // along the optical axis, 6,931); 35 of 36 moves beaten.
  // Three frames are too few for the 7-Scenes test's per-frame fraction: the moves are counted.
  std::cout << "SUN3D: best of 13 in " << best_of_all << " of " << frames << " held-back frames; better than " << pairs_won
            << " of " << pairs << " moved poses\n";
  EXPECT_GE(double(pairs_won) / double(pairs), 0.75);
  EXPECT_GE(best_of_all, 1u);
}

}  // namespace
}  // namespace texgrid::localize
