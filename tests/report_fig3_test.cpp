// report.html's Fig. 3 section: from a small sweep fixture (two particle counts x two seeds of a
// camera and a laser run along a straight line, offsets chosen so every figure is known), the table
// holds the best lineage and the weighted mean against the laser and the truth, the chart is a
// file beside the page, and an unreadable run folder is named instead of failing the page.
#include <gtest/gtest.h>

#include <fstream>
#include <opencv2/imgcodecs.hpp>

#include "cli/runner/report.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using namespace texgrid::pipeline;

namespace {

/// 20 poses along x at 0.1 m, 1 s apart, shifted by dy in y (one pose moved by `jump` in y).
void write_line(const fs::path& file, double dy, double jump = 0.0) {
  std::ofstream out(file);
  out << "# t x y z qx qy qz qw\n";
  for (int i = 0; i < 20; ++i) out << i << " " << 0.1 * i << " " << dy + (i == 10 ? jump : 0.0) << " 0 0 0 0 1\n";
}

void write_run(const fs::path& sweep, const std::string& sensor, int n, int seed, double best_dy, double mean_dy,
               double jump = 0.0) {
  const fs::path dir = sweep / (sensor + "_p" + std::to_string(n) + "_s" + std::to_string(seed));
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << "{\"sensor\": \"" << sensor << "\", \"seed\": " << seed
                                      << ", \"particles_requested\": " << n << ", \"updates\": 19, \"mean_update_ms\": 100}";
  write_line(dir / "trajectory_best.tum", best_dy, jump);
  write_line(dir / "trajectory_mean.tum", mean_dy);
  write_line(dir / "reference.tum", 0.0);
}

PipelineRun sweep_run(const fs::path& dir, const std::string& storey = "") {
  const fs::path runs = storey.empty() ? dir / "sweep" : dir / "sweep" / storey;
  for (const int n : {12, 50})
    for (const int seed : {1, 2}) {
      // 12 particles: 0.1 m off, seed 2 strays 0.85 m at one pose; 50: 0.05 m off. Laser 0.05 m the other side.
      write_run(runs, "camera", n, seed, n == 12 ? 0.1 : 0.05, 0.02, n == 12 && seed == 2 ? 0.75 : 0.0);
      write_run(runs, "laser", n, seed, -0.05, 0.0);
    }
  PipelineRun run{"lab", dir, {}};
  run.stages.push_back({"sweep", "sweep", false, 9.0, {{"reference", "laser"}}, dir / "sweep",
                        {{0, 1.0, TaskUsage{2.5, 10.0}}, {1, 1.0, TaskUsage{1.5, 10.0}}}});
  return run;
}

}  // namespace

TEST(ReportFig3, BestLineageAndWeightedMeanAgainstTheReferenceAndTheTruth) {
  const TempDir dir("fig3");
  const ReportPage page = render_report({sweep_run(dir)}, {}, dir);
  const std::string& html = page.html;
  EXPECT_NE(html.find("camera: best lineage and weighted mean, against laser and the truth (2 seeds per count)"),
            std::string::npos);
  // 50 particles: best 0.05 + 0.05 m from the laser's best, the weighted means 0.02 apart; 0.05 / 0.02 m from the truth.
  EXPECT_NE(html.find("<tr><td>50</td><td>2</td><td>2</td><td>0.100</td><td>0.100</td><td>0.020</td><td>0.020</td>"
                      "<td>0.050</td><td>0.050</td><td>0.020</td><td>0.020</td><td>2/2</td><td>1.9</td></tr>"),
            std::string::npos)
      << html;
  // 12 particles: one pose of seed 2 at 0.85 m from the truth (0.9 from the laser): max, and 1 of 2 tracked.
  EXPECT_NE(html.find("<tr><td>12</td><td>2</td><td>2</td><td>0.169</td><td>0.900</td><td>0.020</td><td>0.020</td>"
                      "<td>0.119</td><td>0.850</td><td>0.020</td><td>0.020</td><td>1/2</td>"),
            std::string::npos)
      << html;
  EXPECT_EQ(html.find("<h4>laser:"), std::string::npos) << "the reference gets no table of its own";
  EXPECT_NE(html.find("4 CPU s in all"), std::string::npos);
  // The chart: a PNG beside the page, linked relative to it.
  ASSERT_EQ(page.files.size(), 1u);
  EXPECT_EQ(page.files[0].first, fs::path("report_files/run0_fig3_camera.png"));
  EXPECT_NE(html.find("src=\"report_files/run0_fig3_camera.png\""), std::string::npos);
  const std::string& bytes = page.files[0].second;
  const cv::Mat chart = cv::imdecode(std::vector<uchar>(bytes.begin(), bytes.end()), cv::IMREAD_COLOR);
  ASSERT_FALSE(chart.empty());
  EXPECT_EQ(chart.cols, 800);
  EXPECT_LT(cv::mean(chart)[0], 254.0) << "something drawn on the white chart";
  ASSERT_TRUE(write_report(dir / "report.html", {sweep_run(dir)}, {}).ok());
  EXPECT_FALSE(cv::imread((dir / "report_files" / "run0_fig3_camera.png").string()).empty());
}

TEST(ReportFig3, NamesAnUnreadableRunAndKeepsTheOthers) {
  const TempDir dir("fig3_bad");
  PipelineRun run = sweep_run(dir);
  fs::create_directories(dir / "sweep" / "camera_p25_s1");
  std::ofstream(dir / "sweep" / "camera_p25_s1" / "summary.json") << "{\"sensor\": \"camera\", \"seed\": ";
  fs::remove(dir / "sweep" / "laser_p50_s2" / "trajectory_mean.tum");
  const std::string html = render_report({run}, {}, dir).html;
  EXPECT_NE(html.find("left out of Fig. 3"), std::string::npos);
  EXPECT_NE(html.find("camera_p25_s1/summary.json"), std::string::npos) << "the file named";
  EXPECT_NE(html.find("laser_p50_s2/trajectory_mean.tum"), std::string::npos);
  EXPECT_NE(html.find("<tr><td>50</td><td>2</td><td>1</td>"), std::string::npos) << "one laser run left at 50";
  EXPECT_NE(html.find("<tr><td>12</td><td>2</td><td>2</td>"), std::string::npos);
}

TEST(ReportFig3, ABuildingsStoreysEachGetTheirOwn) {
  const TempDir dir("fig3_storeys");
  sweep_run(dir, "storey_0");
  const ReportPage page = render_report({sweep_run(dir, "storey_1")}, {}, dir);
  EXPECT_NE(page.html.find("storey_0, camera: best lineage and weighted mean"), std::string::npos);
  EXPECT_NE(page.html.find("storey_1, camera: best lineage and weighted mean"), std::string::npos);
  ASSERT_EQ(page.files.size(), 2u);
  EXPECT_EQ(page.files[1].first, fs::path("report_files/run0_fig3_storey_1_camera.png"));
}

TEST(ReportFig3, NoRunsNoSection) {
  const TempDir dir("fig3_none");
  fs::create_directories(dir / "sweep");
  PipelineRun run{"lab", dir.path(), {}};
  run.stages.push_back({"sweep", "sweep", false, 1.0, {{"reference", "laser"}}, dir / "sweep"});
  const ReportPage page = render_report({run}, {}, dir);
  EXPECT_EQ(page.html.find("best lineage and weighted mean"), std::string::npos);
  EXPECT_TRUE(page.files.empty());
}
