// `texgrid render` end to end: a map built from a synthetic colored scan of a box room, rendered
// from a pose, with --compare (three panels), and its usage / input errors (exit codes 1 and 2).
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <opencv2/imgcodecs.hpp>

#include "pipeline/grid/map_dir.hpp"
#include "pipeline/grid/textured_grid.hpp"
#include "temp_dir.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;

/// Exit code of `texgrid ARGS` (quiet).
int texgrid(const std::string& args) {
  const int status = std::system((std::string(TEXGRID_BINARY) + " -q " + args + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

/// A 3 x 3 x 1.5 m room scanned from its centre at 0.5 m, walls colored by position.
fs::path build_room_map(const fs::path& dir) {
  formats::ColorCloud cloud;
  const Eigen::Vector3f origin(1.5f, 1.5f, 0.5f);
  for (float a = 0.01f; a < 3.0f; a += 0.02f) {
    for (float b = 0.01f; b < 1.5f; b += 0.02f) {
      for (const Eigen::Vector3f& p : {Eigen::Vector3f(0.0f, a, b), Eigen::Vector3f(3.0f, a, b), Eigen::Vector3f(a, 0.0f, b),
                                      Eigen::Vector3f(a, 3.0f, b)}) {
        cloud.points.push_back(p - origin);
        cloud.colors.push_back({std::uint8_t(60 + 60 * p.x()), std::uint8_t(60 + 60 * p.y()), std::uint8_t(80 + 100 * p.z())});
      }
    }
    for (float b = 0.01f; b < 3.0f; b += 0.02f) {
      cloud.points.push_back(Eigen::Vector3f(a, b, 0.0f) - origin);
      cloud.colors.push_back({90, 70, 50});
    }
  }
  pipeline::GridConfig config;
  auto grid = pipeline::make_textured_grid(pipeline::Backend::kOpenVdb, config);
  formats::Pose3 T = formats::Pose3::Identity();
  T.translation() = origin.cast<double>();
  grid->insert_scan(cloud, T);
  const fs::path mapdir = dir / "map";
  EXPECT_TRUE(pipeline::write_map(mapdir, *grid, grid->freeze(), {}).ok());
  return mapdir;
}

TEST(RenderCli, RendersAViewAndAComparison) {
  const testing::TempDir dir("render_cli_test");
  const fs::path map = build_room_map(dir);
  const std::string view = (dir / "view.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --size 160x120 -o " + view), 0);
  const cv::Mat image = cv::imread(view, cv::IMREAD_COLOR);
  ASSERT_EQ(image.cols, 160);
  ASSERT_EQ(image.rows, 120);
  // Looking at a scanned wall from the scan position: the centre is textured (not yellow or green).
  const cv::Vec3b centre = image.at<cv::Vec3b>(60, 80);
  EXPECT_NE(centre, cv::Vec3b(0, 255, 255));
  EXPECT_NE(centre, cv::Vec3b(0, 200, 0));
  const std::string compare = (dir / "compare.png").string();
  ASSERT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5,0.3 --size 160x120 --compare " + view + " -o " + compare), 0);
  EXPECT_EQ(cv::imread(compare, cv::IMREAD_COLOR).cols, 3 * 160);
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1.5,1.5 -o " + view), 1);
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1,1,0 --size 0x5 -o " + view), 1);
  EXPECT_EQ(texgrid("render " + (dir / "missing").string() + " --pose 1,1,0 -o " + view), 2);
  EXPECT_EQ(texgrid("render " + map.string() + " --pose 1,1,0 --compare " + (dir / "none.png").string() + " -o " + view), 2);
}

}  // namespace
}  // namespace texgrid
