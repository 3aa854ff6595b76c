// `texgrid floorline` end to end: a synthetic image and a robot log whose laser sees the same wall.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <sys/wait.h>

#include "testing/floorline_test_images.hpp"
#include "formats/robot_log.hpp"
#include "testing/temp_dir.hpp"

namespace texgrid {
namespace {

namespace fs = std::filesystem;

int run(const std::string& args) {
  const std::string cmd = std::string(TEXGRID_BINARY) + " -q floorline " + args + " > /dev/null 2>&1";
  const int rc = std::system(cmd.c_str());
  return WIFEXITED(rc) ? WEXITSTATUS(rc) : -1;
}

class FloorlineCli : public ::testing::Test {
 protected:
  void SetUp() override {
    camera_.pitch_deg = 10.0;
    camera_.height_m = 0.3;
    camera_.x_m = 0.1;
    ASSERT_TRUE(cv::imwrite((dir_ / "view.png").string(), test::render_wall_image(camera_, kWallX)));
    // A laser 0.2 m ahead of the base that sees the wall x = kWallX (robot frame) over +-80 deg.
    formats::RobotLog log;
    formats::LaserScan scan;
    scan.start_angle = -M_PI / 2;
    scan.angular_resolution = M_PI / 180.0;
    scan.max_range = 20.0;
    scan.robot_pose = {1.0, 2.0, 0.3};
    scan.laser_pose = formats::compose(scan.robot_pose, {0.2, 0.0, 0.0});
    for (int i = 0; i <= 180; ++i) {
      const double b = scan.bearing(static_cast<std::size_t>(i));
      scan.ranges.push_back(std::abs(b) < 1.4 ? static_cast<float>((kWallX - 0.2) / std::cos(b)) : 20.0f);
    }
    log.scans.push_back(scan);
    log.camera = camera_;
    ASSERT_TRUE(formats::write_robot_log(dir_ / "log", log).ok());
  }

  static constexpr double kWallX = 2.2;
  testing::TempDir dir_{"floorline_cli"};
  formats::CameraConfig camera_;
};

TEST_F(FloorlineCli, WritesEveryStageAndAgreesWithTheLaser) {
  const fs::path out = dir_ / "out";
  ASSERT_EQ(run((dir_ / "view.png").string() + " --laser-log " + (dir_ / "log").string() + " --index 0 -o " +
                out.string()),
            0);
  for (const char* name : {"hue", "saturation", "value", "subtracted", "edges", "opened", "dilated", "rays", "scan"}) {
    const cv::Mat png = cv::imread((out / (std::string(name) + ".png")).string(), cv::IMREAD_UNCHANGED);
    EXPECT_FALSE(png.empty()) << name;
  }
  std::ifstream in(out / "scan.json");
  const auto j = nlohmann::json::parse(in);
  EXPECT_GT(j["readings"].size(), 20u);
  EXPECT_GT(j["laser"]["compared_within_3m"].get<int>(), 20);
  EXPECT_LT(j["laser"]["median_abs_relative_error"].get<double>(), 0.05);  // the target
  for (const auto& r : j["readings"]) EXPECT_GT(r["sigma_range_m"].get<double>(), 0.0);
}

TEST_F(FloorlineCli, BadInputsGiveExitCodes) {
  const std::string out = " -o " + (dir_ / "out").string();
  EXPECT_EQ(run((dir_ / "missing.png").string() + out), 1);  // no such file: usage
  std::ofstream(dir_ / "junk.png") << "not an image";
  EXPECT_EQ(run((dir_ / "junk.png").string() + out), 2);
  std::ofstream(dir_ / "bad.yaml") << "width: [oops\n";
  EXPECT_EQ(run((dir_ / "view.png").string() + " --camera " + (dir_ / "bad.yaml").string() + out), 2);
  EXPECT_EQ(run((dir_ / "view.png").string() + " --laser-log " + (dir_ / "log").string() + " --index 3" + out), 1);
  EXPECT_EQ(run((dir_ / "view.png").string() + " --laser-log " + (dir_ / "log").string() + out), 1);
  EXPECT_FALSE(fs::exists(dir_ / "out" / "scan.json"));
}

}  // namespace
}  // namespace texgrid
