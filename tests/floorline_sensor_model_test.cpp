// The floorline likelihood-field model: per-beam sigma from eq. (7), and the true pose scores best.
#include <gtest/gtest.h>

#include <cmath>

#include "testing/floorline_test_images.hpp"
#include "localize/floorline/floorline_sensor_model.hpp"

namespace texgrid::localize {
namespace {

// A 10 m x 6 m room at 0.05 m: occupied border, free inside.
formats::Grid2D room() {
  formats::Grid2D g;
  g.width = 200;
  g.height = 120;
  g.cells.assign(static_cast<std::size_t>(g.width * g.height), formats::Cell::kFree);
  for (int x = 0; x < g.width; ++x) g.at(x, 0) = g.at(x, g.height - 1) = formats::Cell::kOccupied;
  for (int y = 0; y < g.height; ++y) g.at(0, y) = g.at(g.width - 1, y) = formats::Cell::kOccupied;
  return g;
}

// Robot at (7.8, 3, 0) faces the wall x = 9.975 (cell centre of the last column): 2.175 m ahead.
constexpr formats::Pose2 kTruth{7.8, 3.0, 0.0};
constexpr double kWallAhead = 9.975 - 7.8;

formats::CameraConfig camera() {
  formats::CameraConfig cam;
  cam.pitch_deg = 10.0;
  cam.height_m = 0.3;
  return cam;
}

FloorlineModelConfig model_config() {
  FloorlineModelConfig config;
  config.camera = camera();
  return config;
}

TEST(FloorlineSensorModel, TruePoseScoresBest) {
  const auto grid = room();
  int calls = 0;
  auto fake_images = [&](const formats::CameraFrame&, const formats::RobotLog*) {
    ++calls;
    return test::render_wall_image(camera(), kWallAhead);
  };
  const FloorlineSensorModel model(grid, model_config(), fake_images);
  formats::CameraFrame frame;
  frame.t = 1.0;
  const Observation z{1.0, nullptr, &frame, nullptr};
  ASSERT_TRUE(model.accepts(z));
  EXPECT_FALSE(model.accepts(Observation{}));
  const std::vector<formats::Pose2> poses = {kTruth, {7.5, 3.0, 0.0}, {8.1, 3.0, 0.0}, {7.8, 3.0, 0.15}};
  std::vector<double> out(poses.size());
  model.log_likelihood(z, poses, out);
  for (std::size_t i = 1; i < poses.size(); ++i) EXPECT_GT(out[0], out[i] + 1.0) << "pose " << i;
  model.log_likelihood(z, poses, out);  // the same observation again: extracted once
  EXPECT_EQ(calls, 1);
  EXPECT_GT(model.terms(z), 20.0);
}

TEST(FloorlineSensorModel, FindsTheLogImageNearestTheScan) {
  const auto grid = room();
  std::vector<double> asked;
  auto fake_images = [&](const formats::CameraFrame& frame, const formats::RobotLog*) {
    asked.push_back(frame.t);
    return test::render_wall_image(camera(), kWallAhead);
  };
  formats::RobotLog log;
  log.camera = camera();  // the model's config names none: the log's is used
  log.images = {{1.0, "a.png", {}}, {2.0, "b.png", {}}, {3.0, "c.png", {}}};
  const FloorlineSensorModel model(grid, {}, fake_images);
  EXPECT_EQ(model.frame_for(Observation{2.1, nullptr, nullptr, &log}), &log.images[1]);
  EXPECT_EQ(model.frame_for(Observation{2.5, nullptr, nullptr, &log}), nullptr);  // 0.5 s from any frame
  EXPECT_FALSE(model.accepts(Observation{2.5, nullptr, nullptr, &log}));
  const std::vector<formats::Pose2> poses = {kTruth, {7.5, 3.0, 0.0}};
  std::vector<double> out(2);
  model.log_likelihood(Observation{2.9, nullptr, nullptr, &log}, poses, out);
  EXPECT_EQ(asked, std::vector<double>{3.0});
  EXPECT_GT(out[0], out[1] + 1.0);
}

TEST(FloorlineSensorModel, FarReadingsGetWiderSigma) {
  const auto grid = room();
  const FloorlineSensorModel model(grid, model_config());
  FloorlineReading near, far;
  near.range_m = 1.0;
  near.sigma_range_m = 0.01;
  near.sigma_bearing_rad = 0.003;
  far = near;
  far.range_m = 4.0;
  far.sigma_range_m = 0.16;
  EXPECT_GT(model.beam_sigma(far), model.beam_sigma(near));
  EXPECT_NEAR(model.beam_sigma(near), std::sqrt(0.05 * 0.05 + 0.01 * 0.01 + 0.003 * 0.003), 1e-12);
  // A reading 0.1 m off the wall costs a sharp beam more than a vague one.
  near.range_m = kWallAhead - 0.1;
  far.range_m = kWallAhead - 0.1;
  const double sharp = model.score({near}, kTruth) - model.score({near}, {7.9, 3.0, 0.0});
  const double vague = model.score({far}, kTruth) - model.score({far}, {7.9, 3.0, 0.0});
  EXPECT_LT(sharp, vague);  // moving onto the wall helps the sharp beam more
  EXPECT_LT(sharp, 0.0);
}

TEST(FloorlineSensorModel, UnreadableOrBoundaryFreeImagesScoreFlat) {
  const auto grid = room();
  auto no_image = [](const formats::CameraFrame&, const formats::RobotLog*) { return cv::Mat(); };
  const FloorlineSensorModel model(grid, model_config(), no_image);
  formats::CameraFrame frame;
  const Observation z{0.0, nullptr, &frame, nullptr};
  const std::vector<formats::Pose2> poses = {kTruth, {2.0, 2.0, 1.0}};
  std::vector<double> out(2, 5.0);
  model.log_likelihood(z, poses, out);
  EXPECT_EQ(out[0], 0.0);
  EXPECT_EQ(out[1], 0.0);
  EXPECT_EQ(model.terms(z), 1.0);
}

TEST(FloorlineSensorModel, SelectSubsamplesAndDropsVagueBeams) {
  const auto grid = room();
  FloorlineModelConfig config = model_config();
  config.beams = 10;
  config.sigma_max_m = 0.5;
  const FloorlineSensorModel model(grid, config);
  std::vector<FloorlineReading> scan(40);
  for (std::size_t i = 0; i < scan.size(); ++i) {
    scan[i].range_m = 1.0;
    scan[i].sigma_range_m = i < 5 ? 2.0 : 0.01;  // 5 hopeless beams
  }
  const auto picked = model.select(scan);
  EXPECT_EQ(picked.size(), 10u);
  for (const auto& r : picked) EXPECT_LT(r.sigma_range_m, 1.0);
}

}  // namespace
}  // namespace texgrid::localize
