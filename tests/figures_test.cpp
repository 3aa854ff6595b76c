// The report's figures: chart axes and series, the pose-by-pose X-Y disagreement, Fig. 3's
// statistics over every pair of runs, and the `texgrid plot` / `texgrid disagreement` commands.
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "formats/trajectory.hpp"
#include "localize/eval/charts.hpp"
#include "localize/eval/disagreement.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using namespace texgrid;
using namespace texgrid::localize;

namespace {

formats::Trajectory line_path(double y, int n, double t0 = 0.0) {
  formats::Trajectory t;
  for (int i = 0; i < n; ++i) t.push_back({t0 + i, formats::to_pose3(formats::Pose2{0.1 * (t0 + i), y, 0.0})});
  return t;
}

int run(const std::string& args) { return std::system((std::string(TEXGRID_BINARY) + " " + args + " 2>/dev/null").c_str()); }

void write_run(const fs::path& dir, const std::string& sensor, int particles, int seed, double y) {
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << "{\"sensor\": \"" << sensor << "\", \"seed\": " << seed
                                      << ", \"particles_requested\": " << particles << "}\n";
  ASSERT_TRUE(formats::write_tum(dir / "trajectory_best.tum", line_path(y, 5)).ok());
}

}  // namespace

TEST(Charts, NiceTicksAreRoundAndCoverTheRange) {
  const auto t = nice_ticks(0.0, 0.93);
  ASSERT_GE(t.size(), 4u);
  EXPECT_DOUBLE_EQ(t.front(), 0.0);
  EXPECT_NEAR(t[1] - t[0], 0.2, 1e-12);
  EXPECT_GE(t.back(), 0.8);
  const auto u = nice_ticks(12, 100, 8);
  EXPECT_NEAR(u[1] - u[0], 20.0, 1e-12);
  EXPECT_EQ(nice_ticks(3, 3).size(), 1u);
}

TEST(Charts, DrawsEachSeriesInItsColour) {
  ChartSeries red{"max", {12, 25, 50, 100}, {0.9, 0.6, 0.4, 0.35}, {}, {0, 0, 255}, true};
  ChartSeries blue{"mean", {12, 25, 50, 100}, {0.3, 0.2, 0.15, 0.12}, {0.1, 0.05, 0.04, 0.03}, {255, 0, 0}, true};
  const cv::Mat chart = plot_chart({red, blue}, {"Fig. 3", "particles", "[m]"});
  ASSERT_EQ(chart.type(), CV_8UC3);
  int reds = 0, blues = 0;
  for (int y = 0; y < chart.rows; ++y)
    for (int x = 0; x < chart.cols; ++x) {
      const auto p = chart.at<cv::Vec3b>(y, x);
      reds += p[2] > 200 && p[0] < 60 && p[1] < 60;
      blues += p[0] > 200 && p[1] < 60 && p[2] < 60;
    }
  EXPECT_GT(reds, 300);
  EXPECT_GT(blues, 300);
  // An empty chart still has axes (dark pixels) and no series colour.
  const cv::Mat empty = plot_chart({}, {"nothing", "x", "y"});
  EXPECT_LT(cv::countNonZero(empty.reshape(1) < 100), empty.total() * 3 / 2);
  EXPECT_GT(cv::countNonZero(empty.reshape(1) < 100), 100);
}

TEST(Disagreement, PoseByPoseOnlyWhereTimestampsMatch) {
  const auto a = line_path(0.0, 5), b = line_path(0.3, 3, 2.0);  // b covers t = 2..4
  const auto d = xy_disagreement(a, b, {0.05});
  ASSERT_EQ(d.size(), 3u);
  for (const auto& p : d) EXPECT_NEAR(p.xy, 0.3, 1e-9);
  EXPECT_DOUBLE_EQ(d.front().t, 2.0);
}

