// The floor pictures for people: heights colour-mapped from the floor up and the probability map
// in grey, each with its legend strip.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <opencv2/imgproc.hpp>

#include "pipeline/floor/floor_views.hpp"

namespace texgrid::pipeline {
namespace {

constexpr float kNone = std::numeric_limits<float>::quiet_NaN();

formats::Grid2D three_cells() {
  formats::Grid2D g;
  g.width = 3, g.height = 1, g.resolution = 0.05;
  g.cells = {formats::Cell::kFree, formats::Cell::kOccupied, formats::Cell::kUnknown};
  return g;
}

cv::Vec3b viridis(int value) {
  cv::Mat one(1, 1, CV_8UC1, cv::Scalar(value)), bgr;
  cv::applyColorMap(one, bgr, cv::COLORMAP_VIRIDIS);
  return bgr.at<cv::Vec3b>(0, 0);
}

TEST(FloorViews, HeightsRunFromTheFloorToTheHighestTopWithALegend) {
  const formats::Grid2D frame = three_cells();
  TopView top;
  top.top_z = {0.05f, 2.05f, kNone};
  const cv::Mat view = render_height_view(frame, top, 0.05);
  const int scale = view.cols - 110 == 3 * 8 ? 8 : 0;
  ASSERT_EQ(scale, 8) << "cells drawn 8 px wide beside a 110 px legend";
  EXPECT_EQ(view.at<cv::Vec3b>(4, 4), viridis(0)) << "the floor at the bottom of the scale";
  EXPECT_EQ(view.at<cv::Vec3b>(4, 12), viridis(255)) << "the highest top at its top";
  EXPECT_EQ(view.at<cv::Vec3b>(4, 20), cv::Vec3b(150, 150, 150)) << "no voxel: grey";
  int legend_colors = 0;
  for (int y = 0; y < view.rows; ++y) legend_colors += view.at<cv::Vec3b>(y, 24 + 10 + 9) != cv::Vec3b(255, 255, 255);
  EXPECT_GT(legend_colors, 150) << "a colour bar in the legend strip";
}

TEST(FloorViews, ProbabilityIsGreyOccupiedDarkUnknownBlue) {
  formats::Grid2D grid = three_cells();
  grid.occupancy_probability = {0.25f, 0.75f, 0.5f};
  const cv::Mat view = render_probability_view(grid);
  EXPECT_EQ(view.at<cv::Vec3b>(4, 4), cv::Vec3b(191, 191, 191));
  EXPECT_EQ(view.at<cv::Vec3b>(4, 12), cv::Vec3b(64, 64, 64));
  EXPECT_EQ(view.at<cv::Vec3b>(4, 20), cv::Vec3b(235, 206, 170)) << "never observed: light blue, whatever its prior";
  grid.occupancy_probability.clear();  // trinary only: black and white
  const cv::Mat trinary = render_probability_view(grid);
  EXPECT_EQ(trinary.at<cv::Vec3b>(4, 4), cv::Vec3b(255, 255, 255));
  EXPECT_EQ(trinary.at<cv::Vec3b>(4, 12), cv::Vec3b(0, 0, 0));
}

}  // namespace
}  // namespace texgrid::pipeline
