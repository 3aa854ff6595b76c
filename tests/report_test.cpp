// report.html: a small page linking the stage folders' images and report_files/ beside it (nothing
// from the network), and it really renders: headless Chromium loads it, every image decodes and the
// 3D view reports success.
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
  std::ofstream(dir / "localize-laser" / "trajectory_best.tum") << "# t x y z qx qy qz qw\n0 1 2 0 0 0 0 1\n1 1.5 2.25 0 0 0 0 1\n";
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

TEST(Report, LinksItsImagesAndKeepsMeshesBesideThePage) {
  const TempDir dir = fake_run();
  const auto assets = load_report_assets(TEXGRID_VENDOR_DIR);
  const ReportPage page = render_report({run_of(dir)}, assets, dir);
  const std::string& html = page.html;
  EXPECT_NE(html.find("<h2>lab</h2>"), std::string::npos);
  EXPECT_NE(html.find("<img loading=lazy alt=\"floor-openvdb: top view"), std::string::npos) << "captioned, lazily loaded";
  EXPECT_NE(html.find("src=\"floor-openvdb/floor_color.png\""), std::string::npos) << "linked relative to the page";
  EXPECT_EQ(html.find("base64,"), std::string::npos) << "no image inlined";
  EXPECT_NE(html.find("Camera image / render / difference"), std::string::npos);
  EXPECT_NE(html.find("localize-laser: trajectories: the estimate"), std::string::npos) << "says what it shows";
  EXPECT_NE(html.find("(seed paper, Fig. 3)"), std::string::npos);
  EXPECT_NE(html.find("<td>camera</td><td>12</td><td>36</td><td>0.310</td>"), std::string::npos);
  EXPECT_EQ(html.find("http"), std::string::npos) << "nothing from the network";
  EXPECT_LT(html.size(), 20000u);
  if (assets.three_js.empty()) return;
  EXPECT_NE(html.find("class=viewer id=viewer0 data-mesh=\"report_files/mesh_0.js\""), std::string::npos);
  ASSERT_FALSE(page.files.empty());
  EXPECT_EQ(page.files.front().first, fs::path("report_files/mesh_0.js"));
  const std::string& mesh = page.files.front().second;
  EXPECT_EQ(mesh.rfind("texgridMesh(\"viewer0\",\"", 0), 0u);
  EXPECT_NE(mesh.find("{\"name\":\"localize-laser\",\"points\":[[1.0,2.0,0.2],[1.5,2.25,0.2]]}"), std::string::npos)
      << "the localized trajectory, 0.2 m above its height";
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
      "--disable-component-update --disable-sync --window-size=1400,12000 --user-data-dir=" + profile +
      " --virtual-time-budget=10000 --dump-dom file://" + (dir / "report.html").string() + " 2>/dev/null");
  ASSERT_FALSE(dom.empty()) << "chromium printed no DOM";
  EXPECT_NE(dom.find("data-images=\"4/4\""), std::string::npos) << "not every image decoded";
  EXPECT_NE(dom.find("data-viewer=\"ok\""), std::string::npos) << "the 3D view did not load the mesh";
  EXPECT_NE(dom.find("data-load-ms=\""), std::string::npos) << "the page records when it had loaded";
}