TEST(Disagreement, Fig3StatisticsOverEveryPairOfRuns) {
  // camera runs at y = 0 and 0.2, laser runs at y = 0.1 and 0.5, 5 poses each, at 12 particles;
  // at 50 particles only the camera ran.
  std::vector<SweepRun> runs = {{"camera", 12, 1, line_path(0.0, 5)}, {"camera", 12, 2, line_path(0.2, 5)},
                                {"laser", 12, 1, line_path(0.1, 5)},  {"laser", 12, 2, line_path(0.5, 5)},
                                {"camera", 50, 1, line_path(0.0, 5)}};
  const auto s = sweep_disagreement(runs, "camera", "laser");
  ASSERT_TRUE(s.ok()) << s.error().message;
  ASSERT_EQ(s->size(), 1u);
  const auto& r = s->front();
  EXPECT_EQ(r.particles, 12);
  EXPECT_EQ(r.pairs, 4u);
  EXPECT_EQ(r.poses, 20u);
  // pair distances 0.1, 0.5, 0.1, 0.3 -> mean 0.25, max 0.5, sd sqrt(mean of squares - 0.25^2)
  EXPECT_NEAR(r.mean_xy, 0.25, 1e-9);
  EXPECT_NEAR(r.max_xy, 0.5, 1e-9);
  EXPECT_NEAR(r.stddev_xy, std::sqrt((0.01 + 0.25 + 0.01 + 0.09) / 4 - 0.0625), 1e-9);
  EXPECT_FALSE(sweep_disagreement(runs, "floorline", "laser").ok());
}

TEST(FiguresCli, DisagreementReadsLocalizeFoldersAndDrawsFig3) {
  const TempDir dir("figures_cli");
  write_run(dir / "camera_p12_s1", "camera", 12, 1, 0.0);
  write_run(dir / "camera_p12_s2", "camera", 12, 2, 0.2);
  write_run(dir / "laser_p12_s1", "laser", 12, 1, 0.1);
  const std::string runs = (dir / "camera_p12_s1").string() + " " + (dir / "camera_p12_s2").string() + " " +
                           (dir / "laser_p12_s1").string();
  ASSERT_EQ(run("disagreement " + runs + " -o " + (dir / "fig3.png").string() + " --json > " + (dir / "out.json").string()), 0);
  std::ifstream in(dir / "out.json");
  const auto json = nlohmann::json::parse(in);
  const auto& row = json.at("sensors").at("camera").at(0);
  EXPECT_EQ(row.at("particles").get<int>(), 12);
  EXPECT_EQ(row.at("pairs").get<int>(), 2);
  EXPECT_NEAR(row.at("max_xy_m").get<double>(), 0.1, 1e-9);
  EXPECT_FALSE(cv::imread((dir / "fig3.png").string()).empty());
  // a folder that is not a localize output, and a sweep with no reference runs
  EXPECT_EQ(WEXITSTATUS(run("disagreement " + dir.string() + " -o " + (dir / "x.png").string())), 2);
  EXPECT_EQ(WEXITSTATUS(run("disagreement " + (dir / "camera_p12_s1").string())), 3);
}

TEST(FiguresCli, PlotDrawsEveryPathAndRejectsBadArguments) {
  const TempDir dir("figures_plot");
  ASSERT_TRUE(formats::write_tum(dir / "truth.tum", line_path(0.0, 5)).ok());
  ASSERT_TRUE(formats::write_tum(dir / "laser.tum", line_path(0.1, 5)).ok());
  ASSERT_TRUE(formats::write_tum(dir / "camera.tum", line_path(0.3, 5)).ok());
  const std::string paths = " --path laser=" + (dir / "laser.tum").string() + " --path camera=" + (dir / "camera.tum").string();
  ASSERT_EQ(run("plot --truth " + (dir / "truth.tum").string() + paths + " --errors " + (dir / "e.png").string()), 0);
  EXPECT_FALSE(cv::imread((dir / "e.png").string()).empty());
  ASSERT_EQ(run("plot --reference laser" + paths + " --errors " + (dir / "d.png").string()), 0);
  EXPECT_EQ(WEXITSTATUS(run("plot --path nofile" + std::string(" --errors ") + (dir / "x.png").string())), 1);
  EXPECT_EQ(WEXITSTATUS(run("plot --reference sonar" + paths + " --errors " + (dir / "x.png").string())), 1);
  EXPECT_EQ(WEXITSTATUS(run("plot" + paths + " -o " + (dir / "x.png").string())), 1) << "-o needs --map";
  EXPECT_EQ(WEXITSTATUS(run("plot --path a=" + (dir / "missing.tum").string() + " --errors " + (dir / "x.png").string())), 2);
  EXPECT_FALSE(fs::exists(dir / "x.png"));
}
