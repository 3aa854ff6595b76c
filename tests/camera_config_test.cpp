#include "formats/camera_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "poses_fixtures.hpp"

namespace texgrid::formats {
namespace {

using ::testing::HasSubstr;

TEST(CameraConfig, RoundTrip) {
  testing::TempDir dir;
  CameraConfig c;
  c.width = 640;
  c.height = 480;
  c.hfov_deg = 57.5;
  c.height_m = 0.31;
  c.pitch_deg = 12.25;
  c.x_m = 0.1;
  c.y_m = -0.05;
  ASSERT_TRUE(write_camera_config(dir / "camera.yaml", c));
  auto read = read_camera_config(dir / "camera.yaml");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->width, 640);
  EXPECT_EQ(read->height, 480);
  EXPECT_DOUBLE_EQ(read->hfov_deg, 57.5);
  EXPECT_DOUBLE_EQ(read->height_m, 0.31);
  EXPECT_DOUBLE_EQ(read->pitch_deg, 12.25);
  EXPECT_DOUBLE_EQ(read->x_m, 0.1);
  EXPECT_DOUBLE_EQ(read->y_m, -0.05);
  EXPECT_NEAR(read->fx(), 320.0 / std::tan(0.5 * 57.5 * M_PI / 180.0), 1e-9);
}

TEST(CameraConfig, OptionalMountingFieldsDefaultToZero) {
  testing::TempDir dir;
  testing::write_text(dir / "c.yaml", "width: 320\nheight: 240\nhfov_deg: 48\nheight_m: 0.19\n");
  auto read = read_camera_config(dir / "c.yaml");
  ASSERT_TRUE(read) << read.error().message;
  EXPECT_EQ(read->pitch_deg, 0.0);
  EXPECT_EQ(read->x_m, 0.0);
}

struct BadCase {
  const char* yaml;
  const char* expect;
};

class CameraConfigBad : public ::testing::TestWithParam<BadCase> {};

TEST_P(CameraConfigBad, IsAnErrorNamingFileAndField) {
  testing::TempDir dir;
  testing::write_text(dir / "camera.yaml", GetParam().yaml);
  auto read = read_camera_config(dir / "camera.yaml");
  ASSERT_FALSE(read);
  EXPECT_EQ(read.error().code, ErrorCode::kBadInput);
  EXPECT_THAT(read.error().message, HasSubstr("camera.yaml"));
  EXPECT_THAT(read.error().message, HasSubstr(GetParam().expect));
}

INSTANTIATE_TEST_SUITE_P(
    Inputs, CameraConfigBad,
    ::testing::Values(BadCase{"height: 240\nhfov_deg: 48\nheight_m: 0.19\n", "missing field 'width'"},
                      BadCase{"width: 0\nheight: 240\nhfov_deg: 48\nheight_m: 0.19\n", "'width' = 0 is out of range"},
                      BadCase{"width: 320.5\nheight: 240\nhfov_deg: 48\nheight_m: 0.19\n", "'width'"},
                      BadCase{"width: 320\nheight: 240\nhfov_deg: 180\nheight_m: 0.19\n", "'hfov_deg' = 180"},
                      BadCase{"width: 320\nheight: 240\nhfov_deg: wide\nheight_m: 0.19\n", "cannot read 'wide'"},
                      BadCase{"width: 320\nheight: 240\nhfov_deg: 48\nheight_m: 0.19\npitch_deg: 95\n", "pitch_deg"},
                      BadCase{"width: 320\nheight: 240\nhfov_deg: 48\nheight_m: -1\n", "height_m"},
                      BadCase{"width: 320\nheight: 240\nhfov: 48\nheight_m: 0.19\n", "unknown field 'hfov'"},
                      BadCase{"width: [320\n", "line 2"},
                      BadCase{"- 1\n- 2\n", "expected a mapping"},
                      // Found by fuzzing: a key that is a mapping threw out of yaml-cpp.
                      BadCase{"? heigh[a: ", "expected a plain key"}));

TEST(CameraConfig, MissingFileNamesIt) {
  auto read = read_camera_config("/nonexistent/camera.yaml");
  ASSERT_FALSE(read);
  EXPECT_THAT(read.error().message, HasSubstr("/nonexistent/camera.yaml"));
}

TEST(CameraConfig, WriterRefusesOutOfRangeConfig) {
  testing::TempDir dir;
  CameraConfig c;
  c.hfov_deg = -3;
  EXPECT_FALSE(write_camera_config(dir / "c.yaml", c));
  EXPECT_FALSE(std::filesystem::exists(dir / "c.yaml"));
}

}  // namespace
}  // namespace texgrid::formats
