// report.html: self-contained (images and three.js inlined), and it really renders: headless
// Chromium loads it, every image decodes and the 3D view reports success.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "cli/runner/report.hpp"
#include "testing/temp_dir.hpp"

namespace fs = std::filesystem;
using texgrid::testing::TempDir;
using namespace texgrid::pipeline;

namespace {

TempDir fake_run() {
  TempDir dir("report");
  for (const char* sub : {"floor-openvdb", "localize-laser/plots", "mesh-openvdb", "sweep"}) fs::create_directories(dir / sub);
  cv::Mat img(60, 80, CV_8UC3, cv::Scalar(40, 160, 220));
  cv::circle(img, {40, 30}, 12, cv::Scalar(0, 0, 255), -1);
  cv::imwrite((dir / "floor-openvdb" / "floor_color.png").string(), img);
  cv::imwrite((dir / "localize-laser" / "plots" / "trajectories.png").string(), img);
  cv::imwrite((dir / "localize-laser" / "plots" / "compare_000.png").string(), img);
  cv::imwrite((dir / "sweep" / "disagreement.png").string(), img);
  fs::copy_file(fs::path(TEXGRID_TEST_DATA_DIR) / "report" / "triangle.glb", dir / "mesh-openvdb" / "map_blocks.glb");
  return dir;
}

PipelineRun run_of(const fs::path& dir) {
  PipelineRun run{"lab", dir, {}};
  run.stages.push_back({"floor-openvdb", "floor", false, 1.5, {{"resolution", 0.05}}, dir / "floor-openvdb"});
  run.stages.push_back({"mesh-openvdb", "mesh", true, 0.5, {{"map_blocks.glb", 624}}, dir / "mesh-openvdb"});
  run.stages.push_back({"localize-laser", "localize", false, 3.0, {{"mean_error_m", 0.05}}, dir / "localize-laser"});
  const nlohmann::json sweep = {{"reference", "laser"},
                                {"sensors", {{"camera", {{{"particles", 12}, {"pairs", 36}, {"mean_xy_m", 0.31},
                                                          {"stddev_xy_m", 0.1}, {"max_xy_m", 0.74}}}}}}};
  run.stages.push_back({"sweep", "sweep", false, 9.0, sweep, dir / "sweep"});
  return run;
}

std::string run_capture(const std::string& command) {
  std::string out;
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return out;
  std::array<char, 4096> buf{};
  while (std::size_t n = std::fread(buf.data(), 1, buf.size(), pipe)) out.append(buf.data(), n);
  ::pclose(pipe);
  return out;
}

}  // namespace

TEST(Report, IsSelfContained) {
  const TempDir dir = fake_run();
  const auto assets = load_report_assets(TEXGRID_VENDOR_DIR);
  const std::string html = render_report({run_of(dir)}, assets);
  EXPECT_NE(html.find("<h2>lab</h2>"), std::string::npos);
  EXPECT_NE(html.find("data:image/png;base64,"), std::string::npos);
  EXPECT_NE(html.find("Camera image / render / difference"), std::string::npos);
  EXPECT_NE(html.find("localize-laser"), std::string::npos);
  EXPECT_NE(html.find("(seed paper, Fig. 3)"), std::string::npos);
  EXPECT_NE(html.find("<td>camera</td><td>12</td><td>36</td><td>0.310</td>"), std::string::npos);
  // nothing is fetched: no external script or image sources
  EXPECT_EQ(html.find("src=\"http"), std::string::npos);
  EXPECT_EQ(html.find("<script src="), std::string::npos);
  if (!assets.three_js.empty()) {
    EXPECT_NE(html.find("id=viewer"), std::string::npos);
  }
}

TEST(Report, RendersInHeadlessChromium) {
  if (!fs::exists("/usr/bin/chromium")) GTEST_SKIP() << "chromium not installed (scripts/install_deps.sh installs it)";
  const auto assets = load_report_assets(TEXGRID_VENDOR_DIR);
  if (assets.three_js.empty()) GTEST_SKIP() << "three.js not vendored into this build";
  const TempDir dir = fake_run();
  ASSERT_TRUE(write_report(dir / "report.html", {run_of(dir)}, assets).ok());
  const std::string profile = (dir / "chromium-profile").string();
  const std::string dom = run_capture(
      "timeout 60 /usr/bin/chromium --headless --no-sandbox --disable-gpu --use-angle=swiftshader "
      "--enable-unsafe-swiftshader --disable-quic --no-first-run --disable-background-networking "
      "--disable-component-update --disable-sync --user-data-dir=" + profile +
      " --virtual-time-budget=10000 --dump-dom file://" + (dir / "report.html").string() + " 2>/dev/null");
  ASSERT_FALSE(dom.empty()) << "chromium printed no DOM";
  EXPECT_NE(dom.find("data-images=\"4/4\""), std::string::npos) << "not every image decoded";
  EXPECT_NE(dom.find("data-viewer=\"ok\""), std::string::npos) << "the 3D view did not load the mesh";
}
