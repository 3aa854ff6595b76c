// The floorline steps on synthetic images with known answers.
#include <gtest/gtest.h>

#include <cmath>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

#include "testing/floorline_test_images.hpp"
#include "localize/floorline/floor_projection.hpp"
#include "localize/floorline/floorline.hpp"

namespace texgrid::localize {
namespace {

int count(const cv::Mat& m) { return cv::countNonZero(m); }

TEST(FloorlineSteps, HueMinusSaturationSaturatesAtZero) {
  cv::Mat bgr(1, 3, CV_8UC3);
  bgr.at<cv::Vec3b>(0, 0) = {200, 100, 100};  // blue: hue 240 deg, saturation 0.5
  bgr.at<cv::Vec3b>(0, 1) = test::kFloorBgr;   // saturation above hue
  bgr.at<cv::Vec3b>(0, 2) = {90, 90, 90};      // gray: no hue, no saturation
  FloorlineImages im;
  split_hsv(bgr, /*full_range_hue=*/true, im);
  EXPECT_NEAR(im.hue.at<std::uint8_t>(0, 0), 170, 1);  // 240/360 * 255
  EXPECT_NEAR(im.saturation.at<std::uint8_t>(0, 0), 128, 1);
  EXPECT_EQ(im.value.at<std::uint8_t>(0, 0), 200);
  EXPECT_NEAR(im.subtracted.at<std::uint8_t>(0, 0), 42, 2);
  EXPECT_GT(im.saturation.at<std::uint8_t>(0, 1), im.hue.at<std::uint8_t>(0, 1));
  EXPECT_EQ(im.subtracted.at<std::uint8_t>(0, 1), 0);  // negative difference clamps to 0
  EXPECT_EQ(im.subtracted.at<std::uint8_t>(0, 2), 0);
  split_hsv(bgr, /*full_range_hue=*/false, im);
  EXPECT_EQ(im.hue.at<std::uint8_t>(0, 0), 120);  // OpenCV's 0..179 scale
}

TEST(FloorlineSteps, ShadowOnTheFloorAddsNoEdge) {
  cv::Mat bgr = test::render_row_image(64, 48, 20);
  bgr(cv::Rect(0, 30, 64, 18)) *= 0.5;  // a shadow: same hue and saturation, half the value
  FloorlineImages im;
  split_hsv(bgr, true, im);
  const cv::Mat edges = detect_edges(im.subtracted, {});
  EXPECT_EQ(count(edges.rowRange(24, 48)), 0);
  EXPECT_GT(count(edges.rowRange(18, 22)), 50);
  cv::Mat gray, gray_edges;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  cv::Canny(gray, gray_edges, 20, 60);
  EXPECT_GT(count(gray_edges.rowRange(26, 34)), 50);  // the paper's Fig. 2: gray edges see the shadow
}

TEST(FloorlineSteps, CannyFindsTheStepRow) {
  cv::Mat img(40, 50, CV_8U, cv::Scalar(0));
  img.rowRange(0, 15).setTo(100);
  const cv::Mat edges = detect_edges(img, {});
  EXPECT_EQ(count(edges), count(edges.rowRange(14, 16)));
  EXPECT_GE(count(edges.rowRange(14, 16)), 48);
  FloorlineConfig strict;
  strict.canny_low = strict.canny_high = 10000.0;
  EXPECT_EQ(count(detect_edges(img, strict)), 0);
}

TEST(FloorlineSteps, SmoothingBeforeCannySuppressesPixelNoise) {
  cv::Mat img(60, 80, CV_8U);
  cv::RNG rng(1);
  rng.fill(img, cv::RNG::NORMAL, 50, 6);  // a textured floor in the subtracted image
  img.rowRange(0, 20).setTo(0);
  FloorlineConfig raw;
  raw.canny_blur_sigma_px = 0.0;
  const FloorlineConfig smoothed;  // default: sigma 1.4
  EXPECT_GT(count(detect_edges(img, raw).rowRange(25, 60)), 50);
  EXPECT_LT(count(detect_edges(img, smoothed).rowRange(25, 60)), 5);
  EXPECT_GE(count(detect_edges(img, smoothed).rowRange(18, 22)), 75);  // the boundary survives
}

TEST(FloorlineSteps, SmallGroupsAreRemoved) {
  cv::Mat img(30, 30, CV_8U, cv::Scalar(0));
  img(cv::Rect(2, 2, 3, 3)).setTo(255);    // 9 px: removed
  img(cv::Rect(10, 2, 10, 1)).setTo(255);  // 10 px: kept (exactly the minimum)
  img(cv::Rect(5, 20, 20, 1)).setTo(255);  // 20 px line
  img.at<std::uint8_t>(25, 25) = 255;      // a lone pixel
  const cv::Mat out = remove_small_components(img, 10);
  EXPECT_EQ(count(out), 30);
  EXPECT_EQ(count(out(cv::Rect(2, 2, 3, 3))), 0);
  EXPECT_EQ(out.at<std::uint8_t>(25, 25), 0);
  // Diagonal neighbours connect (8-connectivity): a 12 px diagonal survives.
  cv::Mat diag(20, 20, CV_8U, cv::Scalar(0));
  for (int i = 0; i < 12; ++i) diag.at<std::uint8_t>(i, i) = 255;
  EXPECT_EQ(count(remove_small_components(diag, 10)), 12);
  EXPECT_EQ(count(remove_small_components(cv::Mat(8, 8, CV_8U, cv::Scalar(0)), 10)), 0);
}

TEST(FloorlineSteps, DilationIsARadiusTwoDisk) {
  cv::Mat img(11, 11, CV_8U, cv::Scalar(0));
  img.at<std::uint8_t>(5, 5) = 255;
  const cv::Mat out = dilate_disk(img, 2);
  EXPECT_EQ(out.at<std::uint8_t>(5, 7), 255);
  EXPECT_EQ(out.at<std::uint8_t>(3, 5), 255);
  EXPECT_EQ(out.at<std::uint8_t>(6, 6), 255);
  EXPECT_EQ(out.at<std::uint8_t>(3, 3), 0);  // corner of the 5x5 square is outside the disk
  EXPECT_EQ(out.at<std::uint8_t>(5, 8), 0);
  EXPECT_EQ(count(dilate_disk(img, 0)), 1);
}

TEST(FloorlineSteps, RaysHitALineAtTheRightPlace) {
  cv::Mat img(100, 101, CV_8U, cv::Scalar(0));
  img.row(40).setTo(255);
  const cv::Point origin(50, 99);
  const auto rays = cast_rays(img, nullptr, origin, 5, 60.0);  // -30, -15, 0, 15, 30 deg
  ASSERT_EQ(rays.size(), 5u);
  for (const auto& ray : rays) {
    ASSERT_TRUE(ray.hit.has_value());
    EXPECT_EQ(ray.hit->y, 40);
    EXPECT_NEAR(ray.hit->x, 50 + 59 * std::tan(ray.angle_rad), 1.0);
  }
  EXPECT_LT(rays.front().hit->x, rays.back().hit->x);  // fan order: left to right
  // Refinement walks through a thick blob to the thin line inside it.
  cv::Mat thin(100, 101, CV_8U, cv::Scalar(0));
  thin.row(40).setTo(255);
  const cv::Mat thick = dilate_disk(thin, 2);
  const auto refined = cast_rays(thick, &thin, origin, 1, 0.0);
  ASSERT_TRUE(refined[0].hit.has_value());
  EXPECT_EQ(refined[0].hit->y, 40);
  EXPECT_EQ(cast_rays(thick, nullptr, origin, 1, 0.0)[0].hit->y, 42);
}

TEST(FloorlineSteps, RaysThatMissHaveNoHit) {
  const cv::Mat empty(60, 80, CV_8U, cv::Scalar(0));
  const auto rays = cast_rays(empty, nullptr, {40, 59}, 9, 180.0);
  ASSERT_EQ(rays.size(), 9u);
  for (const auto& ray : rays) {
    EXPECT_FALSE(ray.hit.has_value());
    EXPECT_TRUE(cv::Rect(0, 0, 80, 60).contains(ray.end));
  }
  EXPECT_TRUE(cast_rays(empty, nullptr, {40, 59}, 0, 180.0).empty());
}

// The whole pipeline: a boundary at a known row gives the flat-floor range of that row.
TEST(Floorline, BoundaryRowGivesAnalyticRange) {
  formats::CameraConfig cam;  // 320 x 240, horizontal, 0.19 m up
  const int boundary_row = 160;  // 40 rows below the principal point
  const auto result = extract_floorline(test::render_row_image(cam.width, cam.height, boundary_row), cam);
  const double forward = cam.height_m * cam.fy() / (boundary_row - cam.cy());  // eq. (3), ~1.71 m
  ASSERT_GT(result.scan.size(), 20u);
  for (const auto& r : result.scan) {
    EXPECT_NEAR(r.range_m * std::cos(r.bearing_rad), forward, 0.02 * forward);
    EXPECT_NEAR(r.pixel.y, boundary_row, 1);
    EXPECT_GT(r.sigma_range_m, 0.0);
    EXPECT_GT(r.sigma_bearing_rad, 0.0);
  }
}

TEST(Floorline, PitchedCameraSeesTheWallBase) {
  formats::CameraConfig cam;
  cam.pitch_deg = 12.0;
  cam.x_m = 0.15;
  cam.y_m = 0.05;
  cam.height_m = 0.4;
  for (double wall_x : {1.0, 2.0, 3.0}) {
    const auto result = extract_floorline(test::render_wall_image(cam, wall_x), cam);
    ASSERT_GT(result.scan.size(), 15u) << wall_x;
    for (const auto& r : result.scan) {
      const double x = r.range_m * std::cos(r.bearing_rad);
      // 1 px of rounding error, in metres, plus 1% for the edge pixel's half-pixel offset.
      EXPECT_NEAR(x, wall_x, 2.0 * r.sigma_range_m + 0.01 * wall_x) << "bearing " << r.bearing_rad;
    }
  }
}

TEST(Floorline, NoBoundaryGivesNoReadingsNotZeros) {
  formats::CameraConfig cam;
  const cv::Mat floor_only(cam.height, cam.width, CV_8UC3,
                           cv::Scalar(test::kFloorBgr[0], test::kFloorBgr[1], test::kFloorBgr[2]));
  const auto result = extract_floorline(floor_only, cam);
  EXPECT_EQ(result.rays_hit, 0);
  EXPECT_TRUE(result.scan.empty());
  EXPECT_EQ(result.rays.size(), static_cast<std::size_t>(FloorlineConfig{}.num_rays));
  // Only the wall (boundary above the horizon) also gives nothing.
  const auto high = extract_floorline(test::render_row_image(cam.width, cam.height, 100), cam);
  EXPECT_GT(high.rays_hit, 0);
  EXPECT_TRUE(high.scan.empty());
  EXPECT_EQ(high.beyond_horizon, high.rays_hit);
}

TEST(Floorline, KeepsEveryIntermediateImage) {
  formats::CameraConfig cam;
  const auto result = extract_floorline(test::render_wall_image(cam, 2.0), cam);
  for (const cv::Mat* m : {&result.images.hue, &result.images.saturation, &result.images.value,
                           &result.images.subtracted, &result.images.edges, &result.images.opened,
                           &result.images.dilated}) {
    EXPECT_EQ(m->size(), cv::Size(cam.width, cam.height));
    EXPECT_EQ(m->type(), CV_8U);
  }
  EXPECT_GE(count(result.images.dilated), count(result.images.opened));
  EXPECT_GE(count(result.images.edges), count(result.images.opened));
  EXPECT_EQ(result.ray_origin, cv::Point(160, 239));
}

TEST(Floorline, ImageSizeOtherThanCameraKeepsFieldOfView) {
  formats::CameraConfig cam;  // 320 x 240
  const auto small = extract_floorline(test::render_wall_image(cam, 2.0), cam);
  const auto big = extract_floorline(test::render_wall_image(cam.resized(640, 480), 2.0), cam);
  ASSERT_FALSE(small.scan.empty());
  ASSERT_FALSE(big.scan.empty());
  const auto& a = small.scan[small.scan.size() / 2];
  const auto& b = big.scan[big.scan.size() / 2];
  EXPECT_NEAR(a.range_m, b.range_m, 0.05);
}

TEST(Floorline, NoisyFloorStillFindsTheWall) {
  formats::CameraConfig cam;
  cv::Mat image = test::render_wall_image(cam, 2.0);
  test::add_noise(image, 3.0, 42);
  const auto result = extract_floorline(image, cam);
  int on_wall = 0;
  for (const auto& r : result.scan) on_wall += std::abs(r.range_m * std::cos(r.bearing_rad) - 2.0) < 0.1;
  EXPECT_GT(on_wall, static_cast<int>(0.6 * result.scan.size()));
  EXPECT_GT(on_wall, 20);
}

TEST(Floorline, TiledFloorDegradesGracefully) {
  formats::CameraConfig cam;
  const cv::Mat clean = test::render_wall_image(cam, 2.5);
  cv::Mat tiled = clean.clone();
  std::mt19937_64 rng(3);
  std::uniform_int_distribution<int> channel(0, 255);
  for (int r = 0; r < cam.height; ++r) {  // 16 px tiles of random color over the floor
    for (int c = 0; c < cam.width; ++c) {
      if (tiled.at<cv::Vec3b>(r, c) != test::kFloorBgr || ((r / 16 + c / 16) % 3) != 0) continue;
      std::mt19937_64 tile_rng(static_cast<std::uint64_t>((r / 16) * 1000 + c / 16));
      tiled.at<cv::Vec3b>(r, c) = cv::Vec3b(channel(tile_rng), channel(tile_rng), channel(tile_rng));
    }
  }
  test::add_noise(tiled, 6.0, 5);
  const auto good = extract_floorline(clean, cam);
  const auto bad = extract_floorline(tiled, cam);
  auto on_wall = [](const FloorlineResult& res) {
    int n = 0;
    for (const auto& r : res.scan) n += std::abs(r.range_m * std::cos(r.bearing_rad) - 2.5) < 0.15;
    return n;
  };
  EXPECT_LT(on_wall(bad), on_wall(good));  // fewer correct readings...
  for (const auto& r : bad.scan) {         // ...but every reading is a finite floor point
    EXPECT_TRUE(std::isfinite(r.range_m) && std::isfinite(r.sigma_range_m) && std::isfinite(r.bearing_rad));
    EXPECT_GT(r.range_m, 0.0);
    EXPECT_LE(r.range_m, FloorlineConfig{}.max_range_m);
  }
}

TEST(Floorline, RejectsImagesThatAreNotColor) {
  formats::CameraConfig cam;
  EXPECT_THROW(extract_floorline(cv::Mat(), cam), std::invalid_argument);
  EXPECT_THROW(extract_floorline(cv::Mat(240, 320, CV_8U, cv::Scalar(0)), cam), std::invalid_argument);
  const auto tiny = extract_floorline(cv::Mat(1, 1, CV_8UC3, cv::Scalar(1, 2, 3)), cam);
  EXPECT_TRUE(tiny.scan.empty());
}

}  // namespace
}  // namespace texgrid::localize
