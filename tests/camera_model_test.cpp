// The camera sensor model of section V-B on a synthetic textured room: normalization invariance,
// the masked score (GapScoring::kMask), the true pose scoring best, zero weight past 50% missing
// occupancy, delayed resampling through the particle filter, global localization's first-update
// candidates and tracking's start candidates, images read from a robot log, bad inputs.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/photo.hpp>
#include <random>

#include "localize/camera/camera_compare.hpp"
#include "localize/camera/camera_sensor_model.hpp"
#include "localize/core/motion_model.hpp"
#include "localize/core/particle_filter.hpp"
#include "testing/camera_room.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid::localize {
namespace {

using test::look;

render::VoxelScene room_scene() { return render::VoxelScene::build(test::camera_room()).value(); }

cv::Mat random_image(int w, int h, std::uint64_t seed) {
  cv::Mat m(h, w, CV_8UC3);
  std::mt19937_64 rng(seed);
  std::uniform_int_distribution<int> value(40, 199);
  for (auto it = m.begin<cv::Vec3b>(); it != m.end<cv::Vec3b>(); ++it)
    *it = cv::Vec3b(std::uint8_t(value(rng)), std::uint8_t(value(rng)), std::uint8_t(value(rng)));
  return m;
}

/// A hole at the image border of a two-color image (upper half cream, lower half brown), filled.
TEST(ImageScore, InpaintingFillsHolesAtTheBorderFromTheirSurroundings) {
  cv::Mat image(48, 64, CV_8UC3, cv::Scalar(180, 200, 210));
  image.rowRange(24, 48).setTo(cv::Scalar(100, 60, 40));
  const cv::Rect holes[] = {{0, 0, 20, 12}, {20, 0, 24, 10}, {0, 0, 64, 8}, {40, 30, 24, 18}};
  for (const cv::Rect& hole : holes) {
    cv::Mat damaged = image.clone(), mask(image.size(), CV_8UC1, cv::Scalar(0));
    damaged(hole).setTo(cv::Scalar(0, 0, 0));  // what the renderer leaves in unrendered pixels
    mask(hole).setTo(255);
    const cv::Mat filled = inpaint_navier_stokes(damaged, mask, 3.0);
    cv::Mat diff;
    cv::absdiff(filled, image, diff);
    double worst = 0.0;
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_LE(worst, 2.0) << hole;
    if (hole.y > 0) continue;
    // What this guards against: OpenCV alone fills holes at the top border from their own (black) pixels.
    cv::Mat plain;
    cv::inpaint(damaged, mask, plain, 3.0, cv::INPAINT_NS);
    cv::absdiff(plain, image, diff);
    cv::minMaxLoc(diff.reshape(1), nullptr, &worst);
    EXPECT_GT(worst, 50.0) << hole;
  }
}

TEST(ImageScore, NormalizationIsInvariantToGainAndOffset) {
  const cv::Mat a = random_image(64, 48, 1);
  cv::Mat b;
  a.convertTo(b, CV_8UC3, 1.25, -30.0);  // brighter contrast, darker: stays within [20, 220]
  const double same = squared_l2(normalize_channels(a), normalize_channels(b));
  const double other = squared_l2(normalize_channels(a), normalize_channels(random_image(64, 48, 2)));
  EXPECT_LT(same, 1e-3 * other);
  EXPECT_NEAR(other, 2.0 * 64 * 48 * 3, 0.1 * 64 * 48 * 3);  // unrelated: about 2 per value
  const cv::Mat n = normalize_channels(a);
  cv::Scalar mean, sd;
  cv::meanStdDev(n, mean, sd);
  for (int c = 0; c < 3; ++c) {
    EXPECT_NEAR(mean[c], 0.0, 1e-4);
    EXPECT_NEAR(sd[c], 1.0, 1e-4);
  }
  EXPECT_THROW(normalize_channels(cv::Mat(4, 4, CV_8UC1)), std::invalid_argument);
  EXPECT_THROW(squared_l2(n, normalize_channels(random_image(32, 24, 3))), std::invalid_argument);
}

/// GapScoring::kMask: the whole-image l^2 under a full mask, blind to what lies outside the mask,
/// normalized over the masked pixels alone, scaled to the whole image.
TEST(ImageScore, MaskedL2ComparesTheMaskedPixelsOnly) {
  const cv::Mat a = random_image(64, 48, 1), b = random_image(64, 48, 2);
  const cv::Mat all(48, 64, CV_8UC1, cv::Scalar(255));
  const double whole = squared_l2(normalize_channels(a), normalize_channels(b));
  EXPECT_NEAR(masked_squared_l2(a, normalize_channels(b), all), whole, 1e-6 * whole);
  // The render's right half is a gap (black, as the renderer leaves it): outside the mask it
  // cannot matter, and a camera image equal to the render there scores 0 up to rounding.
  cv::Mat mask(48, 64, CV_8UC1, cv::Scalar(0)), render = a.clone();
  mask.colRange(0, 32).setTo(255);
  render.colRange(32, 64).setTo(cv::Scalar(0, 0, 0));
  cv::Mat camera = a.clone();
  camera.colRange(32, 64).setTo(cv::Scalar(250, 10, 128));
  EXPECT_LT(masked_squared_l2(render, normalize_channels(camera), mask), 1e-3);
  // Gain and offset on the masked half only (the camera normalized over all of itself) change nothing.
  cv::Mat brighter = camera.clone();
  camera.colRange(0, 32).convertTo(brighter.colRange(0, 32), CV_8UC3, 1.25, -30.0);
  EXPECT_LT(masked_squared_l2(render, normalize_channels(brighter), mask), 1e-4 * 2.0 * 64 * 48 * 3);  // 8-bit rounding
  // Unrelated images: about 2 per value of the whole image, whatever share is masked.
  EXPECT_NEAR(masked_squared_l2(render, normalize_channels(b), mask), 2.0 * 64 * 48 * 3, 0.15 * 64 * 48 * 3);
  const cv::Mat none(48, 64, CV_8UC1, cv::Scalar(0));
  EXPECT_DOUBLE_EQ(masked_squared_l2(a, normalize_channels(b), none), 6.0 * 64 * 48);  // nothing to compare
  EXPECT_THROW(masked_squared_l2(a, normalize_channels(b), cv::Mat(24, 32, CV_8UC1)), std::invalid_argument);
}

/// A render with a hole, scored against itself (the hole black in the "camera image"): masked, the
/// hole is left out and the l^2 is 0; inpainted, the filled hole differs from the black.
TEST(ImageScore, MaskedGapsAreLeftOutInpaintedGapsCompared) {
  const render::VoxelScene scene = room_scene();
  const render::Pinhole cam{64, 48, 60.0, 60.0, 32.0, 24.0};
  const auto view = render::render_voxels(scene, cam, look({0.5, 1.0, 0.3}, {1, 0, 0}, {0, -1, 0}));
  const cv::Mat z = normalize_channels(view.color);
  CameraScoreConfig config;
  ParticleScore inpainted_score = classify(view, config);
  ASSERT_GT(inpainted_score.missing_occupancy, 0.0);
  ASSERT_FALSE(inpainted_score.zero_weight);
  ParticleScore masked_score = inpainted_score;
  score(inpainted_score, view, z, config);
  config.gaps = GapScoring::kMask;
  score(masked_score, view, z, config);
  EXPECT_LT(masked_score.l2_squared, 1e-3);
  EXPECT_GT(inpainted_score.l2_squared, 100.0);
}

TEST(ImageScore, DelayedResamplingNeedsMoreThanT2ParticlesOverT1) {
  CameraScoreConfig config;  // t1 2.5 %, t2 half
  std::vector<ParticleScore> scores(10);
  for (int i = 0; i < 5; ++i) scores[i].missing_texture = 0.03;
  EXPECT_FALSE(delays_resampling(scores, config));  // exactly half: not more than t2
  scores[5].missing_texture = 0.026;
  EXPECT_TRUE(delays_resampling(scores, config));
  scores[5].missing_texture = 0.025;  // at t1: not over it
  EXPECT_FALSE(delays_resampling(scores, config));
}

double effective_sample_size(const std::vector<double>& l2, double sigma2) {
  double sum = 0.0, sum_sq = 0.0;
  for (const double v : l2) {
    const double w = std::exp(-(v - l2.front()) / (2.0 * sigma2));
    sum += w, sum_sq += w * w;
  }
  return sum * sum / sum_sq;
}

TEST(ImageScore, TemperatureFromTheSpreadGivesTheTargetEffectiveSampleSize) {
  std::mt19937_64 rng(5);
  std::normal_distribution<double> spread(2000.0, 300.0);
  std::vector<double> l2(200);
  for (double& v : l2) v = spread(rng);
  for (const double target : {0.1, 0.5, 0.9}) {
    const auto sigma2 = sigma2_for_effective_sample_size(l2, target);
    ASSERT_TRUE(sigma2);
    EXPECT_NEAR(effective_sample_size(l2, *sigma2), target * 200.0, 0.5) << target;
  }
  // Scaling l^2 scales sigma^2 with it (the rule has no unit of its own); shifting it changes nothing.
  std::vector<double> scaled = l2, shifted = l2;
  for (double& v : scaled) v *= 3.0;
  for (double& v : shifted) v += 5000.0;
  EXPECT_NEAR(*sigma2_for_effective_sample_size(scaled, 0.5), 3.0 * *sigma2_for_effective_sample_size(l2, 0.5), 1e-6 * 3.0 * *sigma2_for_effective_sample_size(l2, 0.5));
  EXPECT_NEAR(*sigma2_for_effective_sample_size(shifted, 0.5), *sigma2_for_effective_sample_size(l2, 0.5), 1e-6 * *sigma2_for_effective_sample_size(l2, 0.5));
  // Equal l^2 (or one particle): no temperature to find; update_sigma2 falls back to the constant.
  EXPECT_FALSE(sigma2_for_effective_sample_size(std::vector<double>(5, 7.0), 0.5));
  EXPECT_FALSE(sigma2_for_effective_sample_size(std::vector<double>{3.0}, 0.5));
  CameraScoreConfig config;
  std::vector<ParticleScore> scores(3);
  for (auto& s : scores) s.scored = true, s.l2_squared = 10.0;
  EXPECT_EQ(update_sigma2(scores, config), config.sigma2);
  scores[1].l2_squared = 20.0;
  scores[2].zero_weight = true;  // left out of the set
  const double s2 = update_sigma2(scores, config);
  EXPECT_NEAR(effective_sample_size({10.0, 20.0}, s2), std::max(1.0, config.target_ess_fraction * 2.0), 1e-3);
  config.temperature = Temperature::kConstant;
  EXPECT_EQ(update_sigma2(scores, config), config.sigma2);
}

/// The true pose against 0.1 m, 5 cm and 0.08 rad perturbations, the camera image a sharper render
/// with other gain and offset.
void expect_true_pose_scores_best(GapScoring gaps) {
  CameraModelConfig config;
  config.score.gaps = gaps;
  const CameraSensorModel model(room_scene(), config);
  const render::Pinhole full{320, 240, 300.0, 300.0, 160.0, 120.0};
  const auto truth = look({0.5, 0.6, 0.6}, {1, 0.3, -0.15}, {0.3, -1, 0});
  // The "camera image": a sharper render of the map, with other gain and offset.
  cv::Mat camera;
  render::render_voxels(model.scene(), full, truth).color.convertTo(camera, CV_8UC3, 0.8, 25.0);
  const cv::Mat z = scoring_image(camera, config.score);
  std::vector<formats::Pose3> poses{truth};
  for (const Eigen::Vector3d& d : {Eigen::Vector3d(0.1, 0, 0), Eigen::Vector3d(-0.1, 0, 0), Eigen::Vector3d(0, 0.1, 0),
                                  Eigen::Vector3d(0, -0.1, 0), Eigen::Vector3d(0, 0, 0.05)}) {
    poses.push_back(truth);
    poses.back().translation() += d;
  }
  for (const double yaw : {-0.08, 0.08}) {
    poses.push_back(truth);
    poses.back().linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * truth.linear();
  }
  std::vector<double> out(poses.size());
  const auto w = model.weigh_camera_poses(z, full.scaled(64, 48), poses, out);
  EXPECT_FALSE(w.batch.skip_resampling);
  EXPECT_EQ(w.batch.zero_weight, 0u);
  for (std::size_t i = 1; i < poses.size(); ++i) EXPECT_LT(out[i], out[0]) << "perturbation " << i << ", gaps " << int(gaps);
  EXPECT_TRUE(std::isfinite(out[0]));
}

TEST(CameraModel, TruePoseScoresBestAmongPerturbedPoses) {
  expect_true_pose_scores_best(GapScoring::kInpaint);
  expect_true_pose_scores_best(GapScoring::kMask);
}

TEST(CameraModel, MoreThanHalfMissingOccupancyIsZeroWeight) {
  const CameraSensorModel model(room_scene());
  const render::Pinhole cam{64, 48, 60.0, 60.0, 32.0, 24.0};
  const std::vector<formats::Pose3> poses{look({-1.0, 1.0, 0.5}, {-1, 0, 0}, {0, 1, 0}),  // outside, looking away
                                          look({0.5, 1.0, 0.3}, {1, 0, 0}, {0, -1, 0})};  // the hole, < 50 %
  std::vector<double> out(poses.size());
  const auto w = model.weigh_camera_poses(normalize_channels(random_image(64, 48, 4)), cam, poses, out);
  EXPECT_EQ(w.batch.zero_weight, 1u);
  EXPECT_TRUE(w.scores[0].zero_weight);
  EXPECT_EQ(out[0], -std::numeric_limits<double>::infinity());
  EXPECT_GT(w.scores[1].missing_occupancy, 0.0);
  EXPECT_LE(w.scores[1].missing_occupancy, 0.5);
  EXPECT_TRUE(std::isfinite(out[1]));  // inpainted and scored
}

/// A robot log with one camera frame (looking up under the table or not) in a folder of its own:
/// ctest runs these tests in parallel processes, so a shared folder would be removed under another.
struct CameraLog {
  testing::TempDir dir{"camera_model"};
  formats::RobotLog log;
  explicit CameraLog(double pitch_deg) {
    cv::imwrite((dir / "frame.png").string(), random_image(320, 240, 5));
    formats::CameraConfig camera;
    camera.height_m = 0.2, camera.pitch_deg = pitch_deg;
    log.camera = camera;
    log.images.push_back({1.0, "frame.png", {}});
    log.dir = dir.path();
  }
};

TEST(CameraModel, DelayedResamplingReachesTheParticleFilter) {
  const CameraSensorModel model(room_scene());
  CameraLog under(-90.0);  // looking straight up at the never-observed underside of the table
  const Observation z{1.0, nullptr, nullptr, &under.log};
  ASSERT_TRUE(model.accepts(z));
  ParticleFilterConfig config;
  config.kld.enabled = false, config.recovery.enabled = false;
  config.particles.initial = 40;
  ParticleFilter filter(config, nullptr, 3);
  filter.init_gaussian({1.0, 1.0, 0.0}, {0.05, 0.05, 0.1});
  const auto before = filter.poses();
  OdometryMotionModel motion;
  const auto stats = filter.update({}, motion, model, z);
  EXPECT_TRUE(stats.resampling_delayed);
  EXPECT_FALSE(stats.resampled);
  for (double w : filter.weights()) EXPECT_NEAR(w, 1.0 / 40.0, 1e-12);
  // Looking level from the same place the views are textured: the filter weighs and resamples.
  CameraLog level(0.0);
  const CameraSensorModel model2(room_scene());
  const auto stats2 = filter.update({}, motion, model2, Observation{1.0, nullptr, nullptr, &level.log});
  EXPECT_FALSE(stats2.resampling_delayed);
  EXPECT_TRUE(stats2.resampled);
}

TEST(CameraModel, GlobalLocalizationWeighsItsCandidatesAtTheFirstUpdate) {
  CameraModelConfig config;
  EXPECT_EQ(CameraSensorModel(room_scene(), config).global_candidates(), 40u);  // as the laser models
  config.global_candidates = 3;
  const CameraSensorModel model(room_scene(), config);
  formats::Grid2D floor;  // a free 0.4 m square around (1, 1)
  floor.width = floor.height = 8, floor.origin = {0.8, 0.8};
  floor.cells.assign(64, formats::Cell::kFree);
  const FreeSpace free_space(floor);
  ParticleFilterConfig filter_config;
  filter_config.kld.enabled = false, filter_config.recovery.enabled = false;
  filter_config.particles.initial = 10;
  ParticleFilter filter(filter_config, &free_space, 5);
  filter.init_uniform(model.global_candidates());
  CameraLog level(0.0);
  const auto stats = filter.update({}, OdometryMotionModel{}, model, Observation{1.0, nullptr, nullptr, &level.log});
  EXPECT_EQ(stats.particles_weighted, 30u);
  EXPECT_TRUE(stats.resampled);
  EXPECT_EQ(stats.particles_after, 10u);
}

TEST(CameraModel, TrackingWeighsItsStartCandidatesAtTheFirstImage) {
  CameraModelConfig config;
  EXPECT_EQ(CameraSensorModel(room_scene(), config).tracking_candidates(), 1u);  // off by default
  config.tracking_candidates = 3;
  const CameraSensorModel model(room_scene(), config);
  ParticleFilterConfig filter_config;
  filter_config.kld.enabled = false, filter_config.recovery.enabled = false;
  filter_config.particles.initial = 10;
  ParticleFilter filter(filter_config, nullptr, 5);
  filter.init_gaussian({1.0, 1.0, 0.0}, {0.1, 0.1, 0.1}, model.tracking_candidates());
  CameraLog level(0.0);
  const Observation z{1.0, nullptr, nullptr, &level.log};
  const auto stats = filter.weigh_start(model, z);
  EXPECT_EQ(stats.particles_weighted, 30u);
  EXPECT_TRUE(stats.resampled);
  EXPECT_EQ(stats.particles_after, 10u);
  EXPECT_EQ(filter.steps(), 1u);  // still step 0, now weighted
  ASSERT_EQ(filter.poses().size(), 30u);
  const auto w = filter.weights();
  EXPECT_GT(*std::max_element(w.begin(), w.end()), 1.5 / 30.0);  // the image told the draws apart
  EXPECT_THROW(
      {
        filter.update({}, OdometryMotionModel{}, model, z);
        filter.weigh_start(model, z);
      },
      std::logic_error);
  EXPECT_EQ(filter.poses().size(), 10u);  // the update weighed the resampled set
}

/// weigh_all_scored hands back what its log-weights were made of: each scored pose's weight is
/// -l^2 / (2 sigma^2) with the sigma^2 it reports (the run's, from the data), the same weights as
/// weigh_all's; with the constant temperature that sigma^2 is the configured one.
TEST(CameraModel, ScoredWeighingReportsTheTemperatureItsWeightsUsed) {
  CameraLog level(0.0);
  const Observation z{1.0, nullptr, nullptr, &level.log};
  std::vector<formats::Pose2> poses;
  for (int i = 0; i < 12; ++i) poses.push_back({0.8 + 0.05 * i, 1.0 + 0.02 * (i % 3), 0.1 * (i % 5) - 0.2});
  for (const auto temperature : {Temperature::kRunEffectiveSampleSize, Temperature::kConstant}) {
    CameraModelConfig config;
    config.score.temperature = temperature;
    const CameraSensorModel model(room_scene(), config), plain(room_scene(), config);
    std::vector<double> out(poses.size()), plain_out(poses.size());
    const CameraWeighing w = model.weigh_all_scored(z, poses, out);
    const auto batch = plain.weigh_all(z, poses, plain_out);
    ASSERT_TRUE(batch);
    ASSERT_FALSE(w.batch.skip_resampling);
    EXPECT_EQ(batch->skip_resampling, w.batch.skip_resampling);
    ASSERT_EQ(w.scores.size(), poses.size());
    ASSERT_GT(w.sigma2, 0.0);
    if (temperature == Temperature::kConstant) EXPECT_EQ(w.sigma2, config.score.sigma2);
    else EXPECT_NE(w.sigma2, config.score.sigma2);  // from the spread of this set's l^2
    std::size_t scored = 0;
    for (std::size_t i = 0; i < poses.size(); ++i) {
      EXPECT_EQ(out[i], plain_out[i]) << i;
      if (!w.scores[i].scored || w.scores[i].zero_weight) continue;
      ++scored;
      EXPECT_DOUBLE_EQ(out[i], -w.scores[i].l2_squared / (2.0 * w.sigma2)) << i;
    }
    EXPECT_GE(scored, 2u);
  }
}

/// The run's temperature over its latest updates only (CameraScoreConfig::temperature_window): after
/// a wide set (a global start) a gathered set is weighed with its own sigma^2, not the run's median.
TEST(CameraModel, TemperatureWindowForgetsTheRunsFirstUpdates) {
  CameraLog level(0.0);
  const Observation z{1.0, nullptr, nullptr, &level.log};
  std::vector<formats::Pose2> wide, gathered;
  for (int i = 0; i < 12; ++i) {
    wide.push_back({0.4 + 0.1 * i, 0.7 + 0.15 * (i % 4), 0.2 * (i % 5) - 0.4});
    gathered.push_back({1.0 + 0.01 * i, 1.0 + 0.01 * (i % 3), 0.01 * (i % 5)});
  }
  // The sigma^2 of the second weighing, after the wide set (own: each update's set on its own).
  const auto second_sigma2 = [&](const CameraModelConfig& config, double* first = nullptr) {
    const CameraSensorModel model(room_scene(), config);
    std::vector<double> out(wide.size());
    const double s = model.weigh_all_scored(z, wide, out).sigma2;
    if (first != nullptr) *first = s;
    return model.weigh_all_scored(z, gathered, out).sigma2;
  };
  CameraModelConfig whole, recent, own;
  recent.score.temperature_window = 1;
  own.score.temperature = Temperature::kEffectiveSampleSize;
  double wide_own = 0.0;
  const double gathered_own = second_sigma2(own, &wide_own);
  ASSERT_GT(std::abs(wide_own - gathered_own), 1.0) << "the two sets ask for different temperatures";
  EXPECT_DOUBLE_EQ(second_sigma2(recent), gathered_own) << "the latest update alone";
  EXPECT_DOUBLE_EQ(second_sigma2(whole), std::max(wide_own, gathered_own)) << "the median of both (the upper of two)";
}

TEST(CameraModel, ObservationsWithoutAReadableImageAreNotAccepted) {
  const CameraSensorModel model(room_scene());
  CameraLog log(0.0);
  EXPECT_FALSE(model.accepts(Observation{5.0, nullptr, nullptr, &log.log}));  // no frame within 0.25 s
  std::filesystem::remove(log.dir / "frame.png");
  EXPECT_FALSE(model.accepts(Observation{1.0, nullptr, nullptr, &log.log}));
  EXPECT_FALSE(model.accepts(Observation{1.0, nullptr, nullptr, nullptr}));
}

TEST(CameraCompare, TriptychHasThreePanels) {
  const CameraSensorModel model(room_scene());
  const auto view = model.render_view(look({1.0, 1.0, 0.8}, {0, 0, -1}, {1, 0, 0}), {64, 48, 60.0, 60.0, 32.0, 24.0});
  const cv::Mat t = comparison_triptych(random_image(320, 240, 6), view, model.config().score, {160, 120});
  EXPECT_EQ(t.cols, 480);
  EXPECT_EQ(t.rows, 120);
}

}  // namespace
}  // namespace texgrid::localize
