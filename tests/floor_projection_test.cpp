// Back-projection (paper eqs. 1-5) and its covariance (eq. 7) against independent computations.
#include <gtest/gtest.h>

#include <cmath>

#include "testing/floorline_test_images.hpp"
#include "localize/floorline/floor_projection.hpp"

namespace texgrid::localize {
namespace {

formats::CameraConfig camera(double pitch_deg = 0.0, double x_m = 0.0, double y_m = 0.0) {
  formats::CameraConfig cam;
  cam.pitch_deg = pitch_deg;
  cam.x_m = x_m;
  cam.y_m = y_m;
  return cam;
}

TEST(FloorProjection, HorizontalCameraMatchesPaperEquations) {
  const auto cam = camera(0.0, 0.12, -0.03);
  const double f = cam.fx(), H = cam.height_m;
  for (double r : {5.0, 20.0, 60.0}) {        // rows below the principal point
    for (double c : {-100.0, 0.0, 37.0}) {    // columns right of it
      const auto p = back_project(cam.cx() + c, cam.cy() + r, cam);
      ASSERT_TRUE(p.has_value());
      EXPECT_NEAR(p->xy.x(), H * f / r + cam.x_m, 1e-12);          // eq. (3), forward
      EXPECT_NEAR(p->xy.y(), -(H * f / r) * c / f + cam.y_m, 1e-12);  // eq. (4), left = -right
      EXPECT_NEAR(p->range_m, std::hypot(p->xy.x(), p->xy.y()), 1e-12);  // eq. (6)
      EXPECT_NEAR(p->bearing_rad, std::atan2(p->xy.y(), p->xy.x()), 1e-12);
    }
  }
}

TEST(FloorProjection, AgreesWithCameraPoseRayCasting) {
  for (double pitch : {-5.0, 0.0, 10.0, 30.0}) {
    const auto cam = camera(pitch, 0.2, 0.05);
    for (int row = 0; row < cam.height; row += 7) {
      for (int col = 0; col < cam.width; col += 11) {
        Eigen::Vector3d hit;
        const bool expected = test::floor_hit(cam, col, row, hit) && hit.x() > cam.x_m;
        const auto p = back_project(col + 0.5, row + 0.5, cam);
        ASSERT_EQ(p.has_value(), expected) << "pitch " << pitch << " px " << col << "," << row;
        if (!p) continue;
        EXPECT_NEAR(p->xy.x(), hit.x(), 1e-9 * (1.0 + hit.x()));
        EXPECT_NEAR(p->xy.y(), hit.y(), 1e-9 * (1.0 + std::abs(hit.y())));
      }
    }
  }
}

TEST(FloorProjection, HorizonAndAboveGiveNothing) {
  const auto cam = camera(0.0);
  EXPECT_FALSE(back_project(cam.cx(), cam.cy(), cam).has_value());        // the horizon itself
  EXPECT_FALSE(back_project(cam.cx(), cam.cy() - 10.0, cam).has_value());  // the sky
  const auto pitched = camera(20.0);
  const double horizon_v = pitched.cy() - pitched.fy() * std::tan(20.0 * M_PI / 180.0);
  EXPECT_FALSE(back_project(pitched.cx(), horizon_v - 0.5, pitched).has_value());
  EXPECT_TRUE(back_project(pitched.cx(), horizon_v + 0.5, pitched).has_value());
}

TEST(FloorProjection, JacobianMatchesFiniteDifferences) {
  for (double pitch : {0.0, 15.0}) {
    const auto cam = camera(pitch, 0.1, -0.04);
    for (double u : {10.5, 160.5, 300.5}) {
      for (double v : {140.5, 180.5, 235.5}) {
        const auto p = back_project(u, v, cam);
        ASSERT_TRUE(p.has_value());
        const double h = 1e-4;
        const auto pu1 = back_project(u + h, v, cam), pu0 = back_project(u - h, v, cam);
        const auto pv1 = back_project(u, v + h, cam), pv0 = back_project(u, v - h, cam);
        Eigen::Matrix2d numeric;
        numeric << (pu1->range_m - pu0->range_m) / (2 * h), (pv1->range_m - pv0->range_m) / (2 * h),
            (pu1->bearing_rad - pu0->bearing_rad) / (2 * h), (pv1->bearing_rad - pv0->bearing_rad) / (2 * h);
        EXPECT_LT((p->jacobian - numeric).norm(), 1e-6 * (1.0 + numeric.norm())) << "u " << u << " v " << v;
      }
    }
  }
}

TEST(FloorProjection, CovarianceIsJacobianSandwich) {
  const auto cam = camera(5.0);
  const auto p = back_project(200.5, 170.5, cam);
  ASSERT_TRUE(p.has_value());
  const Eigen::Matrix2d cov = range_bearing_covariance(*p, 1.0, 1.0);
  EXPECT_LT((cov - p->jacobian * p->jacobian.transpose()).norm(), 1e-15);
  EXPECT_LT((cov - cov.transpose()).norm(), 1e-15);
  EXPECT_GT(cov.determinant(), 0.0);
  // Doubling the row sigma alone: range variance grows, and Monte-Carlo agrees with eq. (7).
  std::mt19937_64 rng(7);
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Matrix2d sample = Eigen::Matrix2d::Zero();
  const int kSamples = 20000;
  for (int i = 0; i < kSamples; ++i) {
    const auto q = back_project(200.5 + 0.05 * n01(rng), 170.5 + 0.1 * n01(rng), cam);
    const Eigen::Vector2d d(q->range_m - p->range_m, q->bearing_rad - p->bearing_rad);
    sample += d * d.transpose() / kSamples;
  }
  const Eigen::Matrix2d predicted = range_bearing_covariance(*p, 0.05, 0.1);
  EXPECT_NEAR(sample(0, 0), predicted(0, 0), 0.05 * predicted(0, 0));
  EXPECT_NEAR(sample(1, 1), predicted(1, 1), 0.05 * predicted(1, 1));
  EXPECT_GT(range_bearing_covariance(*p, 1.0, 2.0)(0, 0), cov(0, 0));
}

TEST(FloorProjection, FartherPointsAreLessCertain) {
  const auto cam = camera(0.0);
  const auto near = back_project(cam.cx(), cam.cy() + 80.0, cam);
  const auto far = back_project(cam.cx(), cam.cy() + 10.0, cam);
  ASSERT_TRUE(near && far);
  EXPECT_GT(far->range_m, near->range_m);
  EXPECT_GT(range_bearing_covariance(*far, 1, 1)(0, 0), range_bearing_covariance(*near, 1, 1)(0, 0));
  // Horizontal camera: sigma_range = R^2 / (H f) for one row of uncertainty straight ahead.
  const double R = far->range_m;
  EXPECT_NEAR(std::sqrt(range_bearing_covariance(*far, 0, 1)(0, 0)), R * R / (cam.height_m * cam.fy()), 1e-9);
}

}  // namespace
}  // namespace texgrid::localize
