#include "formats/camera_config.hpp"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "testing/poses_fixtures.hpp"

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

TEST(CameraConfig, PinholeIntrinsicsInsteadOfAFieldOfView) {
  testing::TempDir dir;
  testing::write_text(dir / "c.yaml", "width: 640\nheight: 480\nfx: 585\nfy: 580\ncx: 319.5\ncy: 241\nheight_m: 0\n");
  auto read = read_camera_config(dir / "c.yaml");
  ASSERT_TRUE(read) << read.error().message;
  ASSERT_TRUE(read->has_intrinsics());
  EXPECT_DOUBLE_EQ(read->fx(), 585.0);
  EXPECT_DOUBLE_EQ(read->fy(), 580.0);
  EXPECT_DOUBLE_EQ(read->cx(), 320.0);  // pixel centres at +0.5 inside texgrid, integers in OpenCV's convention
  EXPECT_DOUBLE_EQ(read->cy(), 241.5);
  EXPECT_NEAR(read->hfov_deg, 2.0 * std::atan(320.0 / 585.0) * 180.0 / M_PI, 1e-9);
  // At scoring size the principal point stays on the same spot of the picture.
  const CameraConfig small = read->resized(64, 48);
  EXPECT_DOUBLE_EQ(small.fx(), 58.5);
  EXPECT_DOUBLE_EQ(small.fy(), 58.0);
  EXPECT_DOUBLE_EQ(small.cx(), 32.0);
  EXPECT_DOUBLE_EQ(small.cy(), 24.15);
  ASSERT_TRUE(write_camera_config(dir / "again.yaml", *read));
  auto again = read_camera_config(dir / "again.yaml");
  ASSERT_TRUE(again) << again.error().message;
  EXPECT_DOUBLE_EQ(again->fy(), 580.0);
  EXPECT_DOUBLE_EQ(again->cx_px, 319.5);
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
                      BadCase{"width: 640\nheight: 480\nfx: 585\nfy: 585\ncx: 320\nheight_m: 0\n", "3 of 4 given"},
                      BadCase{"width: 640\nheight: 480\nhfov_deg: 50\nfx: 585\nfy: 585\ncx: 320\ncy: 240\nheight_m: 0\n",
                              "either hfov_deg or fx"},
                      BadCase{"width: 640\nheight: 480\nfx: -5\nfy: 585\ncx: 320\ncy: 240\nheight_m: 0\n", "'fx'"},
                      BadCase{"width: 640\nheight: 480\nfx: 585\nfy: 0\ncx: 320\ncy: 240\nheight_m: 0\n", "'fy' = 0"},
                      BadCase{"width: 640\nheight: 480\nfx: 585\nfy: 585\ncx: 5000\ncy: 240\nheight_m: 0\n", "'cx' = 5000"},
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
